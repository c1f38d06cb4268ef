"""The rUNSWift motion level 9: joint motors, one primitive per Nao joint."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Final

from taskhier.core.actions import Primitive
from taskhier.domains.soccer.nao.gait import stand_pose

#: The pose the kick and the get-up command when idle.
STAND_POSE: Final[Mapping[str, float]] = stand_pose()


def _reader(source: str, joint: str) -> Callable[[Any], float]:
    """``state.<source>[joint]``; the hierarchy's two sources are plain attribute reads (a
    motor reads its target every tick, and getattr by name costs about four times as much)."""
    if source == "joints":

        def target(state: Any) -> float:
            value: float = state.joints[joint]
            return value

    elif source == "head":

        def target(state: Any) -> float:
            value: float = state.head[joint]
            return value

    else:

        def target(state: Any) -> float:
            value: float = getattr(state, source)[joint]
            return value

    target.__name__ = joint
    return target


def motors(joints: tuple[str, ...], source: str = "joints") -> tuple[Primitive, ...]:
    """One motor primitive per joint, its target read from ``state.<source>[joint]``."""
    return tuple(Primitive(j, _reader(source, j), name=j) for j in joints)


def hold(joints: tuple[str, ...], pose: Mapping[str, float], label: str) -> tuple[Primitive, ...]:
    """Motor primitives holding fixed targets (e.g. the arms down by the sides)."""
    return tuple(Primitive(j, pose[j], name=f"{j}={label}") for j in joints)
