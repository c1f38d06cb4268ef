"""The shared clamp and angle wrap."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.nao.geometry import clip, wrap


def test_clip_limits_to_the_range() -> None:
    assert clip(2.0, -1.0, 1.0) == 1.0
    assert clip(-2.0, -1.0, 1.0) == -1.0
    assert clip(0.25, -1.0, 1.0) == 0.25


def test_wrap_brings_angles_into_minus_pi_to_pi() -> None:
    assert wrap(3.0 * math.pi / 2.0) == pytest.approx(-math.pi / 2.0)
    assert wrap(-5.0 * math.pi / 2.0) == pytest.approx(-math.pi / 2.0)
    assert wrap(0.3) == 0.3
