"""Walking at the ball: onto a foot's kick spot, round the ball until the goal is ahead, and
turning on the spot to find it. Each gives a walk command, ``(forward, left, turn)`` per step.
"""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.nao.geometry import clip
from taskhier.domains.soccer.nao.kick_spot import kick_spot_error
from taskhier.domains.soccer.nao.kinematics import Leg
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_TURN

#: The teams' side step (m per step): below the walk's 30 mm limit, which sideways through
#: other robots fells twice as many (simple v simple, 2 × 120 s: 22 falls against 12).
SIDE_STEP: Final = 0.02
#: Near the ball (within CIRCLE_NEAR, m), walk round it when the goal is more than
#: CIRCLE_START off the heading (rad), until it is within CIRCLE_STOP or the ball is more
#: than CIRCLE_MARGIN beyond CIRCLE_NEAR.
CIRCLE_START: Final = 0.6
CIRCLE_STOP: Final = 0.25
CIRCLE_NEAR: Final = 0.45
CIRCLE_MARGIN: Final = 0.25
#: The distance (m) from the ball kept while walking round it.
CIRCLE_RADIUS: Final = 0.25
#: How fast (rad per step) a robot turns on the spot looking for the ball.
SEARCH_TURN: Final = 0.3


def approach_command(x: float, y: float, leg: Leg, goal: float) -> tuple[float, float, float]:
    """``(forward, left, turn)`` per step walking the robot to ``leg``'s kick spot.

    Far (over 0.15 m from the spot): turn towards it (k = 0.8) and walk, slower when it is
    off to the side and when it is near. Near: step onto it forwards and sideways, turning
    slowly towards the goal (the side steps keep the ball on the spot meanwhile).
    """
    ex, ey = kick_spot_error(x, y, leg)
    dist = math.hypot(ex, ey)
    if dist > 0.15 or ex < -0.1:
        aim = math.atan2(ey, ex)
        turn = clip(0.8 * aim, -MAX_TURN, MAX_TURN)
        heading_ok = clip(1.0 - abs(aim) / 0.9, 0.0, 1.0)
        nearness = clip(dist / 0.3, 0.35, 1.0)
        return MAX_FORWARD * heading_ok * nearness, 0.0, turn
    forward = clip(0.6 * ex, -0.015, 0.04) * clip(1.0 - abs(ey) / 0.1, 0.0, 1.0)
    left = clip(0.7 * ey, -SIDE_STEP, SIDE_STEP)
    turn = clip(0.4 * goal, -0.1, 0.1)
    return forward, left, turn


def should_circle(circling: bool, distance: float, goal: float) -> bool:
    """Whether to walk round the ball at ``distance`` (m) with the goal at bearing ``goal``
    (rad), ``circling`` until now (the hysteresis of :data:`CIRCLE_START` and
    :data:`CIRCLE_STOP`)."""
    if circling:
        return distance < CIRCLE_NEAR + CIRCLE_MARGIN and abs(goal) > CIRCLE_STOP
    return distance < CIRCLE_NEAR and abs(goal) > CIRCLE_START


def circle_command(distance: float, bearing: float, goal: float) -> tuple[float, float, float]:
    """``(forward, left, turn)`` per step walking round the ball towards the goal's side."""
    left = -math.copysign(SIDE_STEP, goal)
    forward = clip(0.4 * (distance - CIRCLE_RADIUS), -0.02, 0.02)
    turn = clip(0.8 * bearing - left / max(distance, 0.15), -MAX_TURN, MAX_TURN)
    return forward, left, turn
