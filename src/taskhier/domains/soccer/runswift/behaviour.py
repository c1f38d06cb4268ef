"""The rUNSWift 2010 team's behaviour levels, from the game controller down to the walk
(paper Fig. 6), built on the motion levels of :mod:`.motion`.

::

    GameController ── ⊗ Player1 … Player3            (one branch per robot, each in its scope)
    Player ─┬─ GetUp            fallen
            ├─ StandStill       penalised
            ├─ Ready            READY: walk to the kick-off position
            ├─ Stand            INITIAL, SET, FINISHED: stand, the head tracks the ball
            └─ Role             PLAYING
    Role ───┬─ Goalie           player 1
            ├─ Striker          Algorithm 1 (decision tree with hysteresis T1, T2)
            └─ Supporter
    Striker ┬─ Search           ball lost: turn, head sweeping
            ├─ Localise ⊕ ApproachBall
            └─ Kick(L) | Kick(R)
    Goalie ─┬─ Patrol           on its line, where the ball will cross it
            └─ Striker          the ball in its zone

Every mode has natural exits (the striker after its kick, when its ball is lost or a
teammate is closer; the supporter when the ball comes close or is forgotten; the goalie when
the ball leaves its zone or after a clearance), so hierarchical execution re-runs Algorithm 1
as the game goes, as polling does.
    ApproachBall ── HeadTrack ⊗ Body      Localise ── LookAround ⊗ Body
    Body (walk types: straight, slow, circle, align) ── Walk ── LeftLeg ⊗ RightLeg ── motors

Behaviour modules decide every :data:`BEHAVIOUR_PERIOD` ticks (about the camera's 30 Hz);
the walk, legs and motors every 10 ms tick. Perception modules (:mod:`.perception`) feed the
ball and the pose to whichever module reads them.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import Any, Final, NamedTuple

from taskhier.core.actions import Action, Concurrent, Invoke, Sequential
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.approach import (
    SEARCH_TURN,
    approach_command,
    circle_command,
    should_circle,
)
from taskhier.domains.soccer.nao.avoid import avoid_command, blocked, should_avoid
from taskhier.domains.soccer.nao.geometry import clip, wrap
from taskhier.domains.soccer.nao.head import HEAD_CENTRE, head_targets, scan_targets
from taskhier.domains.soccer.nao.kick_spot import kickable, kicking_leg
from taskhier.domains.soccer.nao.kinematics import Leg
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_LEFT, MAX_TURN
from taskhier.domains.soccer.runswift.motion import (
    HEAD,
    Motion,
    getup_module,
    hold,
    kick_module,
    motors,
    still,
    walk_module,
)
from taskhier.domains.soccer.runswift.perception import (
    Ball,
    Obstacle,
    ball_tracker,
    localiser,
    obstacles,
)
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.execution.instance import Instance
from taskhier.perception import BallTracker, PoseEstimate
from taskhier.policies import ROLE_CONSTANTS, DecisionTree, role_tree

#: Behaviour decides every 3 ticks of 10 ms (33 Hz, about the camera's 30 Hz).
BEHAVIOUR_PERIOD: Final = 3
#: Sensors every player reads (in its scope, e.g. ``P2.time``); the root reads ``game_state``.
PLAYER_SENSORS: Final = (
    "time",
    "motion",
    "perception",
    "cop",
    "fallen",
    "game_state",
    "penalised",
    "kickoff",
    "attack",
    "player",
    "other_ball_distance",
)
#: The striker kicks when the opponent goal is within this bearing (rad).
KICK_AIM: Final = 0.35
#: The striker's phases in which it runs its kick: ready to start it, and under way.
KICKING: Final = ("ready", "kick")
#: An approach is repeated (after localising, if the localiser asks for it) every so many
#: seconds.
APPROACH_TIME: Final = 8.0
#: The longest look for goal posts (s); it ends sooner as soon as the localiser is localised.
LOCALISE_MAX: Final = 2.0
#: Nearer the ball than this (m) the walk slows down.
SLOW_NEAR: Final = 0.8
#: Within this distance of the ball (m) the striker contests it instead of stepping round
#: the robots there.
CONTEST: Final = 0.6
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
#: Seconds after the last sighting when the ball's distance stops counting for the role (the
#: role's tolerance of a lost ball; the supporter exits when it is exceeded).
BALL_FORGOTTEN: Final = 6.0
SUPPORT_BEHIND: Final = 1.0
SUPPORT_SIDE: Final = 1.0
_GOAL_X: Final = DEFAULT_FIELD.half_length

PLAYER_POLICY: Final = """\
if getting_up: getup  [fallen]
elif penalised: stand_still  [penalised]
elif game_state == 'READY': ready  [ready]
elif game_state == 'PLAYING': role  [playing]
else: stand  [waiting]
"""
"""The player module's policy: how it reacts to its game state (paper §III)."""


