"""A real browser for the viewer tests: Debian's chromium, headless, driven by Playwright.

The tests skip, saying why, only when chromium or Playwright is absent (CI installs both:
`.ci/run`); no browser is ever downloaded."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

CHROMIUM = Path("/usr/bin/chromium")
#: Where the tests' screenshots for docs/viewer.md go.
IMAGES = Path(__file__).resolve().parents[2] / "docs" / "images"


def _chromium() -> str:
    if CHROMIUM.exists():
        return str(CHROMIUM)
    found = shutil.which("chromium")
    if found is None:
        pytest.skip("no chromium: install Debian's package (apt-get install chromium)")
    return found


@pytest.fixture(scope="session")
def browser() -> Iterator[Any]:
    """One headless chromium for the session."""
    executable = _chromium()
    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="Playwright for Python is absent: pip install -e '.[dev]'"
    )
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=executable, headless=True)
        yield launched
        launched.close()


class Tab:
    """A browser page that collects console errors and uncaught exceptions."""

    def __init__(self, page: Any) -> None:
        self.page = page
        self.errors: list[str] = []
        page.on("console", self._console)
        page.on("pageerror", lambda error: self.errors.append(f"page error: {error}"))

    def _console(self, message: Any) -> None:
        if message.type == "error":
            self.errors.append(f"console error: {message.text}")

    def open(self, path: Path) -> Any:
        self.page.goto(path.resolve().as_uri())
        self.page.wait_for_function("window.taskhierViewer !== undefined")
        return self.page

    def open_url(self, url: str) -> Any:
        """Open a served page (the live monitor) and wait for its viewer."""
        self.page.goto(url)
        self.page.wait_for_function("window.taskhierViewer !== undefined")
        return self.page

    def viewer(self, call: str) -> Any:
        """Evaluate ``window.taskhierViewer.<call>`` in the page."""
        return self.page.evaluate(f"window.taskhierViewer.{call}")


@pytest.fixture
def tab(browser: Any) -> Iterator[Tab]:
    """A fresh page (1280 × 720) in the session's browser."""
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    page = context.new_page()
    yield Tab(page)
    context.close()


def play_tiny_match(folder: Path) -> tuple[Path, Path]:
    """Play a tiny match of the rUNSWift team against the simple team with `taskhier
    soccer`: a record at 10 Hz and a trace of team A's trees (each 10th tick) in `folder`."""
    from tests.cli.helpers import taskhier

    record, trace = folder / "match.jsonl", folder / "trees.jsonl"
    args = ["soccer", "--team-a", "runswift2010", "--team-b", "simple", "--halves", "1"]
    args += ["--half-seconds", "4", "--ready-seconds", "2", "--set-seconds", "0.5", "--seed", "1"]
    args += ["--record", str(record), "--record-rate", "10", "--trace", str(trace), "--json"]
    done = taskhier(*args)
    assert done.returncode == 0, done.stderr
    return record, trace


@pytest.fixture(scope="session")
def tiny_match(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The record and trace of `play_tiny_match`, played once for the session."""
    return play_tiny_match(tmp_path_factory.mktemp("match"))
