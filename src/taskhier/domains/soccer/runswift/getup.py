"""The rUNSWift get-up: on a fall, play the matching get-up keyframes to their end."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final, NamedTuple

from taskhier.core.actions import Concurrent
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.fall import FallSide
from taskhier.domains.soccer.nao.getup import getup_trajectory
from taskhier.domains.soccer.nao.joints import ARM_JOINTS, HEAD_JOINTS, LEG_JOINTS
from taskhier.domains.soccer.nao.keyframes import duration, interpolate
from taskhier.domains.soccer.runswift.motors import STAND_POSE, motors

GETUP_FRAMES: Final = {side: getup_trajectory(side) for side in ("front", "back")}
GETUP_TIME: Final = {side: duration(frames) for side, frames in GETUP_FRAMES.items()}


@dataclass
class _GetUpMemory:
    kind: FallSide | None = None
    start: float = 0.0


class GetUpState(NamedTuple):
    """``busy`` while a get-up is under way; ``joints`` its targets this tick."""

    busy: bool
    kind: FallSide | None
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"GetUpState(busy={self.busy}, kind={self.kind})"


def getup_module(fallen: Module) -> Module:
    """On a fall (the ``fallen`` detector: front, back or None), play the matching get-up to
    its end; its block (busy) lets the player keep it going although it re-decides every
    tick. (The walk generator starts again from standing on a fall by itself.)"""

    def observe(m: _GetUpMemory, lying: FallSide | None, now: float) -> GetUpState:
        if m.kind is not None and now - m.start >= GETUP_TIME[m.kind]:
            m.kind = None
        if m.kind is None and lying is not None:
            m.kind, m.start = lying, now
        if m.kind is None:
            return GetUpState(False, None, STAND_POSE)
        return GetUpState(True, m.kind, interpolate(GETUP_FRAMES[m.kind], now - m.start))

    return Module(
        "GetUp",
        inputs=(fallen, "time"),
        memory=_GetUpMemory,
        observe=observe,
        partition=lambda s: s.busy,
        actions=(Concurrent(*motors(HEAD_JOINTS + ARM_JOINTS + LEG_JOINTS), name="getup"),),
        exits=(Exit(lambda s: not s.busy),),
        doc="get up from lying front or back (seconds of joint keyframes)",
    )
