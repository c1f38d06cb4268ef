"""The rUNSWift 2010 team as deployed: one task-hierarchy per robot, ticked once per 10 ms.

Each robot runs the game controller over its own player branch (in its scope, e.g. ``P2``):
the root reads that robot's own GameController packets, the branch commands that robot's 21
joints. Everything the robot knows comes through its hierarchy's perception modules
(:mod:`.perception`): the game from its packets, odometry from its leg joints, the ball and
its pose from its images, falls from its IMU, its teammates from their messages. Around its
engine the robot does only what the Nao's hardware and radio would: it hands the frame to the
engine as sensors, feeds back the walk request its command carried (the walk generator takes
it up next tick), picks the camera, and sends its report on the transport the runtime gave
it, returning the bytes with its command. The paper's view of one game controller over the
three players is :func:`~.hierarchy.build_hierarchy` with its defaults.
"""

from __future__ import annotations

import math
from typing import Any

from taskhier.core.module import InstancePolicy
from taskhier.domains.soccer.comms import (
    BallReport,
    DeliveryModel,
    LockstepPort,
    PoseReport,
    Report,
    Role,
    TeamLink,
    TeammateBoard,
    Transport,
)
from taskhier.domains.soccer.nao import choose_camera
from taskhier.domains.soccer.runswift.gait import WALK_REQUEST, WALK_REQUEST_SENSOR
from taskhier.domains.soccer.runswift.hierarchy import build_hierarchy
from taskhier.domains.soccer.runswift.perception import GOALIE, PLAYERS, Ball, GameInfo
from taskhier.domains.soccer.runswift.role import role_distance
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.execution.clock import ManualClock
from taskhier.execution.engine import Engine, Mode
from taskhier.execution.trace import TickRecord
from taskhier.perception import PoseEstimate


class RunswiftRobot:
    """One robot's controller: :meth:`act` takes its frame and returns its joint command
    (with the team messages it sent).

    The robots' map has the blue goal at −x; a team defends the goal of its colour's match
    (2010: blue team, blue goal), so the attack direction follows the robot's team colour in
    its GameController packets (it changes at half time); ``attack_direction`` (0: towards
    +x) is the guess before the first packet. At the start of each half the handlers put the
    robot on its touch line (:data:`~.nao.places.START_X`, facing the field): the localiser
    starts there. In READY it walks to its kick-off place; whether the referee moved it at
    SET it does not know (the localiser's sensor resetting copes).
    ``mode`` is the engine's execution mode; ``thresholds`` Algorithm 1's T1 and T2;
    ``trace=True`` keeps each tick's execution tree (:meth:`tree`); ``seed`` its filters'.
    Its messages go out on ``transport`` (default: a :class:`~.comms.LockstepPort` with the
    rate limit of ``comms``); :meth:`connect` gives it another. ``striker_policy`` replaces
    the Striker's hand-coded policy (a learned one, :mod:`taskhier.domains.soccer.learned`).
    """

    def __init__(
        self,
        team_number: int,
        attack_direction: float = 0.0,
        player: int = 2,
        *,
        mode: Mode | str = Mode.POLLING,
        thresholds: dict[str, float] | None = None,
        trace: bool = False,
        seed: int = 0,
        comms: DeliveryModel | None = None,
        transport: Transport | None = None,
        striker_policy: InstancePolicy | None = None,
    ) -> None:
        self.team_number = team_number
        self.player = player
        self.prefix = f"P{player}."
        guess = 1.0 if math.cos(attack_direction) >= 0.0 else -1.0
        self.hierarchy = build_hierarchy(
            (player,),
            thresholds=thresholds,
            team_number=team_number,
            attack_guess=guess,
            seed=seed,
            striker_policy=striker_policy,
        )
        self.clock = ManualClock()
        self.engine = Engine(self.hierarchy, mode=mode, trace=trace, clock=self.clock)
        self.link = TeamLink(team_number, player, transport or LockstepPort(comms))
        self.field_players = tuple(q for q in PLAYERS if q not in (GOALIE, player))
        """The teammates whose ball distance Algorithm 1 compares with this robot's."""
        prefix = self.prefix
        self.sensors: dict[str, Any] = {"player": player, prefix + "player": player}
        self.sensors[prefix + WALK_REQUEST_SENSOR] = None
        senses = self.engine.perception
        self._ball = senses[(prefix, "BallTracker")]
        self._pose = senses[(prefix, "Localiser")]
        self._game = senses[(prefix, "GameInfo")]
        self._fallen = senses[(prefix, "FallDetector")]
        self._teammates = senses[(prefix, "Teammates")]
        self._role = self.engine.instance(f"GameController/Player{player}/Role")
        self._walk_key = prefix + WALK_REQUEST
        self._frame_keys = tuple(
            prefix + name
            for name in (
                "time",
                "game_packets",
                "joints",
                "foot_sensors",
                "imu",
                "sightings",
                "team_packets",
            )
        )
        """The scoped sensor names a frame fills, in :meth:`act`'s order (made once, not
        seven concatenations and their hashes every tick)."""
        self._walk_sensor = prefix + WALK_REQUEST_SENSOR
        cut = len(prefix)
        self._joint_of = {e: e[cut:] for e in self.hierarchy.effectors(self.hierarchy.root)}
        """Each effector of the hierarchy by the joint name the world knows it by (made once:
        a slice of every effector every tick cost a new string and its hash)."""

    def connect(self, transport: Transport) -> None:
        """Send from now on over ``transport`` (what was heard is kept)."""
        self.link.transport = transport

    # ----------------------------------------------------------------- one tick
    def act(self, frame: SensorFrame) -> JointCommand:
        """One tick: the frame's readings, packets and messages go in as sensors, the
        hierarchy runs, then this robot's report goes out."""
        sensors, now = self.sensors, frame.time
        time, game, joints, feet, imu, sightings, team = self._frame_keys
        sensors["time"] = sensors[time] = now
        sensors["game_packets"] = sensors[game] = frame.game_packets
        sensors[joints] = frame.joints
        sensors[feet] = frame.foot_sensors
        sensors[imu] = frame.imu
        sensors[sightings] = frame.sightings
        sensors[team] = frame.team_packets
        self.clock.set(now)
        command = self.engine.tick(sensors)
        sensors[self._walk_sensor] = command.pop(self._walk_key, None)
        sent = self.link.send(now, self._report()) if self.link.ready(now) else None
        joint_of = self._joint_of
        targets = {joint_of[effector]: value for effector, value in command.items()}
        return JointCommand(targets, self._camera(), () if sent is None else (sent,))

    def _report(self) -> Report:
        """What this robot tells its teammates after its tick: its ball (when Algorithm 1
        would count it), its pose, its state and its role."""
        ball = self.ball()
        seen = None
        if math.isfinite(role_distance(ball)):
            seen = BallReport(ball.distance, ball.bearing, ball.estimate.age)
        pose = self.pose()
        role = self.role()
        return Report(
            ball=seen,
            pose=PoseReport(pose.x, pose.y, pose.theta),
            localised=pose.block == "localised",
            fallen=self._fallen.state is not None,
            penalised=self.game().penalised,
            role=Role[role.upper()] if role else Role.NONE,
        )

    def _camera(self) -> int:
        """One camera at a time: the bottom one for a ball tracked close by."""
        ball = self.ball().estimate
        return choose_camera(ball.distance, ball.age)

    # ----------------------------------------------------------------- inspection
    def ball(self) -> Ball:
        """The ball as this robot's tracker module saw it in the last tick."""
        ball: Ball = self._ball.state
        return ball

    def pose(self) -> PoseEstimate:
        """The field pose as this robot's localiser module estimated it in the last tick."""
        pose: PoseEstimate = self._pose.state
        return pose

    def game(self) -> GameInfo:
        """The game as this robot's GameController packets told it, as of the last tick."""
        info: GameInfo = self._game.state
        return info

    def board(self) -> TeammateBoard | None:
        """The last message heard from each teammate, as this robot's ``Teammates`` module
        keeps it (None before its first tick)."""
        board: TeammateBoard | None = self._teammates.memory.board
        return board

    def tree(self) -> TickRecord:
        """The last tick's execution tree: the game controller and this robot's branch,
        down to its leg motors (paper Fig. 7; requires ``trace=True``)."""
        return self.engine.record()

    def role(self) -> str | None:
        """The role this robot chose last (striker, supporter or goalie)."""
        role: str | None = self._role.memory.role
        return role


