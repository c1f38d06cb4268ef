"""The rUNSWift ``WalkTo`` module: walk to a field pose from the localiser's estimate (READY,
the supporter, the goalie's patrol), stepping round robots in the way."""

from __future__ import annotations

import math
from typing import NamedTuple

from taskhier.core.module import Module
from taskhier.domains.soccer.nao.avoid import avoid_command, blocked
from taskhier.domains.soccer.nao.geometry import clip, wrap
from taskhier.domains.soccer.nao.walk_limits import MAX_LEFT, MAX_TURN
from taskhier.domains.soccer.runswift.geometry import to_robot
from taskhier.domains.soccer.runswift.perception import Obstacle
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.domains.soccer.runswift.walk import cruise, follow, walk_text
from taskhier.perception import PoseEstimate


class WalkTarget(NamedTuple):
    """A walk towards a field pose."""

    forward: float
    left: float
    turn: float
    arrived: bool
    power: float = 0.0

    def __repr__(self) -> str:
        return f"WalkTarget({walk_text(self)}, arrived={self.arrived})"


def walk_to_command(pose: PoseEstimate, target: tuple[float, float, float]) -> WalkTarget:
    """The walk per step towards a field pose: turn and walk while far (in power mode when
    nearly straight, :func:`~.walk.cruise`), then step onto it and turn to its heading."""
    dx, dy = to_robot(pose, target[0], target[1])
    distance = math.hypot(dx, dy)
    turn_left = wrap(target[2] - pose.theta)
    if distance > 0.3:
        aim = math.atan2(dy, dx)
        speed = clip(1.0 - abs(aim) / 0.9, 0.0, 1.0) * clip(distance / 0.5, 0.3, 1.0)
        turn = clip(0.8 * aim, -MAX_TURN, MAX_TURN)
        forward, power = cruise(speed, turn)
        return WalkTarget(forward, 0.0, turn, False, power)
    if distance < 0.12 and abs(turn_left) < 0.3:
        return WalkTarget(0.0, 0.0, 0.0, True)
    forward = clip(0.5 * dx, -0.03, 0.03)
    left = clip(0.5 * dy, -MAX_LEFT, MAX_LEFT)
    return WalkTarget(forward, left, clip(0.5 * turn_left, -MAX_TURN, MAX_TURN), False)


def walk_to_module(walk: Module, pose: Module, robots: Module) -> Module:
    """``WalkTo`` (argument ``target``: a field pose) over ``walk``, steering by the ``pose``
    localiser and stepping round the nearest of the ``robots`` seen."""

    def walk_to_observe(
        target: tuple[float, float, float], p: PoseEstimate, near: Obstacle
    ) -> WalkTarget:
        if near is not None and blocked(near):
            return WalkTarget(*avoid_command(near), False)
        return walk_to_command(p, target)

    return Module(
        "WalkTo",
        inputs=("@target", pose, robots),
        observe=walk_to_observe,
        partition=lambda s: s.arrived,
        actions=(follow(walk),),
        period=BEHAVIOUR_PERIOD,
        doc="walk to a field position and heading, stepping round robots in the way",
    )
