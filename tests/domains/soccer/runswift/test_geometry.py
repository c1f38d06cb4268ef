"""Between the field and the robot's frame, and the opponent goal's bearing."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.runswift.geometry import GOAL_X, goal_bearing, to_field, to_robot
from taskhier.perception import PoseEstimate

POSE = PoseEstimate(1.0, -0.5, math.pi / 2.0, 0.05, "localised")


def test_field_and_robot_frames_are_inverse() -> None:
    assert to_robot(POSE, 1.0, 0.5) == pytest.approx((1.0, 0.0))  # 1 m ahead: up the field
    assert to_robot(POSE, 0.0, -0.5) == pytest.approx((0.0, 1.0))  # to its left: −x
    assert to_field(POSE, *to_robot(POSE, 2.3, 1.7)) == pytest.approx((2.3, 1.7))


def test_the_goal_bearing_follows_the_attack_direction() -> None:
    centre = PoseEstimate(0.0, 0.0, 0.0, 0.05, "localised")
    assert goal_bearing(centre, 1.0) == pytest.approx(0.0)
    assert abs(goal_bearing(centre, -1.0)) == pytest.approx(math.pi)
    assert goal_bearing(POSE, 1.0) == pytest.approx(math.atan2(-(GOAL_X - 1.0), 0.5))
