"""The rUNSWift kick: stop the walk, then play one foot's kick keyframes through the ball."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final, NamedTuple

from taskhier.core.actions import Concurrent
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.joints import LEG_JOINTS
from taskhier.domains.soccer.nao.keyframes import duration, interpolate
from taskhier.domains.soccer.nao.kicks import KICK_LEFT, KICK_RIGHT
from taskhier.domains.soccer.nao.kinematics import Leg
from taskhier.domains.soccer.runswift.gait import GaitState
from taskhier.domains.soccer.runswift.motors import STAND_POSE, motors
from taskhier.domains.soccer.runswift.walk import still
from taskhier.execution.instance import Instance

KICK_FRAMES: Final = {"L": KICK_LEFT, "R": KICK_RIGHT}
KICK_TIME: Final = duration(KICK_RIGHT)


@dataclass
class _KickMemory:
    leg: Leg = "R"
    active: bool = False
    start: float | None = None


class KickState(NamedTuple):
    """``phase``: idle (not invoked), settle (the walk winds down), strike (the keyframes)
    or done; the block is whether a kick is under way."""

    phase: str
    leg: Leg
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"KickState({self.phase}, leg={self.leg})"


def kick_module(walk: Module, gait: Module) -> Module:
    """Wind the walk down to a stand (as the ``gait`` tells), then swing the foot named by
    the invocation's ``leg`` through the ball. Its parent reads its block (busy) so a kick,
    once begun, is finished."""

    def observe(m: _KickMemory, now: float, g: GaitState) -> KickState:
        if not m.active:
            return KickState("idle", m.leg, STAND_POSE)
        if m.start is None:
            if not g.standing:
                return KickState("settle", m.leg, STAND_POSE)
            m.start = now
        elapsed = now - m.start
        if elapsed >= KICK_TIME:
            return KickState("done", m.leg, STAND_POSE)
        return KickState("strike", m.leg, interpolate(KICK_FRAMES[m.leg], elapsed))

    def begin(inst: Instance) -> None:
        memory: _KickMemory = inst.memory
        assert inst.call is not None
        memory.leg = inst.call.params["leg"]
        memory.active = True
        memory.start = None

    def stop(inst: Instance) -> None:
        inst.memory.active = False
        inst.memory.start = None

    settle = still(walk)
    strike = Concurrent(*motors(LEG_JOINTS), name="strike")
    return Module(
        "Kick",
        inputs=("time", gait),
        memory=_KickMemory,
        observe=observe,
        partition=lambda s: s.phase in ("settle", "strike"),
        actions=(settle, strike),
        policy=lambda s: strike if s.phase == "strike" else settle,
        exits=(Exit(lambda s: s.phase in ("done", "idle")),),
        on_start=begin,
        on_interrupt=stop,
        doc="stop, then play the kick keyframes with the chosen foot",
    )