def to_robot(pose: PoseEstimate, x: float, y: float) -> tuple[float, float]:
    """A field point in the robot's frame (x ahead, y left)."""
    dx, dy = x - pose.x, y - pose.y
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return c * dx + s * dy, -s * dx + c * dy


def to_field(pose: PoseEstimate, x: float, y: float) -> tuple[float, float]:
    """A robot-frame point on the field."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return pose.x + c * x - s * y, pose.y + s * x + c * y


def goal_bearing(pose: PoseEstimate, attack: float) -> float:
    """Bearing (rad) of the opponent goal's centre; ``attack`` is +1 attacking +x, else −1."""
    gx, gy = to_robot(pose, attack * _GOAL_X, 0.0)
    return math.atan2(gy, gx)


def walk_to_command(
    pose: PoseEstimate, target: tuple[float, float, float]
) -> tuple[float, float, float, bool]:
    """``(forward, left, turn, arrived)`` per step towards a field pose: turn and walk while
    far, then step onto it and turn to its heading."""
    dx, dy = to_robot(pose, target[0], target[1])
    distance = math.hypot(dx, dy)
    turn_left = wrap(target[2] - pose.theta)
    if distance > 0.3:
        aim = math.atan2(dy, dx)
        speed = clip(1.0 - abs(aim) / 0.9, 0.0, 1.0) * clip(distance / 0.5, 0.3, 1.0)
        return MAX_FORWARD * speed, 0.0, clip(0.8 * aim, -MAX_TURN, MAX_TURN), False
    if distance < 0.12 and abs(turn_left) < 0.3:
        return 0.0, 0.0, 0.0, True
    forward = clip(0.5 * dx, -0.03, 0.03)
    left = clip(0.5 * dy, -MAX_LEFT, MAX_LEFT)
    return forward, left, clip(0.5 * turn_left, -MAX_TURN, MAX_TURN), False


# --- states -------------------------------------------------------------------------------


class HeadState(NamedTuple):
    """Where the head looks this tick and whether it is tracking the ball."""

    tracking: bool
    head: dict[str, float]

    def __repr__(self) -> str:
        return f"HeadState({'tracking' if self.tracking else 'sweeping'})"


class WalkTarget(NamedTuple):
    """A walk towards a field pose."""

    forward: float
    left: float
    turn: float
    arrived: bool

    def __repr__(self) -> str:
        return f"WalkTarget({_walk_text(self)}, arrived={self.arrived})"


class BodyState(NamedTuple):
    """The approach's walk type and its command this tick."""

    walk_type: str
    forward: float
    left: float
    turn: float

    def __repr__(self) -> str:
        return f"BodyState({self.walk_type}, {_walk_text(self)})"


@dataclass
class _Timer:
    start: float | None = None


class TimedState(NamedTuple):
    """Seconds since the invocation began, and what ends it."""

    elapsed: float
    done: bool


@dataclass
class _LegChoice:
    leg: Leg = "R"
    circling: bool = False
    avoiding: bool = False

    def update(self, ball: Ball) -> Leg:
        """The kicking foot follows the ball's side, with a dead band against dithering."""
        self.leg = kicking_leg(self.leg, ball.feet_y)
        return self.leg


@dataclass
class _StrikerMemory(_LegChoice):
    """The leg choice, and what this invocation has seen: its kick begun, its ball."""

    kicking: bool = False
    saw_ball: bool = False


