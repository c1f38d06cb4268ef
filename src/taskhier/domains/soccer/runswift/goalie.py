"""The rUNSWift ``Goalie``: patrol its line, stepping to where a shot will cross it, and go for
a ball in its zone as a striker. It ends when that ball leaves the zone or is shot at the
goal, or after its clearing kick.

::

    Goalie ─┬─ Patrol           on its line, where the ball will cross it
            └─ Striker          the ball in its zone
"""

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
from taskhier.domains.soccer.runswift.striker import StrikerState
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.execution.instance import Instance
from taskhier.perception import BallTracker, PoseEstimate

#: The goalie's zone, from the field geometry: from its goal line out to the penalty mark,
#: as wide as the penalty box (1.825 m × 2.25 m on the 2010 field). The goalie goes for a ball
#: inside it and gives up when the ball is more than ZONE_MARGIN (m) outside it.
ZONE_DEPTH: Final = DEFAULT_FIELD.penalty_mark_distance
ZONE_HALF_WIDTH: Final = 0.5 * DEFAULT_FIELD.penalty_box_width
ZONE_MARGIN: Final = 0.3
#: The goalie's line: this far in front of its goal line (m); it covers the goal on it up to
#: GOAL_COVER either side of the centre (20 cm inside the posts).
GOALIE_LINE: Final = 0.25
GOAL_COVER: Final = 0.5 * DEFAULT_FIELD.goal_width - 0.2
#: A ball rolling at the goalie's line faster than this (m/s, the tracker's velocity) is a
#: shot: the goalie steps to where it will cross the line instead of going for it.
SHOT_SPEED: Final = 0.3
#: The ball's rolling deceleration (m/s²) as the tracker models it.
ROLLING_FRICTION: Final = BallTracker().friction


@dataclass
class _GoalieMemory:
    intercepting: bool = False


class GoalieState(NamedTuple):
    """Whether to go for the ball and the patrol's target on the line; ``clearing``: its
    kick is under way (the goalie ends when it is over); ``given_up``: the ball it went for
    has left its zone, or rolls at its line (a shot to block there)."""

    intercepting: bool
    target: tuple[float, float, float]
    clearing: bool = False
    given_up: bool = False


def in_zone(bx: float, by: float, attack: float, margin: float = 0.0) -> bool:
    """Whether a field point lies in the goalie's zone (:data:`ZONE_DEPTH` ×
    2 :data:`ZONE_HALF_WIDTH` in front of its own goal line), grown by ``margin``."""
    depth = attack * bx + GOAL_X
    return -margin <= depth <= ZONE_DEPTH + margin and abs(by) <= ZONE_HALF_WIDTH + margin


def crossing(ball: Ball, pose: PoseEstimate, line_x: float) -> float | None:
    """Where (field y) the ball, rolling on as the tracker estimates it (its velocity,
    decelerating by :data:`ROLLING_FRICTION`), will cross the field line ``x = line_x``; None
    unless it rolls at the line faster than :data:`SHOT_SPEED` and reaches it."""
    if ball.block == "lost":
        return None
    e = ball.estimate
    bx, by = to_field(pose, e.x, e.y)
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    vx, vy = c * e.vx - s * e.vy, s * e.vx + c * e.vy
    gap = line_x - bx
    speed = math.hypot(vx, vy)
    if gap * vx <= 0.0 or abs(vx) < SHOT_SPEED:
        return None
    travel = abs(gap) * speed / abs(vx)
    if speed * speed < 2.0 * ROLLING_FRICTION * travel:
        return None
    return by + gap * vy / vx


def goalie_module(striker: Module, head_track: Module, walk_to: Module, senses: Senses) -> Module:
    """``Goalie`` with its ``Patrol`` (``head_track`` ⊗ ``walk_to`` along its line) and the
    ``striker`` it becomes for a ball in its zone, reading the ball and the pose."""

    def goalie_observe(
        m: _GoalieMemory, b: Ball, p: PoseEstimate, attack: float, intercept: StrikerState
    ) -> GoalieState:
        line = -attack * (GOAL_X - GOALIE_LINE)
        heading = 0.0 if attack > 0 else math.pi
        kicking = m.intercepting and intercept.phase in ("kick", "kicked")
        if kicking:
            return GoalieState(True, (line, 0.0, heading), clearing=intercept.phase == "kick")
        if b.block == "lost":
            m.intercepting = False
            return GoalieState(False, (line, 0.0, heading))
        bx, by = to_field(p, b.estimate.x, b.estimate.y)
        shot = crossing(b, p, line)
        if shot is not None and abs(shot) <= 0.5 * DEFAULT_FIELD.goal_width + ZONE_MARGIN:
            y = clip(shot, -GOAL_COVER, GOAL_COVER)
        else:
            shot = None
            y = clip(0.4 * by, -GOAL_COVER, GOAL_COVER)
        target = (line, y, heading)
        if m.intercepting:
            m.intercepting = shot is None and in_zone(bx, by, attack, ZONE_MARGIN)
            return GoalieState(m.intercepting, target, given_up=not m.intercepting)
        m.intercepting = shot is None and in_zone(bx, by, attack)
        return GoalieState(m.intercepting, target)

    def goalie_start(inst: Instance) -> None:
        inst.memory.intercepting = False

    patrol = Module(
        "Patrol",
        inputs=("@target", "@go"),
        actions=(
            Concurrent(
                Invoke(head_track), Invoke(walk_to, target=lambda s: s[0]), name="head⊗walk"
            ),
        ),
        exits=(Exit(lambda s: s[1]),),
        doc="walk along the goalie's line to its target, head on the ball, until the goalie "
        "goes for the ball",
    )
    guard = Invoke(patrol, target=lambda s: s.target, go=lambda s: s.intercepting, name="patrol")
    intercept = Invoke(striker, name="intercept")
    return Module(
        "Goalie",
        inputs=(senses.ball, senses.pose, senses.attack, "Striker"),
        memory=_GoalieMemory,
        observe=goalie_observe,
        actions=(guard, intercept),
        policy=lambda s: intercept if s.intercepting else guard,
        exits=(Exit(lambda s: s.clearing, intercept), Exit(lambda s: s.given_up)),
        on_start=goalie_start,
        period=BEHAVIOUR_PERIOD,
        doc="patrol the goal line, stepping to where a shot will cross it; go for a ball in "
        "its zone; ends when that ball leaves the zone or is shot at the goal, or after the "
        "clearing kick",
    )
