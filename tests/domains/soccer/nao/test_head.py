"""Head aiming: at a ball through the camera that centres it, and the sweep."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.nao.head import HEAD_CENTRE, head_targets, scan_targets
from taskhier.domains.soccer.nao.joints import LIMITS


def test_a_far_ball_is_looked_at_level_and_a_near_one_through_the_bottom_camera() -> None:
    far = head_targets(3.0, 0.4)
    assert far["HeadYaw"] == 0.4
    # The top camera looks 1.2° down: the head pitches the rest of the way to the ball.
    assert far["HeadPitch"] == pytest.approx(math.atan2(0.48, 3.0) - math.radians(1.2))
    near = head_targets(0.3, 0.0)
    # The bottom camera looks 40° down: the head pitches less than the ball lies below.
    assert near["HeadPitch"] == pytest.approx(math.atan2(0.48, 0.3) - math.radians(40.0))


def test_aims_stay_within_the_head_joints() -> None:
    behind = head_targets(0.01, -3.0)
    assert behind["HeadYaw"] == -1.9
    low, high = LIMITS["HeadPitch"]
    assert low <= behind["HeadPitch"] <= high
    assert HEAD_CENTRE == {"HeadYaw": 0.0, "HeadPitch": 0.0}


def test_the_sweep_turns_the_head_both_ways_and_tilts_it() -> None:
    yaws = [scan_targets(t / 10.0)["HeadYaw"] for t in range(60)]
    pitches = [scan_targets(t / 10.0)["HeadPitch"] for t in range(60)]
    assert max(yaws) == pytest.approx(1.6, abs=0.01) and min(yaws) == pytest.approx(-1.6, abs=0.01)
    assert max(pitches) == pytest.approx(0.5) and min(pitches) == pytest.approx(0.0, abs=1e-3)
    assert scan_targets(3.0) == pytest.approx(scan_targets(0.0) | {"HeadPitch": 0.0}, abs=1e-9)
