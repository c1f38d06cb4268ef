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
from taskhier.domains.soccer.runswift.geometry import goal_bearing
from taskhier.domains.soccer.runswift.perception import Ball, Obstacle, Senses
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.domains.soccer.runswift.walk import follow, walk_text
from taskhier.perception import PoseEstimate

#: Nearer the ball than this (m) the walk slows down.
SLOW_NEAR: Final = 0.8
#: Within this distance of the ball (m) the striker contests it instead of stepping round
#: the robots there.
CONTEST: Final = 0.6


class BodyState(NamedTuple):
    """The approach's walk type and its command this tick."""

    walk_type: str
    forward: float
    left: float
    turn: float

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
        m.avoiding = b.distance > CONTEST and should_avoid(m.avoiding, near)
        if m.avoiding and near is not None:
            return BodyState("avoid", *avoid_command(near))
        goal = goal_bearing(p, attack)
        m.circling = should_circle(m.circling, b.distance, goal)
        if m.circling:
            return BodyState("circle", *circle_command(b.distance, b.bearing, goal))
        forward, left, turn = approach_command(b.feet_x, b.feet_y, leg, goal)
        if b.distance < 0.3:
            return BodyState("align", forward, left, turn)
        return BodyState("slow" if b.distance < SLOW_NEAR else "straight", forward, left, turn)

    def walk_type(kind: str, power: float) -> Invoke:
        return follow(walk, power, instance=f"Walk[{kind}]", name=kind)

    walk_types = {
        "straight": walk_type("straight", 1.0),
        "slow": walk_type("slow", 0.85),
        "circle": walk_type("circle", 1.0),
        "align": walk_type("align", 1.0),
        "avoid": walk_type("avoid", 1.0),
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
