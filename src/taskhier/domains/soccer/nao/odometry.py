"""Odometry as a Nao computes it: from its own measured joint angles, not from the world.

Each tick the :class:`Odometer` works out both feet's places relative to the pelvis by
forward kinematics of the measured leg joints, takes the longer leg as the bearing one (both
share the weight within a few millimetres, as the body model has it), and assumes the bearing
foot stayed where it was on the carpet: the pelvis then moved the other way. The feet do slip,
by an amount that varies from robot to robot and step to step and is unknown to the robot, so
the result is scaled by a calibrated constant, :data:`ODOMETRY_SCALE`: rUNSWift's 2010 walk
scaled its odometry by 0.9 (``FastWalkGenerator.cpp``). What remains is drift, which the
filters have to live with. When neither foot's force sensors bear weight (lying, lifted by the
referee) nothing is counted.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Final

from taskhier.domains.soccer.nao.kinematics import Stance, leg_stance
from taskhier.domains.soccer.nao.support import load_share, support_motion

#: The share of the legs' motion that the robot believes reaches the ground (rUNSWift 2010).
ODOMETRY_SCALE: Final = 0.9
#: Below this total foot force (N) the robot is not standing on its feet.
MIN_SUPPORT_FORCE: Final = 5.0


class Odometer:
    """Dead reckoning from the legs: :meth:`update` once per tick gives that tick's
    ``(forward, left, turn)`` in the robot's frame, already scaled by ``scale``."""

    __slots__ = ("_stance", "scale")

    def __init__(self, scale: float = ODOMETRY_SCALE) -> None:
        if not 0.0 < scale <= 1.5:
            raise ValueError(f"scale must be in (0, 1.5], got {scale!r}")
        self.scale = float(scale)
        self._stance: Stance | None = None

    def reset(self) -> None:
        """Forget the last stance (e.g. after being carried): the next tick counts nothing."""
        self._stance = None

    def update(
        self,
        joints: Mapping[str, float],
        feet: Mapping[str, tuple[float, float, float, float]],
    ) -> tuple[float, float, float]:
        """This tick's motion estimate from the measured ``joints`` and foot ``feet`` sensors."""
        if sum(feet["L"]) + sum(feet["R"]) < MIN_SUPPORT_FORCE:
            self._stance = None
            return 0.0, 0.0, 0.0
        stance = leg_stance(joints)
        before = self._stance
        self._stance = stance
        if before is None:
            return 0.0, 0.0, 0.0
        forward, left, turn = support_motion(before, stance, load_share(stance[6], stance[7]))
        k = self.scale
        return k * forward, k * left, k * turn
