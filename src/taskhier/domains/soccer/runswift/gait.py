"""The gait as the Walk module senses it: where the feet go this tick, from the walk the
robot asked for in the last one.

A Nao's walk generator runs beside its behaviour: each tick the Walk module's action sends a
walk request (forward, left, turn per step, and power), and the generator takes it up on
the next tick. Here the generator is a perception module of the robot (one instance per
robot, docs/concepts.md): it reads the request the robot's last command carried (the sensor
``walk_request``), the feet's centre of pressure, falls and placements, and keeps the gait
in its memory. So switching from one behaviour's walk to another's keeps the step going,
and no module's ``observe`` changes anything but its own memory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Final, NamedTuple

from taskhier.core.module import Module
from taskhier.domains.soccer.nao.gait import STAND_HEIGHT, FeetTargets, Walk
from taskhier.domains.soccer.sim.interface import TICK

if TYPE_CHECKING:
    from taskhier.domains.soccer.runswift.perception import GameInfo

#: A walk request: forward and left (m per step), turn (rad per step) and power (0–1).
WalkRequest = tuple[float, float, float, float]
#: The effector a Walk module sends its request on, and the sensor it comes back as.
WALK_REQUEST: Final = "walk"
WALK_REQUEST_SENSOR: Final = "walk_request"
#: Both feet under their hips at standing height, the hip yaw-pitch straight.
STANDING_FEET: Final[FeetTargets] = (0.0, 0.0, STAND_HEIGHT, 0.0, 0.0, STAND_HEIGHT, 0.0)


class GaitState(NamedTuple):
    """The support foot, the fraction of the step done, the feet this tick, and whether the
    robot stands (no rock, no lift, feet home). Passed up whole; ``block`` is the support
    foot."""

    stance: str
    phase: float
    feet: FeetTargets
    standing: bool

    @property
    def block(self) -> str:
        return self.stance

    def __repr__(self) -> str:
        return f"GaitState({self.stance}, phase {self.phase:.2f}, standing={self.standing})"


@dataclass
class _GaitMemory:
    walk: Walk = field(default_factory=Walk)
    feet: FeetTargets = STANDING_FEET


def gait(game: Module, fallen: Module, cop: Module) -> Module:
    """The robot's walk generator: advances one tick on the last request, and starts again
    from standing after a tick without one (a keyframe motion, a kick or a get-up, had the
    legs; the generator is not even sensed then, so it cannot have followed them), after a
    fall, and when the handlers placed the robot."""

    def observe(
        m: _GaitMemory,
        request: WalkRequest | None,
        info: GameInfo,
        lying: str | None,
        centre: float | None,
    ) -> GaitState:
        walk = m.walk
        if request is None or lying is not None or info.placed is not None:
            walk.reset()
            m.feet = STANDING_FEET
        else:
            forward, left, turn, power = request
            m.feet = walk.feet(TICK, forward, left, turn, coronal_cop=centre, power=power)
        return GaitState(walk.stance, walk.phase, m.feet, walk.standing)

    return Module(
        "Gait",
        inputs=(WALK_REQUEST_SENSOR, game, fallen, cop),
        memory=_GaitMemory,
        observe=observe,
        doc="the walk generator: the feet this tick from the last walk request",
    )
