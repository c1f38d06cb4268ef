"""The rUNSWift ``Body`` module: the approach's walk types (straight, slow, circle, align,
avoid), each the walk invoked with parameters set by the body's state."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, NamedTuple

from taskhier.core.actions import Invoke
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.approach import approach_command, circle_command, should_circle
from taskhier.domains.soccer.nao.avoid import avoid_command, should_avoid
from taskhier.domains.soccer.nao.kick_spot import kicking_leg
from taskhier.domains.soccer.nao.kinematics import Leg
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD
from taskhier.domains.soccer.runswift.geometry import goal_bearing
from taskhier.domains.soccer.runswift.perception import Ball, Obstacle, Senses
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.domains.soccer.runswift.walk import cruise, follow, walk_text
from taskhier.perception import PoseEstimate

#: Nearer the ball than this (m) the walk slows down, to this share of its command.
SLOW_NEAR: Final = 0.8
SLOW: Final = 0.85
#: Within this distance of the ball (m) the striker contests it instead of stepping round
#: the robots there.
CONTEST: Final = 0.6


class BodyState(NamedTuple):
    """The approach's walk type and its command this tick."""

    walk_type: str
    forward: float
    left: float
    turn: float
    power: float = 0.0

    def __repr__(self) -> str:
        return f"BodyState({self.walk_type}, {walk_text(self)})"


@dataclass
class LegChoice:
    """The kicking foot, and whether the body is circling the ball or avoiding a robot."""

    leg: Leg = "R"
    circling: bool = False
    avoiding: bool = False

    def update(self, ball: Ball) -> Leg:
        """The kicking foot follows the ball's side, with a dead band against dithering."""
        self.leg = kicking_leg(self.leg, ball.feet_y)
        return self.leg


def body_module(walk: Module, senses: Senses) -> Module:
    """``Body`` over ``walk``: the walk type and command towards the ball tracker's ball,
    with the goal's bearing from the localiser and the nearest of the robots seen."""

    def body_observe(
        m: LegChoice, b: Ball, p: PoseEstimate, attack: float, near: Obstacle
    ) -> BodyState:
        leg = m.update(b)
        # The distance once (a hypot behind two properties), not at every test.
        distance = b.estimate.distance
        m.avoiding = distance > CONTEST and should_avoid(m.avoiding, near)
        if m.avoiding and near is not None:
            return BodyState("avoid", *avoid_command(near))
        goal = goal_bearing(p, attack)
        m.circling = should_circle(m.circling, distance, goal)
        if m.circling:
            return BodyState("circle", *circle_command(distance, b.estimate.bearing, goal))
        forward, left, turn = approach_command(b.feet_x, b.feet_y, leg, goal)
        if distance < 0.3:
            return BodyState("align", forward, left, turn)
        if distance < SLOW_NEAR:
            return BodyState("slow", SLOW * forward, SLOW * left, SLOW * turn)
        forward, power = cruise(forward / MAX_FORWARD, turn)
        return BodyState("straight", forward, left, turn, power)

    def walk_type(kind: str) -> Invoke:
        return follow(walk, instance=f"Walk[{kind}]", name=kind)

    walk_types = {
        kind: walk_type(kind) for kind in ("straight", "slow", "circle", "align", "avoid")
    }
    return Module(
        "Body",
        inputs=(senses.ball, senses.pose, senses.attack, senses.robots),
        memory=LegChoice,
        observe=body_observe,
        actions=tuple(walk_types.values()),
        policy=lambda s: walk_types[s.walk_type],
        period=BEHAVIOUR_PERIOD,
        doc="walk at the ball, slow near it, circle to face the goal, align for the kick, "
        "step round a robot in the way",
    )
