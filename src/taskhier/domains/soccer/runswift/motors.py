"""The rUNSWift motion level 9: joint motors, one primitive per Nao joint."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Final

from taskhier.core.actions import Primitive
from taskhier.domains.soccer.nao.gait import stand_pose

#: The pose the kick and the get-up command when idle.
STAND_POSE: Final[Mapping[str, float]] = stand_pose()


def motors(joints: tuple[str, ...], source: str = "joints") -> tuple[Primitive, ...]:
    """One motor primitive per joint, its target read from ``state.<source>[joint]``."""

    def motor(joint: str) -> Primitive:
        def target(state: Any) -> float:
            value: float = getattr(state, source)[joint]
            return value

        target.__name__ = joint
        return Primitive(joint, target, name=joint)

    return tuple(motor(j) for j in joints)


def hold(joints: tuple[str, ...], pose: Mapping[str, float], label: str) -> tuple[Primitive, ...]:
    """Motor primitives holding fixed targets (e.g. the arms down by the sides)."""
    return tuple(Primitive(j, pose[j], name=f"{j}={label}") for j in joints)
