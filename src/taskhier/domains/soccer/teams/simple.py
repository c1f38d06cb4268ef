"""The baseline "simple" team: walk at the ball and kick it towards the opponent goal.

Each robot's controller is a taskhier task-hierarchy run by an :class:`~taskhier.Engine` in
polling mode, one engine tick per :class:`SensorFrame` (100 Hz). Around the engine,
:class:`SimpleRobot` keeps what a Nao's lower layers would: a :class:`GameStateReceiver` fed
with the frame's GameController packets, a small :class:`WorldModel` (ball and goal), a
:class:`FallDetector` on the IMU and the walk generator
(:class:`~taskhier.domains.soccer.nao.gait.Walk`). Each tick it puts what it knows in the
engine's sensors, ticks the engine, and merges the effector values of the primitive leaves
(joint-group dicts) into one :class:`JointCommand`.

The hierarchy (⊗ concurrent; every module decides every tick, as polling does)::

    Robot ─┬─ GetUp                      fallen: play the get-up keyframes to their end
           ├─ Stand ── Head ⊗ legs ⊗ arms  not PLAYING, or penalised: stand (look in SET)
           └─ Play  ── Head ⊗ Body ⊗ arms
                       Head: Track (yaw = ball bearing) | Scan (sweep)
                       Body ─┬─ Avoid     a robot close in front or beside: step away
                             ├─ Search    ball unseen > 2 s: turn in place
                             ├─ Circle    near the ball, goal far off to one side: walk round it
                             ├─ Approach  walk to the kick spot behind the ball (nearer foot)
                             └─ Kick      wind the walk down, then play the kick keyframes

Every leaf is a :class:`~taskhier.Primitive` whose value is a function of its module's state:
the leg leaves tick the one :class:`~taskhier.domains.soccer.nao.gait.Walk` (whose state thus
persists across ticks and modules; only one leg leaf runs per tick, which the engine checks)
or read keyframes.

Effectors are joint groups: ``"head"``, ``"arms"`` and ``"legs"``, each a dict of joint
targets. Perception flows up through blocks: ``Robot`` reads ``GetUp``'s block (is a get-up
under way), ``Body`` reads ``Approach``'s (is the ball at a kick spot, for which foot) and
``Kick``'s (is a kick under way), so a kick or a get-up, once begun, is played to its end
although the parent re-decides every tick.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Final

from taskhier.core.actions import Concurrent, Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.gamecontroller.receiver import GameStateReceiver
from taskhier.domains.soccer.nao.approach import (
    SEARCH_TURN,
    approach_command,
    circle_command,
    should_circle,
)
from taskhier.domains.soccer.nao.avoid import avoid_command, should_avoid
from taskhier.domains.soccer.nao.camera import choose_camera
from taskhier.domains.soccer.nao.colours import Ends, attacked_colour
from taskhier.domains.soccer.nao.fall import FallDetector, FallSide
from taskhier.domains.soccer.nao.gait import Walk, stand_pose
from taskhier.domains.soccer.nao.geometry import clip, wrap
from taskhier.domains.soccer.nao.getup import getup_trajectory
from taskhier.domains.soccer.nao.head import HEAD_CENTRE, head_targets, scan_targets
from taskhier.domains.soccer.nao.joints import ARM_JOINTS, HEAD_JOINTS, LEG_JOINTS
from taskhier.domains.soccer.nao.keyframes import MotionPlayer, duration, interpolate
from taskhier.domains.soccer.nao.kick_spot import kickable, kicking_leg
from taskhier.domains.soccer.nao.kicks import KICK_LEFT, KICK_RIGHT
from taskhier.domains.soccer.nao.kinematics import Leg, foot_position
from taskhier.domains.soccer.nao.odometry import Odometer
from taskhier.domains.soccer.nao.places import RETURN_HEADING
from taskhier.domains.soccer.nao.robots import SeenRobots
from taskhier.domains.soccer.nao.walk_limits import MAX_TURN
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK, JointCommand, SensorFrame
from taskhier.execution.engine import Engine
from taskhier.execution.instance import Instance

SENSORS: Final = (
    "time",
    "game_state",
    "penalised",
    "fallen",
    "ball_distance",
    "ball_bearing",
    "ball_age",
    "ball_feet",
    "goal_bearing",
    "obstacle",
    "face_error",
)

#: Seconds without a sighting after which the head scans and the body searches.
HEAD_LOST: Final = 1.0
BALL_LOST: Final = 2.0
#: Smoothing of ball sightings (weight of a new one) and goal-post sightings.
BALL_GAIN: Final = 0.4
POST_GAIN: Final = 0.3
POST_MEMORY: Final = 5.0
_GOAL_HALF: Final = DEFAULT_FIELD.goal_width / 2.0

#: A kick decided on goes ahead if the ball is still within the kick spot's tolerances × this
#: after the walk has stopped (hysteresis against aborting on noise).
KICK_SLACK: Final = 1.6
#: The simple team remembers the robots it saw this long (s), moved with its odometry. The
#: rUNSWift team's perception keeps them 2 s (``runswift.perception.OBSTACLE_MEMORY``): each
#: team's own choice, made when it was written and never tuned against the other's.
SIMPLE_OBSTACLE_MEMORY: Final = 5.0
#: In READY a robot turns to face the attack direction until it is within this (rad).
FACE_TOLERANCE: Final = 0.15

_STAND_POSE: Final = stand_pose()
ARMS: Final[dict[str, float]] = {
    name: v for name, v in _STAND_POSE.items() if "Shoulder" in name or "Elbow" in name
}


# --- perception around the engine ---------------------------------------------------------


class WorldModel:
    """The ball and the opponent goal, relative to the robot, kept between sightings.

    The ball is a point ``(x, y)`` in the robot frame (the pelvis), moved by the robot's own
    odometry every tick (:class:`~taskhier.domains.soccer.nao.Odometer`) and pulled towards
    each sighting by :data:`BALL_GAIN`. :meth:`ball_feet` gives it relative to the point midway
    between the feet instead, from the leg kinematics of the measured joints: unlike the
    pelvis, that point does not rock from side to side with the walk, so foot placement uses it.

    The opponent goal's two posts are tracked the same way, by colour (:attr:`opponent`):
    slot 0 is its left post and slot 1 its right one, seen facing that goal from the field. A
    post whose side vision could not tell goes to the slot whose estimate it is nearer to
    (to the left one when neither was seen lately). The goal bearing is towards their
    midpoint when both were seen in the last :data:`POST_MEMORY` s; from one post, towards the
    point w/2 beside it across the attack direction (from the heading estimate); with none,
    the attack direction relative to the heading, which is integrated from the odometry.
    """

    __slots__ = (
        "attack",
        "ball_seen",
        "ball_x",
        "ball_y",
        "feet_x",
        "feet_y",
        "heading",
        "obstacles",
        "opponent",
        "post_seen",
        "post_x",
        "post_y",
    )

    def __init__(
        self, attack_direction: float, opponent_posts: str, heading: float = RETURN_HEADING
    ) -> None:
        self.attack = float(attack_direction)
        self.opponent = opponent_posts
        self.heading = float(heading)
        self.ball_x = 1.0
        self.ball_y = 0.0
        self.ball_seen: float | None = None
        self.feet_x = 0.0
        self.feet_y = 0.0
        self.post_x = [0.0, 0.0]
        self.post_y = [0.0, 0.0]
        self.post_seen: list[float | None] = [None, None]
        #: Robots seen lately, moved with the odometry.
        self.obstacles = SeenRobots(SIMPLE_OBSTACLE_MEMORY)

    def update(self, frame: SensorFrame, odometry: tuple[float, float, float]) -> None:
        """Take one frame: this tick's odometry, joint angles (for the feet) and sightings."""
        joints = frame.joints
        if joints:
            lx, ly, _, _ = foot_position("L", joints)
            rx, ry, _, _ = foot_position("R", joints)
            self.feet_x = 0.5 * (lx + rx)
            self.feet_y = 0.5 * (ly + ry)
        forward, left, turn = odometry
        if forward or left or turn:
            c = math.cos(turn)
            s = math.sin(turn)
            x = self.ball_x - forward
            y = self.ball_y - left
            self.ball_x = c * x + s * y
            self.ball_y = -s * x + c * y
            px, py = self.post_x, self.post_y
            for i in (0, 1):
                x = px[i] - forward
                y = py[i] - left
                px[i] = c * x + s * y
                py[i] = -s * x + c * y
            self.obstacles.move(forward, left, turn)
            self.heading = wrap(self.heading + turn)
        if not frame.sightings:
            return
        now = frame.time
        for seen in frame.sightings:
            kind = seen.kind
            if kind == "ball":
                bx = seen.distance * math.cos(seen.bearing)
                by = seen.distance * math.sin(seen.bearing)
                if self.ball_seen is None or now - self.ball_seen > HEAD_LOST:
                    self.ball_x, self.ball_y = bx, by
                else:
                    self.ball_x += BALL_GAIN * (bx - self.ball_x)
                    self.ball_y += BALL_GAIN * (by - self.ball_y)
                self.ball_seen = now
            elif kind == "post" and seen.ident == self.opponent:
                x = seen.distance * math.cos(seen.bearing)
                y = seen.distance * math.sin(seen.bearing)
                i = self._post_slot(seen.side, x, y, now)
                last = self.post_seen[i]
                if last is None or now - last > POST_MEMORY:
                    self.post_x[i], self.post_y[i] = x, y
                else:
                    self.post_x[i] += POST_GAIN * (x - self.post_x[i])
                    self.post_y[i] += POST_GAIN * (y - self.post_y[i])
                self.post_seen[i] = now
        self.obstacles.update(frame.sightings, now)

    def _post_slot(self, side: str | None, x: float, y: float, now: float) -> int:
        """0 for the left post, 1 for the right; an unlabelled post goes to the nearer one."""
        if side is not None:
            return 0 if side == "left" else 1
        fresh = [t is not None and now - t < POST_MEMORY for t in self.post_seen]
        if not any(fresh):
            return 0
        gaps = [
            math.hypot(x - self.post_x[i], y - self.post_y[i]) if fresh[i] else math.inf
            for i in (0, 1)
        ]
        return 0 if gaps[0] <= gaps[1] else 1

    def replaced(self, heading: float) -> None:
        """The robot was put somewhere else facing ``heading``: forget what was relative."""
        self.heading = wrap(heading)
        self.ball_seen = None
        self.post_seen = [None, None]
        self.obstacles.clear()

    def ball_distance(self) -> float:
        return math.hypot(self.ball_x, self.ball_y)

    def ball_bearing(self) -> float:
        return math.atan2(self.ball_y, self.ball_x)

    def ball_feet(self) -> tuple[float, float]:
        """The ball relative to the point midway between the feet, in the robot's axes."""
        return self.ball_x - self.feet_x, self.ball_y - self.feet_y

    def ball_age(self, now: float) -> float:
        """Seconds since the ball was last seen (infinite if never)."""
        return math.inf if self.ball_seen is None else now - self.ball_seen

    def obstacle(self, now: float) -> tuple[float, float] | None:
        """``(distance, bearing)`` of the nearest robot seen in the last
        :data:`SIMPLE_OBSTACLE_MEMORY` s, or None."""
        return self.obstacles.nearest(now)

    def goal_bearing(self, now: float) -> float:
        """Bearing (rad, from the heading) of the opponent goal's centre, or its direction."""
        fresh = [t is not None and now - t < POST_MEMORY for t in self.post_seen]
        px, py = self.post_x, self.post_y
        if fresh[0] and fresh[1]:
            return math.atan2(py[0] + py[1], px[0] + px[1])
        if fresh[0] or fresh[1]:
            i = 0 if fresh[0] else 1
            # Facing the goal, the right post is w/2 to the right of the centre: across the
            # attack direction, in the robot's frame.
            across = self.attack - self.heading + (-0.5 * math.pi if i == 0 else 0.5 * math.pi)
            return math.atan2(
                py[i] + _GOAL_HALF * math.sin(across), px[i] + _GOAL_HALF * math.cos(across)
            )
        return wrap(self.attack - self.heading)

    def face_error(self) -> float:
        """How far (rad) the heading estimate is from the attack direction."""
        return wrap(self.attack - self.heading)


