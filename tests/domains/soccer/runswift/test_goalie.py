"""The goalie's zone and where a shot will cross its line (its modes' exits are tested in
matches, test_hierarchy.py)."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.runswift.goalie import (
    ROLLING_FRICTION,
    SHOT_SPEED,
    ZONE_DEPTH,
    crossing,
    in_zone,
)
from taskhier.domains.soccer.runswift.perception import Ball
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.perception import BallEstimate, PoseEstimate

OWN_LINE = -DEFAULT_FIELD.half_length
LINE = OWN_LINE + 0.25


def test_the_zone_is_the_area_from_the_goal_line_to_the_penalty_mark() -> None:
    assert in_zone(OWN_LINE + ZONE_DEPTH - 0.01, 1.1, attack=1.0)
    assert not in_zone(OWN_LINE + ZONE_DEPTH + 0.01, 0.0, attack=1.0)
    assert not in_zone(OWN_LINE + 0.5, 1.2, attack=1.0)
    assert in_zone(-OWN_LINE - 0.5, 0.0, attack=-1.0)
    assert in_zone(OWN_LINE + ZONE_DEPTH + 0.2, 0.0, attack=1.0, margin=0.3)


def rolling(vx: float, vy: float, block: str = "far") -> Ball:
    """A ball at (0, 1) on the field seen by a robot at the centre facing −x, rolling at
    (vx, vy) m/s in the field frame."""
    # Facing −x, the robot's frame is the field's turned by π: x and y change sign.
    estimate = BallEstimate(0.0, -1.0, -vx, -vy, 0.01, 0.0, block)  # type: ignore[arg-type]
    return Ball(estimate, 0.0, 0.0)


POSE = PoseEstimate(0.0, 0.0, math.pi, 0.05, "localised")


def test_a_shot_is_met_where_it_will_cross_the_line() -> None:
    vx, vy = -2.0, -1.0
    shot = crossing(rolling(vx, vy), POSE, LINE)
    assert shot == pytest.approx(1.0 + LINE * vy / vx)
    assert 2.0 * ROLLING_FRICTION * abs(LINE) * math.hypot(vx, vy) / abs(vx) < vx**2 + vy**2


def test_no_crossing_for_a_slow_ball_one_rolling_away_or_short_or_a_lost_ball() -> None:
    assert crossing(rolling(-0.9 * SHOT_SPEED, 0.0), POSE, LINE) is None
    assert crossing(rolling(2.0, 0.0), POSE, LINE) is None
    assert crossing(rolling(-1.0, -0.5), POSE, LINE) is None  # it stops before the line
    assert crossing(rolling(-2.0, -1.0, "lost"), POSE, LINE) is None
