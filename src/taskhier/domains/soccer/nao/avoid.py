"""Stepping away from a robot close in front or beside: robots that walk into each other fall.

A robot counts as in the way within :data:`AVOID_DISTANCE` (centre to centre; robots touch at
0.2 m) and :data:`AVOID_BEARING`; one stepping away goes on until the robot is beyond
:data:`AVOID_CLEAR`.
"""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.nao.approach import SIDE_STEP

#: A robot seen within this distance (m, centre to centre) and bearing (rad) is stepped away
#: from, until it is beyond AVOID_CLEAR.
AVOID_DISTANCE: Final = 0.33
AVOID_CLEAR: Final = 0.42
AVOID_BEARING: Final = 1.3


def blocked(obstacle: tuple[float, float] | None, distance: float = AVOID_DISTANCE) -> bool:
    """Whether a robot stands within ``distance`` in front or beside."""
    return obstacle is not None and obstacle[0] < distance and abs(obstacle[1]) < AVOID_BEARING


def should_avoid(avoiding: bool, obstacle: tuple[float, float] | None) -> bool:
    """Whether to step away from the nearest robot, ``(distance, bearing)`` or None,
    ``avoiding`` until now (it goes on out to :data:`AVOID_CLEAR`)."""
    return blocked(obstacle, AVOID_CLEAR if avoiding else AVOID_DISTANCE)


def avoid_command(obstacle: tuple[float, float]) -> tuple[float, float, float]:
    """``(forward, left, turn)`` per step stepping back and aside from a robot in front."""
    distance, bearing = obstacle
    left = -math.copysign(SIDE_STEP, bearing)
    forward = -0.02 if distance < AVOID_DISTANCE - 0.05 else 0.0
    return forward, left, 0.0
