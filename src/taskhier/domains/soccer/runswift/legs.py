"""The rUNSWift motion level 8: each leg lifts and places its foot where the gait puts it."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Final, NamedTuple

from taskhier.core.actions import Concurrent
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.gait import STAND_HEIGHT
from taskhier.domains.soccer.nao.joints import LEFT_LEG_JOINTS, RIGHT_LEG_JOINTS
from taskhier.domains.soccer.nao.kinematics import Leg, leg_targets
from taskhier.domains.soccer.runswift.motors import motors

#: Foot height (m above the ground) above which a leg module's block is "lifted".
LIFTED: Final = 0.004


class LegState(NamedTuple):
    """A leg module's state: its foot's height above the ground, and the joint targets."""

    height: float
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"LegState(height={self.height * 1000:.0f} mm)"


def leg_module(leg: Leg) -> Module:
    """Lift and place one foot where the gait puts it (``@foot``: x, y, hip-to-sole, yaw)."""

    def observe(foot: tuple[float, float, float, float]) -> LegState:
        dx, dy, height, hyp = foot
        return LegState(STAND_HEIGHT - height, leg_targets(leg, dx, dy, height, hyp))

    joints = LEFT_LEG_JOINTS if leg == "L" else RIGHT_LEG_JOINTS
    return Module(
        "LeftLeg" if leg == "L" else "RightLeg",
        inputs=("@foot",),
        observe=observe,
        partition=lambda s: "lifted" if s.height > LIFTED else "down",
        actions=(Concurrent(*motors(joints), name="hip+knee+ankle"),),
        doc=f"{'left' if leg == 'L' else 'right'} foot up and down on a sinusoid",
    )
