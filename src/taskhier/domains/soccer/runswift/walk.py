"""The rUNSWift motion level 7: the walk, alternating the support foot, and how behaviours
invoke it (with a command from their state every tick, or standing still).

The walk's state is the gait's phase and support foot, sensed from the robot's walk
generator (:mod:`.gait`); its one action is the concurrent left-leg ⊗ right-leg
(:mod:`.legs`) ⊗ the walk request, each leg placing its foot on the sinusoidal path the gait
gives it, the request telling the generator how to go on. The generator is the robot's, one
per robot, so switching from one behaviour's walk to another's keeps the step going.
"""

from __future__ import annotations

from typing import Final, NamedTuple, Protocol

from taskhier.core.actions import Concurrent, Invoke, Primitive
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.gait import FeetTargets
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, POWER_FORWARD, POWER_SAFE_TURN
from taskhier.domains.soccer.runswift.gait import WALK_REQUEST, GaitState, WalkRequest
from taskhier.domains.soccer.runswift.legs import leg_module

#: Walking at least this share of full speed, nearly straight, the robots use power mode.
CRUISE_SHARE: Final = 0.8


class WalkState(NamedTuple):
    """The gait this tick (support foot, phase 0–1, where the feet go) and the request the
    walk sends for the next one."""

    stance: str
    phase: float
    feet: FeetTargets
    request: WalkRequest

    def __repr__(self) -> str:
        return f"WalkState(stance={self.stance}, phase={self.phase:.2f})"


def _left_foot(s: WalkState) -> tuple[float, float, float, float]:
    f = s.feet
    return f[0], f[1], f[2], f[6]


def _right_foot(s: WalkState) -> tuple[float, float, float, float]:
    f = s.feet
    return f[3], f[4], f[5], f[6]


def walk_module(gait: Module) -> Module:
    """Alternate the support foot where the robot's walk generator (``gait``) says, and ask
    it for the caller's walk.

    Arguments: ``forward``, ``left`` (m per step), ``turn`` (rad per step) and ``power``
    (0–1, the 2010 walk's: from 0.5 on its power mode, forward up to ``power`` × 10 cm per
    step instead of 6 cm, with a sharp turn at speed slowing the walk first; see
    :func:`~taskhier.domains.soccer.nao.walk_limits.limit_command`). The generator reads the
    feet's centre of pressure, whose zero crossing late in a step starts the next one (the
    phase reset)."""

    def observe(forward: float, left: float, turn: float, power: float, g: GaitState) -> WalkState:
        return WalkState(g.stance, g.phase, g.feet, (forward, left, turn, power))

    legs = Concurrent(
        Invoke(leg_module("L"), foot=_left_foot),
        Invoke(leg_module("R"), foot=_right_foot),
        Primitive(WALK_REQUEST, lambda s: s.request, name="request"),
        name="left⊗right",
    )
    return Module(
        "Walk",
        inputs=("@forward", "@left", "@turn", "@power", gait),
        observe=observe,
        partition=lambda s: s.stance,
        actions=(legs,),
        doc="bipedal walk: support foot alternates, COP feedback resets the phase",
    )


def still(walk: Module) -> Invoke:
    """Invoke the walk with a zero command: it winds down to a stand and stays there."""
    return Invoke(walk, forward=0.0, left=0.0, turn=0.0, power=0.0, name="Walk(stand)")


def follow(walk: Module, *, instance: str | None = None, name: str | None = None) -> Invoke:
    """Invoke the walk with the caller's state's ``forward``, ``left``, ``turn`` and
    ``power``, every tick (a walk type whose parameters are set by state)."""
    return Invoke(
        walk,
        forward=lambda s: s.forward,
        left=lambda s: s.left,
        turn=lambda s: s.turn,
        power=lambda s: s.power,
        instance=instance,
        name=name,
    )


def cruise(share: float, turn: float) -> tuple[float, float]:
    """``(forward, power)`` for walking at ``share`` (0–1) of full speed while turning by
    ``turn`` (rad per step): in power mode (up to 10 cm a step) when nearly straight at
    speed, where the 2010 walk allows it, else in the normal mode (up to 6 cm)."""
    if share >= CRUISE_SHARE and abs(turn) <= POWER_SAFE_TURN:
        return share * POWER_FORWARD, 1.0
    return share * MAX_FORWARD, 0.0


class _Command(Protocol):
    @property
    def forward(self) -> float: ...
    @property
    def left(self) -> float: ...
    @property
    def turn(self) -> float: ...


def walk_text(s: _Command) -> str:
    """A walk command for reading: forward and left in cm, turn in rad (per step)."""
    return f"forward={s.forward * 100:.1f} cm, left={s.left * 100:.1f} cm, turn={s.turn:.2f}"
