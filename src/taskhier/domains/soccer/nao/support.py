"""Which foot bears a Nao's weight, and how the pelvis moves over the bearing feet.

The longer leg bears the weight; both legs do when their vertical extents differ by less than
:data:`LIFT_THRESHOLD` (5 mm), with the load moving linearly from one to the other across that
band (:func:`load_share`). A bearing foot is meant to stay where it is on the ground, so when
its position relative to the pelvis changes, the pelvis moves the other way
(:func:`support_motion`). The simulated body moves by these rules (less its feet's slip), and a
robot's odometry estimates its motion by the same ones from its measured joints.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

#: Height difference (m) of the legs below which both share the weight.
LIFT_THRESHOLD: Final = 0.005


def load_share(left_height: float, right_height: float) -> float:
    """The share of the weight on the left foot: the longer leg bears it, both legs within
    :data:`LIFT_THRESHOLD` of each other share it linearly."""
    wl = 0.5 + (left_height - right_height) * (0.5 / LIFT_THRESHOLD)
    return 0.0 if wl < 0.0 else (1.0 if wl > 1.0 else wl)


def support_motion(
    before: Sequence[float], after: Sequence[float], load_left: float
) -> tuple[float, float, float]:
    """How the pelvis moved between two stances (see
    :data:`~taskhier.domains.soccer.nao.kinematics.Stance`) if the bearing feet stayed put on
    the ground: ``(forward, left, turn)`` in the pelvis frame of ``before``, each bearing foot
    counted by its share of the weight. The body moves by a slipping fraction of this; a
    robot's odometry estimates it from the same kinematics."""
    # The two feet written out (no loop): the body and the odometry call this every tick.
    fwd = left = turn = 0.0
    share = load_left
    if share > 0.0:
        fx, fy = after[0], after[1]
        d_yaw = before[2] - after[2]
        c = math.cos(d_yaw)
        s = math.sin(d_yaw)
        fwd += share * (before[0] - (c * fx - s * fy))
        left += share * (before[1] - (s * fx + c * fy))
        turn += share * d_yaw
    share = 1.0 - load_left
    if share > 0.0:
        fx, fy = after[3], after[4]
        d_yaw = before[5] - after[5]
        c = math.cos(d_yaw)
        s = math.sin(d_yaw)
        fwd += share * (before[3] - (c * fx - s * fy))
        left += share * (before[4] - (s * fx + c * fy))
        turn += share * d_yaw
    return fwd, left, turn