class StrikerState(NamedTuple):
    """``phase``: search, approach, ready (to kick with ``leg``) or kick (under way), or why
    it ends: kicked (its kick played to the end) or lost (the ball it had); ``localised`` for
    the ⊕ order; ``role``: what Algorithm 1 picks for this robot as striker now (the Role's
    goal reads it)."""

    phase: str
    leg: Leg
    localised: bool
    role: str = "striker"


class SupporterState(NamedTuple):
    """Where to cover; ``role``: Algorithm 1's pick for this robot as supporter now;
    ``forgotten``: the ball it had is lost beyond the role's tolerance."""

    target: tuple[float, float, float]
    role: str
    forgotten: bool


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


class PlayerState(NamedTuple):
    """What the player reacts to (and the ball's block: reading the tracker every tick keeps
    the filters integrating the odometry whatever the player does)."""

    game_state: str
    penalised: bool
    getting_up: bool
    ball: str


def follow(
    walk: Module, power: float = 1.0, *, instance: str | None = None, name: str | None = None
) -> Invoke:
    """Invoke the walk with the caller's state's ``forward``, ``left`` and ``turn``, every
    tick (a walk type whose parameters are set by state)."""
    return Invoke(
        walk,
        forward=lambda s: s.forward,
        left=lambda s: s.left,
        turn=lambda s: s.turn,
        power=power,
        instance=instance,
        name=name,
    )


def role_distance(ball: Ball) -> float:
    """The ball distance the role decision uses: the tracker's estimate, even while the eye
    is off the ball (localising), until it is :data:`BALL_FORGOTTEN` s old."""
    return math.inf if ball.estimate.age > BALL_FORGOTTEN else ball.distance


def kick_ready(ball: Ball, leg: Leg, goal: float) -> bool:
    """Whether the ball sits at ``leg``'s kick spot with the goal ahead."""
    return ball.block != "lost" and kickable(ball.feet_x, ball.feet_y, leg) and abs(goal) < KICK_AIM


def in_zone(bx: float, by: float, attack: float, margin: float = 0.0) -> bool:
    """Whether a field point lies in the goalie's zone (:data:`ZONE_DEPTH` ×
    2 :data:`ZONE_HALF_WIDTH` in front of its own goal line), grown by ``margin``."""
    depth = attack * bx + _GOAL_X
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


# --- the hierarchy ------------------------------------------------------------------------