class RunswiftTeam:
    """The rUNSWift team of one side of a match, as a team factory (``match.TeamFactory``):
    each call makes one robot's :class:`RunswiftRobot` with these options and keeps it in
    :attr:`robots` (by player number), so that a test or a benchmark can watch the team;
    ``striker_policy`` is every robot's Striker policy in place of the hand-coded one."""

    def __init__(
        self,
        *,
        mode: Mode | str = Mode.POLLING,
        thresholds: dict[str, float] | None = None,
        trace: bool = False,
        seed: int = 0,
        striker_policy: InstancePolicy | None = None,
    ) -> None:
        self.options: dict[str, Any] = {
            "mode": mode,
            "thresholds": thresholds,
            "trace": trace,
            "seed": seed,
            "striker_policy": striker_policy,
        }
        self.team_number: int | None = None
        self.robots: dict[int, RunswiftRobot] = {}

    def __call__(self, team_number: int, attack: float, player: int) -> RunswiftRobot:
        """Robot ``player`` of team ``team_number``; raises ValueError for a robot of another
        team than the first one made (a RunswiftTeam fields one side)."""
        if self.team_number is not None and team_number != self.team_number:
            raise ValueError(
                f"this RunswiftTeam fields team {self.team_number}, not also team "
                f"{team_number}: make one RunswiftTeam per side"
            )
        self.team_number = team_number
        robot = RunswiftRobot(team_number, attack, player, **self.options)
        self.robots[player] = robot
        return robot

    def role(self, player: int) -> str | None:
        """The role player ``player`` chose last."""
        return self.robots[player].role()

    def robot_tree(self, player: int) -> TickRecord:
        """The last tick's execution tree of robot ``player`` (requires ``trace=True``)."""
        return self.robots[player].tree()


def robot_branch(record: TickRecord, player: int) -> TickRecord:
    """The part of a team's execution tree that belongs to robot ``player``."""
    own = f"GameController/Player{player}"
    nodes = tuple(
        n
        for n in record.nodes
        if n.path == "GameController" or n.path.split("/")[:2] == own.split("/")
    )
    prefix = f"P{player}."
    command = {k: v for k, v in record.command.items() if k.startswith(prefix)}
    return TickRecord(tick=record.tick, time=record.time, nodes=nodes, command=command)
