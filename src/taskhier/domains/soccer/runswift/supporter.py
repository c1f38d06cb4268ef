"""The rUNSWift ``Supporter``: cover about 1 m behind and 1 m beside the ball, head on the
ball. It ends when the ball it had is forgotten; the Role also ends it when Algorithm 1
makes this robot striker (the ball comes close)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final, NamedTuple

from taskhier.core.actions import Concurrent, Invoke
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.geometry import clip
from taskhier.domains.soccer.runswift.geometry import GOAL_X, to_field
from taskhier.domains.soccer.runswift.perception import Ball, Senses
from taskhier.domains.soccer.runswift.role import Algorithm1, role_distance
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.execution.instance import Instance
from taskhier.perception import PoseEstimate

#: Where the supporter covers: this far behind the ball (m, towards its own goal) and this far
#: beside it (towards the middle of the field).
SUPPORT_BEHIND: Final = 1.0
SUPPORT_SIDE: Final = 1.0


class SupporterState(NamedTuple):
    """Where to cover; ``role``: Algorithm 1's pick for this robot as supporter now;
    ``forgotten``: the ball it had is lost beyond the role's tolerance."""

    target: tuple[float, float, float]
    role: str
    forgotten: bool


@dataclass
class _SupporterMemory:
    had_ball: bool = False


def support_target(b: Ball, p: PoseEstimate, attack: float) -> tuple[float, float, float]:
    """The field pose to cover the ball ``b`` from, seen from pose ``p`` (``attack`` is +1
    attacking +x, else −1): behind and beside it, facing it; with the ball lost, 1 m into
    its own half."""
    if b.block == "lost":
        return -attack * 1.0, 0.0, 0.0 if attack > 0 else math.pi
    bx, by = to_field(p, b.estimate.x, b.estimate.y)
    side = -1.0 if by > 0 else 1.0
    x = clip(bx - attack * SUPPORT_BEHIND, -GOAL_X + 0.5, GOAL_X - 0.5)
    y = clip(
        by + side * SUPPORT_SIDE,
        -DEFAULT_FIELD.half_width + 0.3,
        DEFAULT_FIELD.half_width - 0.3,
    )
    return x, y, math.atan2(by - y, bx - x)


def supporter_module(
    head_track: Module, walk_to: Module, senses: Senses, algorithm_1: Algorithm1
) -> Module:
    """``Supporter``: ``head_track`` ⊗ ``walk_to`` the cover pose of the ball tracker's ball,
    from the localiser's estimate; Algorithm 1 reads what the teammates said."""

    def supporter_observe(
        m: _SupporterMemory, b: Ball, p: PoseEstimate, attack: float, other: float
    ) -> SupporterState:
        known = math.isfinite(role_distance(b))
        forgotten = m.had_ball and not known
        m.had_ball = m.had_ball or known
        role = algorithm_1("supporter", b, other)
        return SupporterState(support_target(b, p, attack), role, forgotten)

    def supporter_start(inst: Instance) -> None:
        inst.memory.had_ball = False

    return Module(
        "Supporter",
        inputs=(senses.ball, senses.pose, senses.attack, senses.teammates),
        memory=_SupporterMemory,
        observe=supporter_observe,
        actions=(
            Concurrent(
                Invoke(head_track), Invoke(walk_to, target=lambda s: s.target), name="cover"
            ),
        ),
        exits=(Exit(lambda s: s.forgotten),),
        on_start=supporter_start,
        period=BEHAVIOUR_PERIOD,
        doc="cover about 1 m behind and 1 m beside the ball; ends when the ball it had is "
        "forgotten",
    )
