"""Where the ball must be for a kick, and which foot kicks it.

The spot is relative to the point midway between the feet (which does not rock with the
walk): :data:`KICK_X` ahead and :data:`KICK_Y` to the kicking foot's side, where the kick's
shifted foot swings (:mod:`~taskhier.domains.soccer.nao.kicks`). The kicking foot follows the
ball's side, with a dead band of :data:`LEG_SWITCH` against dithering.
"""

from __future__ import annotations

from typing import Final

from taskhier.domains.soccer.nao.kinematics import Leg

#: Where the ball should be for a kick, relative to the point midway between the feet:
#: KICK_X ahead, KICK_Y to the kicking foot's side (where the kick's shifted foot swings).
KICK_X: Final = 0.14
KICK_Y: Final = 0.055
#: Tolerances of that spot: ahead between KICK_X - KICK_BEHIND and KICK_X + KICK_AHEAD.
KICK_BEHIND: Final = 0.02
KICK_AHEAD: Final = 0.035
KICK_SIDE: Final = 0.025
#: The kicking foot changes when the ball is this far (m) to the other side of the middle.
LEG_SWITCH: Final = 0.02


def kicking_leg(leg: Leg, y: float) -> Leg:
    """The foot to kick a ball ``y`` (m, left of the feet's middle) with, ``leg`` until now:
    the ball's side, once it is more than :data:`LEG_SWITCH` across the middle."""
    if y > LEG_SWITCH:
        return "L"
    if y < -LEG_SWITCH:
        return "R"
    return leg


def kick_spot_error(x: float, y: float, leg: Leg) -> tuple[float, float]:
    """How far the ball at ``(x, y)`` (robot frame) is from ``leg``'s kick spot (ahead, left)."""
    return x - KICK_X, y - (KICK_Y if leg == "L" else -KICK_Y)


def kickable(x: float, y: float, leg: Leg, slack: float = 1.0) -> bool:
    """Whether the ball at ``(x, y)`` is at ``leg``'s kick spot, within the tolerances
    (widened by the factor ``slack``)."""
    ex, ey = kick_spot_error(x, y, leg)
    return -KICK_BEHIND * slack <= ex <= KICK_AHEAD * slack and abs(ey) <= KICK_SIDE * slack