def build_hierarchy(
    players: Sequence[int] = (1, 2, 3),
    *,
    thresholds: dict[str, float] | None = None,
) -> Hierarchy:
    """The team's task-hierarchy: a game controller over one scoped player per robot.

    ``thresholds`` are Algorithm 1's T1 and T2 (m); zeros remove its hysteresis. T2 may not
    exceed T1: a striker and a supporter would then both end through their goals."""
    constants = thresholds or ROLE_CONSTANTS
    t1, t2 = constants.get("T1"), constants.get("T2")
    if t1 is None or t2 is None or t2 > t1:
        raise ValueError(f"thresholds: expected T1 >= T2 (metres), got {constants!r}")
    role_label = role_tree(constants).compile("attrs")

    def algorithm_1(role: str, b: Ball, other: float) -> str:
        """What Algorithm 1 picks for this robot if its role now is ``role``."""
        return str(role_label(RoleState(0, role, role, role_distance(b), other)))

    ball = ball_tracker()
    pose = localiser()
    robots = obstacles()
    walk = walk_module()

    def timed(limit: float, early: Any = None) -> dict[str, Any]:
        """A module's timer: ``elapsed`` since its invocation, ``done`` after ``limit`` s or
        when ``early(inputs…)`` holds."""

        def observe(m: _Timer, now: float, *inputs: Any) -> TimedState:
            if m.start is None:
                m.start = now
            elapsed = now - m.start
            done = elapsed >= limit or (early is not None and early(elapsed, *inputs))
            return TimedState(elapsed, done)

        def restart(inst: Instance) -> None:
            inst.memory.start = None

        return {
            "memory": _Timer,
            "observe": observe,
            "on_start": restart,
            "exits": (Exit(lambda s: s.done),),
        }

    # Heads: track the ball, or sweep (to find it, or to see goal posts).
    track = Concurrent(*motors(HEAD, "head"), name="track")
    sweep = Concurrent(*motors(HEAD, "head"), name="sweep")

    def head_observe(b: Ball, now: float) -> HeadState:
        if b.block == "lost":
            return HeadState(False, scan_targets(now))
        return HeadState(True, head_targets(b.distance, b.bearing))

    head_track = Module(
        "HeadTrack",
        inputs=(ball, "time"),
        observe=head_observe,
        actions=(track, sweep),
        policy=lambda s: track if s.tracking else sweep,
        period=BEHAVIOUR_PERIOD,
        doc="the head follows the ball; sweeps when it is lost",
    )
    look_around = Module(
        "LookAround",
        inputs=("time",),
        observe=lambda now: HeadState(False, scan_targets(now)),
        actions=(Concurrent(*motors(HEAD, "head"), name="sweep"),),
        doc="the head sweeps for goal posts (the eye is off the ball)",
    )

    # WalkTo: a field pose, from the localiser (READY, the supporter, the goalie's patrol).
    def walk_to_observe(
        target: tuple[float, float, float], p: PoseEstimate, near: Obstacle
    ) -> WalkTarget:
        if near is not None and blocked(near):
            return WalkTarget(*avoid_command(near), False)
        return WalkTarget(*walk_to_command(p, target))

    walk_to = Module(
        "WalkTo",
        inputs=("@target", pose, robots),
        observe=walk_to_observe,
        partition=lambda s: s.arrived,
        actions=(follow(walk),),
        period=BEHAVIOUR_PERIOD,
        doc="walk to a field position and heading, stepping round robots in the way",
    )

    # Body: the approach's walk types, parameters set by state.
    def body_observe(
        m: _LegChoice, b: Ball, p: PoseEstimate, attack: float, near: Obstacle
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
    body = Module(
        "Body",
        inputs=(ball, pose, "attack", robots),
        memory=_LegChoice,
        observe=body_observe,
        actions=tuple(walk_types.values()),
        policy=lambda s: walk_types[s.walk_type],
        period=BEHAVIOUR_PERIOD,
        doc="walk at the ball, slow near it, circle to face the goal, align for the kick, "
        "step round a robot in the way",
    )

    approach_ball = Module(
        "ApproachBall",
        inputs=("time", ball, pose, "attack", "@leg"),
        actions=(Concurrent(Invoke(head_track), Invoke(body), name="head⊗body"),),
        **timed(
            APPROACH_TIME,
            lambda _, b, p, attack, leg: (
                b.block == "lost" or kick_ready(b, leg, goal_bearing(p, attack))
            ),
        ),
        doc="head tracks the ball while the body walks to it, until the ball is at the "
        "striker's kicking foot (or lost)",
    )
    localise = Module(
        "Localise",
        inputs=("time", pose),
        actions=(Concurrent(Invoke(look_around), Invoke(body), name="look⊗body"),),
        **timed(LOCALISE_MAX, lambda _, p: p.block == "localised"),
        doc="look for the goal posts (taking the eye off the ball) while walking on, until "
        "the localiser is localised",
    )
    search = Module(
        "Search",
        inputs=(ball,),
        actions=(
            Concurrent(
                Invoke(look_around),
                Invoke(walk, forward=0.0, left=0.0, turn=SEARCH_TURN, power=1.0),
                name="sweep⊗turn",
            ),
        ),
        exits=(Exit(lambda b: b.block != "lost"),),
        doc="turn on the spot with the head sweeping until the ball is seen",
    )
    kick = kick_module(walk)
    kicks = {leg: Invoke(kick, instance=f"Kick{leg}", leg=leg, name=f"kick({leg})") for leg in "LR"}

    def approach_order(s: StrikerState, remaining: Sequence[Invoke]) -> Invoke:
        first = "ApproachBall" if s.localised else "Localise"
        return next((r for r in remaining if r.instance == first), remaining[0])

    localise_and_approach = Sequential(
        Invoke(localise),
        Invoke(approach_ball, leg=lambda s: s.leg),
        choose=approach_order,
        name="localise⊕approach",
    )

    def striker_observe(
        m: _StrikerMemory,
        b: Ball,
        p: PoseEstimate,
        attack: float,
        kick_l: bool,
        kick_r: bool,
        other: float,
    ) -> StrikerState:
        localised = p.block == "localised"
        if kick_l or kick_r:
            m.kicking = True
            return StrikerState("kick", "L" if kick_l else "R", localised)
        if m.kicking:
            return StrikerState("kicked", m.leg, localised)
        leg = m.update(b)
        role = algorithm_1("striker", b, other)
        if b.block == "lost":
            return StrikerState("lost" if m.saw_ball else "search", leg, localised, role)
        m.saw_ball = True
        if kick_ready(b, leg, goal_bearing(p, attack)):
            return StrikerState("ready", leg, localised, role)
        return StrikerState("approach", leg, localised, role)

    def striker_start(inst: Instance) -> None:
        inst.memory.kicking = inst.memory.saw_ball = False

    striker_actions: dict[str, Action] = {
        "search": Invoke(search),
        "approach": localise_and_approach,
    }
    striker = Module(
        "Striker",
        inputs=(ball, pose, "attack", "KickL", "KickR", "other_ball_distance"),
        memory=_StrikerMemory,
        observe=striker_observe,
        actions=(*striker_actions.values(), *kicks.values()),
        policy=lambda s: kicks[s.leg] if s.phase in KICKING else striker_actions[s.phase],
        exits=(Exit(lambda s: s.phase in ("kicked", "lost")),),
        on_start=striker_start,
        period=BEHAVIOUR_PERIOD,
        doc="search for the ball, approach it from the right side, kick towards the goal; "
        "ends after the kick or when the ball it had is lost",
    )

    def support_target(b: Ball, p: PoseEstimate, attack: float) -> tuple[float, float, float]:
        if b.block == "lost":
            return -attack * 1.0, 0.0, 0.0 if attack > 0 else math.pi
        bx, by = to_field(p, b.estimate.x, b.estimate.y)
        side = -1.0 if by > 0 else 1.0
        x = clip(bx - attack * SUPPORT_BEHIND, -_GOAL_X + 0.5, _GOAL_X - 0.5)
        y = clip(
            by + side * SUPPORT_SIDE,
            -DEFAULT_FIELD.half_width + 0.3,
            DEFAULT_FIELD.half_width - 0.3,
        )
        return x, y, math.atan2(by - y, bx - x)

    @dataclass
    class _SupporterMemory:
        had_ball: bool = False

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

    supporter = Module(
        "Supporter",
        inputs=(ball, pose, "attack", "other_ball_distance"),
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

    def goalie_observe(
        m: _GoalieMemory, b: Ball, p: PoseEstimate, attack: float, intercept: StrikerState
    ) -> GoalieState:
        line = -attack * (_GOAL_X - GOALIE_LINE)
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
    goalie = Module(
        "Goalie",
        inputs=(ball, pose, "attack", "Striker"),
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

    # What the player's policy would choose now (a fall counting as getting up): the modes
    # exit when it changes, so that hierarchical execution, too, follows the game.
    player_labels = DecisionTree.parse(PLAYER_POLICY).compile("attrs")
    situation = Module(
        "Situation",
        inputs=("game_state", "penalised", "fallen"),
        observe=lambda state, penalised, fallen: player_labels(
            PlayerState(state.name, penalised, fallen is not None, "")
        ),
        doc="the player's mode by its policy: getup, stand_still, ready, role or stand",
    )

    # The Role gives each field role Algorithm 1 as its goal: it ends when Algorithm 1 would
    # pick the other role for this robot now (the same tree and thresholds as the policy).
    roles: dict[str, Invoke] = {
        "striker": Invoke(striker, Exit(striker_yields)),
        "supporter": Invoke(supporter, Exit(supporter_takes_over)),
        "goalie": Invoke(goalie),
    }

    @dataclass
    class _RoleMemory:
        role: str | None = None

    def role_observe(m: _RoleMemory, player: int, b: Ball, other: float, mode: str) -> RoleState:
        distance = role_distance(b)
        return RoleState(player, m.role, m.role or "striker", distance, other, mode)

    class RolePolicy:
        """Algorithm 1 for players 2 and 3, goalie for player 1; remembers the last role.

        It decides on the role chosen last, even when that was earlier in this tick (a role
        that ended at once through its goal is then followed by the other)."""

        def choose(self, inst: Instance) -> Action:
            s: RoleState = inst.state
            last: str | None = inst.memory.role
            label = (
                "goalie"
                if s.player == 1
                else role_label(s._replace(role=last, last_role=last or "striker"))
            )
            inst.memory.role = label
            return roles[label]

    role = Module(
        "Role",
        inputs=("player", ball, "other_ball_distance", situation),
        memory=_RoleMemory,
        observe=role_observe,
        actions=tuple(roles.values()),
        policy=RolePolicy(),
        exits=(Exit(lambda s: s.mode != "role"),),
        period=BEHAVIOUR_PERIOD,
        doc="goalie for player 1; striker or supporter by Algorithm 1 (hysteresis T1, T2)",
    )

    getup = getup_module()
    stand = Module(
        "Stand",
        inputs=(situation,),
        actions=(Concurrent(Invoke(head_track), still(walk), name="stand⊗look"),),
        exits=(Exit(lambda mode: mode != "stand"),),
        doc="stand; the head may move (SET)",
    )
    stand_still = Module(
        "StandStill",
        inputs=(situation,),
        actions=(Concurrent(*hold(HEAD, HEAD_CENTRE, "centre"), still(walk), name="still"),),
        exits=(Exit(lambda mode: mode != "stand_still"),),
        doc="penalised: stand still, head centred",
    )
    ready = Module(
        "Ready",
        inputs=("kickoff", situation),
        actions=(
            Concurrent(Invoke(look_around), Invoke(walk_to, target=lambda s: s[0]), name="go"),
        ),
        exits=(Exit(lambda s: s[1] != "ready"),),
        doc="READY: walk to the kick-off position, looking around to localise",
    )
    modes: dict[Hashable, Invoke] = {
        "getup": Invoke(getup),
        "stand_still": Invoke(stand_still),
        "ready": Invoke(ready),
        "role": Invoke(role),
        "stand": Invoke(stand),
    }
    player_tree = DecisionTree.parse(PLAYER_POLICY).bind(modes)
    player = Module(
        "Player",
        inputs=("game_state", "penalised", "GetUp", ball),
        observe=lambda state, penalised, busy, b: PlayerState(state.name, penalised, busy, b.block),
        actions=tuple(modes.values()),
        policy=player_tree.as_policy(),
        doc="react to the robot's game state: walk in, stand, play, get up",
    )

    branches = [Invoke(player, instance=f"Player{n}", scope=f"P{n}") for n in players]
    launch: Action = branches[0] if len(branches) == 1 else Concurrent(*branches, name="players")
    root = Module(
        "GameController",
        inputs=("game_state",),
        observe=lambda state: state.name,
        actions=(launch,),
        doc="the game states; every state runs the players concurrently (paper Fig. 2)",
    )
    return Hierarchy(root, sensors=PLAYER_SENSORS)


def _walk_text(s: WalkTarget | BodyState) -> str:
    return f"forward={s.forward * 100:.1f} cm, left={s.left * 100:.1f} cm, turn={s.turn:.2f}"


def striker_yields(s: StrikerState) -> bool:
    """The striker's goal from the Role: Algorithm 1 would hand over to the teammate now."""
    return s.role != "striker"


def supporter_takes_over(s: SupporterState) -> bool:
    """The supporter's goal from the Role: Algorithm 1 would make this robot striker now."""
    return s.role != "supporter"


__all__ = ["BEHAVIOUR_PERIOD", "PLAYER_SENSORS", "Motion", "build_hierarchy"]