# --- the modules' states ------------------------------------------------------------------


@dataclass
class _GetUpMemory:
    player: MotionPlayer
    kind: FallSide | None = None


@dataclass(frozen=True)
class GetUpState:
    """``busy`` while a get-up is under way; ``pose`` its joint targets this tick."""

    busy: bool
    kind: FallSide | None
    pose: Mapping[str, float]


@dataclass(frozen=True)
class HeadState:
    distance: float
    bearing: float
    age: float
    time: float


@dataclass
class _SearchMemory:
    direction: float = 0.0


@dataclass
class _ApproachMemory:
    leg: Leg = "R"


@dataclass(frozen=True)
class ApproachState:
    """The ball in the robot frame, the kicking foot, and the walk command towards the spot."""

    x: float
    y: float
    leg: Leg
    kickable: bool
    forward: float
    left: float
    turn: float


@dataclass
class _KickMemory:
    leg: Leg = "R"
    active: bool = False
    start: float | None = None


@dataclass(frozen=True)
class KickState:
    """``phase``: idle, settle (the walk winds down), strike, done or abort (ball gone)."""

    phase: str
    leg: Leg
    elapsed: float

    @property
    def busy(self) -> bool:
        return self.phase in ("settle", "strike")


@dataclass
class _BodyMemory:
    circling: bool = False
    avoiding: bool = False
    kick_leg: Leg = "R"


