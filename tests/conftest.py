"""Test settings: no per-example deadlines (shared 2-core machines are noisy), and on CI
a fixed hypothesis seed so that a run is reproducible."""

import os

from hypothesis import settings

settings.register_profile("taskhier", deadline=None)
settings.register_profile("taskhier-ci", deadline=None, derandomize=True)
settings.load_profile("taskhier-ci" if os.environ.get("CI") else "taskhier")
