"""Field geometry the rUNSWift behaviours share: between the field and the robot's frame,
from the localiser's pose, and where the opponent goal is."""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.perception import PoseEstimate

#: The goal lines' distance from the centre (m): the opponent goal is at ``attack`` × GOAL_X.
GOAL_X: Final = DEFAULT_FIELD.half_length


def to_robot(pose: PoseEstimate, x: float, y: float) -> tuple[float, float]:
    """A field point in the robot's frame (x ahead, y left)."""
    dx, dy = x - pose.x, y - pose.y
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return c * dx + s * dy, -s * dx + c * dy


def to_field(pose: PoseEstimate, x: float, y: float) -> tuple[float, float]:
    """A robot-frame point on the field."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return pose.x + c * x - s * y, pose.y + s * x + c * y


def goal_bearing(pose: PoseEstimate, attack: float) -> float:
    """Bearing (rad) of the opponent goal's centre; ``attack`` is +1 attacking +x, else −1."""
    gx, gy = to_robot(pose, attack * GOAL_X, 0.0)
    return math.atan2(gy, gx)