@dataclass(frozen=True)
class BodyState:
    choice: str
    leg: Leg


# --- the robot ----------------------------------------------------------------------------


class SimpleRobot:
    """One robot of the simple team: ``act(frame)`` once per 10 ms sensor frame.

    The robot's map has the blue goal at −x. A team defends the goal of its own colour's
    match (2010: blue team, blue goal; red team, yellow goal), so the attack direction and
    the opponent posts' colour follow the team colour in the GameController packets, which
    changes at half time; ``attack_direction`` is only the guess before the first packet.

    The field heading is known when a person has just put the robot down: facing
    ``start_heading`` at the start of each half (seen as a new half in the packets; the
    handlers' convention, by default :data:`RETURN_HEADING`) and :data:`RETURN_HEADING` when
    a penalty ends; both also clear the ball and obstacle estimates. In READY the robot
    turns to face the attack direction and stands; whether the referee then moves it, it
    cannot know. ``trace=True`` makes the engine keep each tick's execution tree.
    """

    def __init__(
        self,
        team_number: int,
        player: int,
        attack_direction: float = 0.0,
        *,
        start_heading: float = RETURN_HEADING,
        trace: bool = False,
    ) -> None:
        self.team_number = team_number
        self.player = player
        self.attack_direction = 0.0 if math.cos(attack_direction) >= 0.0 else math.pi
        self.start_heading = float(start_heading)
        self.receiver = GameStateReceiver(team_number)
        self.world = WorldModel(
            self.attack_direction, attacked_colour(self.attack_direction), self.start_heading
        )
        self.odometer = Odometer()
        self.fall_detector = FallDetector()
        self.walk = Walk()
        self.hierarchy = build_hierarchy(self.walk)
        self.engine = Engine(self.hierarchy, mode="polling", trace=trace)
        self.sensors: dict[str, Any] = dict.fromkeys(SENSORS)
        self.last_command: dict[str, Any] = {}
        self.ends = Ends()
        self._was_penalised = False

    def act(self, frame: SensorFrame) -> JointCommand:
        """One tick: update the receiver and the world model, tick the engine, merge."""
        now = frame.time
        receiver = self.receiver
        for packet in frame.game_packets:
            receiver.feed(packet, now)
        world = self.world
        state = receiver.state
        penalised = receiver.penalised(self.player)
        self._follow_colours()
        if self._was_penalised and not penalised:  # back in from the touch line
            world.replaced(RETURN_HEADING)
        self._was_penalised = penalised
        world.update(frame, self.odometer.update(frame.joints, frame.foot_sensors))
        sensors = self.sensors
        sensors["time"] = now
        sensors["game_state"] = GameState.INITIAL if state is None else state
        sensors["penalised"] = penalised
        sensors["fallen"] = self.fall_detector(frame.imu)
        sensors["ball_distance"] = world.ball_distance()
        sensors["ball_bearing"] = world.ball_bearing()
        sensors["ball_age"] = world.ball_age(now)
        sensors["ball_feet"] = world.ball_feet()
        sensors["goal_bearing"] = world.goal_bearing(now)
        sensors["obstacle"] = world.obstacle(now)
        sensors["face_error"] = world.face_error()
        command = self.engine.tick(sensors)
        self.last_command = command
        targets: dict[str, float] = {}
        for part in command.values():
            targets.update(part)
        return JointCommand(targets, choose_camera(world.ball_distance(), world.ball_age(now)))

    def _follow_colours(self) -> None:
        """Attack direction and opponent colour from our team colour; a new half means a
        person carried the robot to the touch line."""
        followed = self.ends.follow(self.receiver)
        if followed is None:
            return
        blue, new_half = followed
        attack = 0.0 if blue else math.pi
        world = self.world
        world.attack = self.attack_direction = attack
        world.opponent = attacked_colour(attack)
        if new_half:
            world.replaced(self.start_heading)
            self.odometer.reset()

    @property
    def mode(self) -> str | None:
        """What the root chose last tick: ``"getup"``, ``"stand"`` or ``"play"``."""
        root = self.engine.root
        return None if root.state is None else str(root.state)

    def path(self) -> list[str]:
        """The active instances' paths (which behaviour is running), depth first."""
        return [inst.path for inst in self.engine.instances if inst.active]


