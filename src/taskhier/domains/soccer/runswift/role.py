"""The rUNSWift ``Role`` module: goalie for player 1, striker or supporter by Algorithm 1
(paper §III) for the others, with hysteresis thresholds T1 and T2.

The Role gives each field role Algorithm 1 as its goal: it ends when Algorithm 1 would pick
the other role for this robot now (:func:`striker_yields`, :func:`supporter_takes_over`; the
same tree and thresholds as the policy, which the roles evaluate on their own state with
:func:`algorithm_1`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final, NamedTuple

from taskhier.core.actions import Action, Invoke
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.runswift.perception import Ball, Senses
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.execution.instance import Instance

if TYPE_CHECKING:
    from taskhier.domains.soccer.runswift.striker import StrikerState
    from taskhier.domains.soccer.runswift.supporter import SupporterState

#: Seconds after the last sighting when the ball's distance stops counting for the role (the
#: role's tolerance of a lost ball; the supporter exits when it is exceeded).
BALL_FORGOTTEN: Final = 6.0

#: Algorithm 1 for a robot holding a role: ``(its role now, its ball, the teammate's ball
#: distance)`` → the role it picks.
Algorithm1 = Callable[[str, Ball, float], str]


class RoleState(NamedTuple):
    """Algorithm 1's variables, plus the player number (player 1 keeps goal)."""

    player: int
    role: str | None
    last_role: str
    ball_dist: float
    other_dist: float
    mode: str = "role"

    def __repr__(self) -> str:
        return (
            f"RoleState(player={self.player}, role={self.role}, last_role={self.last_role}, "
            f"ball_dist={self.ball_dist:.2f}, other_dist={self.other_dist:.2f})"
        )


def role_distance(ball: Ball) -> float:
    """The ball distance the role decision uses: the tracker's estimate, even while the eye
    is off the ball (localising), until it is :data:`BALL_FORGOTTEN` s old."""
    estimate = ball.estimate
    return math.inf if estimate.age > BALL_FORGOTTEN else estimate.distance


def algorithm_1(role_label: Callable[[RoleState], str]) -> Algorithm1:
    """Algorithm 1 as the roles evaluate it, from the Role's compiled tree ``role_label``."""

    def pick(role: str, b: Ball, other: float) -> str:
        """What Algorithm 1 picks for this robot if its role now is ``role``."""
        return str(role_label(RoleState(0, role, role, role_distance(b), other)))

    return pick


def striker_yields(s: StrikerState) -> bool:
    """The striker's goal from the Role: Algorithm 1 would hand over to the teammate now."""
    return s.role != "striker"


def supporter_takes_over(s: SupporterState) -> bool:
    """The supporter's goal from the Role: Algorithm 1 would make this robot striker now."""
    return s.role != "supporter"


@dataclass
class _RoleMemory:
    role: str | None = None


class RolePolicy:
    """Algorithm 1 for players 2 and 3, goalie for player 1; remembers the last role.

    It decides on the role chosen last, even when that was earlier in this tick (a role
    that ended at once through its goal is then followed by the other)."""

    def __init__(self, roles: dict[str, Invoke], role_label: Callable[[RoleState], str]) -> None:
        self.roles = roles
        self.role_label = role_label

    def choose(self, inst: Instance) -> Action:
        """The role to invoke now, remembered in the Role's memory."""
        s: RoleState = inst.state
        last: str | None = inst.memory.role
        label = (
            "goalie"
            if s.player == 1
            else self.role_label(
                RoleState(s.player, last, last or "striker", s.ball_dist, s.other_dist, s.mode)
            )
        )
        inst.memory.role = label
        return self.roles[label]


def role_module(
    striker: Module,
    supporter: Module,
    goalie: Module,
    senses: Senses,
    situation: Module,
    role_label: Callable[[RoleState], str],
) -> Module:
    """``Role`` over the three roles, reading the ball tracker, the teammates' messages and
    the player's ``situation`` (it ends when the player leaves PLAYING); ``role_label`` is
    Algorithm 1."""
    roles: dict[str, Invoke] = {
        "striker": Invoke(striker, Exit(striker_yields)),
        "supporter": Invoke(supporter, Exit(supporter_takes_over)),
        "goalie": Invoke(goalie),
    }

    def role_observe(m: _RoleMemory, player: int, b: Ball, other: float, mode: str) -> RoleState:
        distance = role_distance(b)
        return RoleState(player, m.role, m.role or "striker", distance, other, mode)

    return Module(
        "Role",
        inputs=("player", senses.ball, senses.teammates, situation),
        memory=_RoleMemory,
        observe=role_observe,
        actions=tuple(roles.values()),
        policy=RolePolicy(roles, role_label),
        exits=(Exit(lambda s: s.mode != "role"),),
        period=BEHAVIOUR_PERIOD,
        doc="goalie for player 1; striker or supporter by Algorithm 1 (hysteresis T1, T2)",
    )