class SimpleTeam:
    """Three :class:`SimpleRobot` players of one team."""

    def __init__(self, team_number: int, attack_direction: float) -> None:
        self.team_number = team_number
        self.attack_direction = float(attack_direction)

    def robot(self, player: int) -> SimpleRobot:
        """A fresh controller for ``player`` (1–3)."""
        if not 1 <= player <= 3:
            raise ValueError(f"player must be 1, 2 or 3, got {player!r}")
        return SimpleRobot(self.team_number, player, self.attack_direction)


def simple_team(team_number: int, attack_direction: float, player: int) -> SimpleRobot:
    """A team factory (team number, attack direction, player) → controller, for matches."""
    return SimpleTeam(team_number, attack_direction).robot(player)


# --- the hierarchy ------------------------------------------------------------------------


def build_hierarchy(walk: Walk) -> Hierarchy:
    """The simple team's task-hierarchy; the leg leaves drive ``walk`` (one tick per tick)."""

    def walking(command: Callable[[Any], tuple[float, float, float]]) -> Callable[[Any], Any]:
        def legs(state: Any) -> dict[str, float]:
            forward, left, turn = command(state)
            return walk.tick(TICK, forward, left, turn)

        legs.__name__ = f"walk_{getattr(command, '__name__', 'f')}"
        return legs

    def still(_: Any) -> dict[str, float]:
        return walk.tick(TICK)

    legs_still = Primitive("legs", still, name="legs=stand")
    arms = Primitive("arms", ARMS, name="arms=down")

    # Head: track the ball while it was seen lately, else sweep.
    track = Primitive("head", lambda s: head_targets(s.distance, s.bearing), name="track")
    scan = Primitive("head", lambda s: scan_targets(s.time), name="scan")
    head = Module(
        "Head",
        inputs=("ball_distance", "ball_bearing", "ball_age", "time"),
        observe=HeadState,
        actions=(track, scan),
        policy=lambda s: track if s.age < HEAD_LOST else scan,
        doc="look at the ball, or sweep for it",
    )

    # GetUp: latches on a detected fall; plays the matching trajectory to its end.
    def getup_observe(m: _GetUpMemory, fallen: FallSide | None, now: float) -> GetUpState:
        player = m.player
        if m.kind is not None and player.done(now):
            if fallen is None:
                m.kind = None
                player.stop()
            else:  # still down after a whole get-up: again, from the start
                m.kind = fallen
                player.start(getup_trajectory(fallen), now)
        elif m.kind is None and fallen is not None:
            m.kind = fallen
            player.start(getup_trajectory(fallen), now)
        if m.kind is None:
            return GetUpState(False, None, _STAND_POSE)
        return GetUpState(True, m.kind, player.targets(now))

    def getup_start(inst: Instance) -> None:
        walk.reset()  # the gait's phase means nothing after a fall

    getup = Module(
        "GetUp",
        inputs=("fallen", "time"),
        memory=lambda: _GetUpMemory(MotionPlayer()),
        observe=getup_observe,
        partition=lambda s: s.busy,
        actions=(
            Concurrent(
                Primitive("head", lambda s: _pick(s.pose, HEAD_JOINTS), name="head=getup"),
                Primitive("arms", lambda s: _pick(s.pose, ARM_JOINTS), name="arms=getup"),
                Primitive("legs", lambda s: _pick(s.pose, LEG_JOINTS), name="legs=getup"),
                name="getup",
            ),
        ),
        exits=(Exit(lambda s: not s.busy),),
        on_start=getup_start,
        doc="play the get-up keyframes matching the fall, to their end",
    )

    # Stand: the walk winds down to the stand pose; the head looks around only in SET.
    look = Concurrent(Invoke(head), legs_still, arms, name="stand+look")
    hold = Concurrent(Primitive("head", HEAD_CENTRE, name="head=centre"), legs_still, arms)
    legs_face = Primitive(
        "legs", walking(lambda s: (0.0, 0.0, clip(s[2], -MAX_TURN, MAX_TURN))), name="face"
    )
    face = Concurrent(Invoke(head), legs_face, arms, name="face+look")

    def stand_policy(s: tuple[GameState, bool, float]) -> Concurrent:
        state, penalised, error = s
        if penalised:
            return hold
        if state is GameState.READY and abs(error) > FACE_TOLERANCE:
            return face
        return look if state in (GameState.READY, GameState.SET) else hold

    stand = Module(
        "Stand",
        inputs=("game_state", "penalised", "face_error"),
        actions=(look, hold, face),
        policy=stand_policy,
        doc="stand still; in READY turn to face the attack direction; in READY and SET look",
    )

    # Body's children.
    def search_observe(m: _SearchMemory, bearing: float) -> float:
        if m.direction == 0.0:  # turn the way the ball went, and keep turning that way
            m.direction = 1.0 if bearing >= 0.0 else -1.0
        return m.direction

    def search_start(inst: Instance) -> None:
        inst.memory.direction = 0.0

    search = Module(
        "Search",
        inputs=("ball_bearing",),
        memory=_SearchMemory,
        observe=search_observe,
        actions=(Primitive("legs", walking(lambda d: (0.0, 0.0, d * SEARCH_TURN)), name="turn"),),
        on_start=search_start,
        doc="turn in place towards where the ball was last",
    )

    def approach_observe(
        m: _ApproachMemory, ball: tuple[float, float], age: float, goal: float
    ) -> ApproachState:
        x, y = ball
        m.leg = kicking_leg(m.leg, y)
        forward, left, turn = approach_command(x, y, m.leg, goal)
        ok = age < 0.5 and kickable(x, y, m.leg)
        return ApproachState(x, y, m.leg, ok, forward, left, turn)

    approach = Module(
        "Approach",
        inputs=("ball_feet", "ball_age", "goal_bearing"),
        memory=_ApproachMemory,
        observe=approach_observe,
        partition=lambda s: (s.kickable, s.leg),
        actions=(Primitive("legs", walking(lambda s: (s.forward, s.left, s.turn)), name="walk"),),
        doc="walk to the kick spot of the nearer foot",
    )

    circle = Module(
        "Circle",
        inputs=("ball_distance", "ball_bearing", "goal_bearing"),
        actions=(Primitive("legs", walking(lambda s: circle_command(*s)), name="walk_round"),),
        doc="walk round the ball, facing it, until the goal is ahead",
    )

    kick_frames = {"L": KICK_LEFT, "R": KICK_RIGHT}
    kick_time = duration(KICK_RIGHT)

    def kick_observe(
        m: _KickMemory, now: float, ball: tuple[float, float], age: float
    ) -> KickState:
        if not m.active:
            return KickState("idle", m.leg, 0.0)
        if m.start is None:
            if not walk.standing:
                return KickState("settle", m.leg, 0.0)
            if age > 0.5 or not kickable(ball[0], ball[1], m.leg, KICK_SLACK):
                return KickState("abort", m.leg, 0.0)
            m.start = now
        elapsed = now - m.start
        return KickState("strike" if elapsed < kick_time else "done", m.leg, elapsed)

    def kick_start(inst: Instance) -> None:
        memory: _KickMemory = inst.memory
        assert inst.call is not None
        memory.leg = inst.call.params["leg"]
        memory.active = True
        memory.start = None

    def kick_stop(inst: Instance) -> None:
        memory: _KickMemory = inst.memory
        memory.active = False
        memory.start = None

    def strike(s: KickState) -> dict[str, float]:
        return interpolate(kick_frames[s.leg], s.elapsed)

    settle = Primitive("legs", still, name="settle")
    swing = Primitive("legs", strike, name="strike")
    kick = Module(
        "Kick",
        inputs=("time", "ball_feet", "ball_age"),
        memory=_KickMemory,
        observe=kick_observe,
        partition=lambda s: s.busy,
        actions=(settle, swing),
        policy=lambda s: swing if s.phase == "strike" else settle,
        exits=(Exit(lambda s: s.phase in ("done", "abort", "idle")),),
        on_start=kick_start,
        on_interrupt=kick_stop,
        doc="wind the walk down to a stand, then play the kick with the chosen foot",
    )

    avoid = Module(
        "Avoid",
        inputs=("obstacle",),
        actions=(Primitive("legs", walking(avoid_command), name="step_aside"),),
        doc="step back and aside from a robot close in front",
    )

    moves = {
        "search": Invoke(search),
        "avoid": Invoke(avoid),
        "approach": Invoke(approach),
        "circle": Invoke(circle),
    }
    kicks = {leg: Invoke(kick, leg=leg, name=f"Kick({leg})") for leg in ("L", "R")}

    def body_observe(
        m: _BodyMemory,
        age: float,
        distance: float,
        goal: float,
        obstacle: tuple[float, float] | None,
        spot: tuple[bool, Leg],
        kicking: bool,
    ) -> BodyState:
        at_spot, leg = spot
        if kicking:  # a kick under way goes on, with its foot
            return BodyState("kick", m.kick_leg)
        m.avoiding = should_avoid(m.avoiding, obstacle)
        if m.avoiding:
            return BodyState("avoid", leg)
        if age > BALL_LOST:
            m.circling = False
            return BodyState("search", leg)
        m.circling = should_circle(m.circling, distance, goal)
        if m.circling:
            return BodyState("circle", leg)
        if at_spot:
            m.kick_leg = leg
            return BodyState("kick", leg)
        return BodyState("approach", leg)

    def body_policy(s: BodyState) -> Invoke:
        return kicks[s.leg] if s.choice == "kick" else moves[s.choice]

    body = Module(
        "Body",
        inputs=("ball_age", "ball_distance", "goal_bearing", "obstacle", "Approach", "Kick"),
        memory=_BodyMemory,
        observe=body_observe,
        actions=(*moves.values(), *kicks.values()),
        policy=body_policy,
        doc="search, avoid, approach, circle or kick",
    )

    play = Module(
        "Play",
        actions=(Concurrent(Invoke(head), Invoke(body), arms, name="head+body"),),
        doc="the head and the body at once",
    )

    modes = {"getup": Invoke(getup), "stand": Invoke(stand), "play": Invoke(play)}

    def robot_observe(game_state: GameState, penalised: bool, getting_up: bool) -> str:
        if getting_up:
            return "getup"
        if penalised or game_state is not GameState.PLAYING:
            return "stand"
        return "play"

    robot = Module(
        "Robot",
        inputs=("game_state", "penalised", "GetUp"),
        observe=robot_observe,
        actions=tuple(modes.values()),
        policy=modes,
        doc="get up, stand, or play",
    )
    return Hierarchy(robot, sensors=SENSORS)


def _pick(pose: Mapping[str, float], names: tuple[str, ...]) -> dict[str, float]:
    return {n: pose[n] for n in names}
