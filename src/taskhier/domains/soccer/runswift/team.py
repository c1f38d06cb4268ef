"""The rUNSWift 2010 team as deployed: one task-hierarchy per robot, ticked once per 10 ms.

Each robot runs the game controller over its own player branch (in its scope, e.g. ``P2``):
the root reads that robot's own GameController packets, the branch commands that robot's 21
joints. Around its engine the robot keeps what a Nao's lower layers keep: its GameController
receiver, a fall detector on the IMU, its motion generators and its filters. It hears its
teammates only through their messages (:mod:`~taskhier.domains.soccer.comms`): each tick it
reads what its frame carries, then sends its report on the transport the runtime gave it
and returns the bytes with its command. The paper's view of one game controller over the
three players is :func:`~.behaviour.build_hierarchy` with its defaults.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Final

from taskhier.domains.soccer.comms import (
    BallReport,
    DeliveryModel,
    LockstepPort,
    PoseReport,
    Report,
    Role,
    TeamLink,
    Transport,
)
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.gamecontroller.receiver import GameStateReceiver
from taskhier.domains.soccer.nao import Ends, FallDetector, choose_camera
from taskhier.domains.soccer.nao.places import DEFENDING, KICKOFF, RETURN_HEADING, START_X
from taskhier.domains.soccer.runswift.hierarchy import PLAYER_SENSORS, build_hierarchy
from taskhier.domains.soccer.runswift.motion import Motion
from taskhier.domains.soccer.runswift.perception import Perception
from taskhier.domains.soccer.runswift.role import role_distance
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.execution.clock import ManualClock
from taskhier.execution.engine import Engine, Mode
from taskhier.execution.trace import TickRecord

#: Where the referee puts a robot coming back from a penalty: its kick-off x, on the −y
#: touch line, facing the field (the simulator's rule).
_TOUCH_LINE_Y: Final = -DEFAULT_FIELD.half_width
#: The 2010 team's players; player 1 is the goalie, the others are the field players.
PLAYERS: Final = (1, 2, 3)
GOALIE: Final = 1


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
    rate limit of ``comms``); :meth:`connect` gives it another.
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
    ) -> None:
        self.team_number = team_number
        self.player = player
        self.prefix = f"P{player}."
        self.attack = 1.0 if math.cos(attack_direction) >= 0.0 else -1.0
        self.hierarchy = build_hierarchy((player,), thresholds=thresholds)
        self.clock = ManualClock()
        self.engine = Engine(self.hierarchy, mode=mode, trace=trace, clock=self.clock)
        self.receiver = GameStateReceiver(team_number)
        self.motion = Motion()
        self.perception = Perception(seed * 10 + player)
        self.fall_detector = FallDetector()
        self.ends = Ends()
        self.was_penalised = False
        self.link = TeamLink(team_number, player, transport or LockstepPort(comms))
        self.field_players = tuple(q for q in PLAYERS if q not in (GOALIE, player))
        prefix = self.prefix
        self.sensors: dict[str, Any] = {"game_state": GameState.INITIAL}
        self.sensors.update(dict.fromkeys((prefix + name for name in PLAYER_SENSORS), None))
        self.sensors[prefix + "motion"] = self.motion
        self.sensors[prefix + "perception"] = self.perception
        self.sensors[prefix + "attack"] = self.attack
        self.sensors[prefix + "player"] = player
        self.perception.placed(self._start())

    def connect(self, transport: Transport) -> None:
        """Send from now on over ``transport`` (what was heard is kept)."""
        self.link.transport = transport

    # ----------------------------------------------------------------- geometry
    def _kickoff(self, kicking: bool) -> tuple[float, float, float]:
        table = KICKOFF if kicking else DEFENDING
        x, y = table[(self.player - 1) % len(table)]
        if self.attack < 0:
            return -x, -y, math.pi
        return x, y, 0.0

    def _start(self) -> tuple[float, float, float]:
        """Where the handlers put this robot at the start of a half."""
        x = -self.attack * START_X[(self.player - 1) % len(START_X)]
        return x, -DEFAULT_FIELD.half_width, RETURN_HEADING

    def _follow_colours(self) -> None:
        """The attack direction from our team colour; a new half: carried to the touch line."""
        followed = self.ends.follow(self.receiver)
        if followed is None:
            return
        blue, new_half = followed
        attack = 1.0 if blue else -1.0
        if attack != self.attack:
            self.attack = attack
            self.sensors[self.prefix + "attack"] = attack
        if new_half:
            self.perception.placed(self._start(), spread=0.1)
            self.motion.reset()

    def _kicking(self) -> bool:
        data = self.receiver.latest
        team = self.receiver.our_team
        if data is None or team is None:
            return True
        if data.version == 7:
            return data.kicking_team == team.colour
        return data.kicking_team == self.team_number

    # ----------------------------------------------------------------- one tick
    def act(self, frame: SensorFrame) -> JointCommand:
        """One tick: read the packets and messages the frame carries, tick the hierarchy,
        then send this robot's report."""
        sensors, prefix, now = self.sensors, self.prefix, frame.time
        for packet in frame.game_packets:
            self.receiver.feed(packet, now)
        state = self.receiver.state or GameState.INITIAL
        penalised = self.receiver.penalised(self.player)
        self._follow_colours()
        kickoff = self._kickoff(self._kicking())
        if self.was_penalised and not penalised:
            self.perception.placed((kickoff[0], _TOUCH_LINE_Y, RETURN_HEADING), spread=0.1)
        self.was_penalised = penalised
        self.perception.frame = frame
        sensors[prefix + "time"] = now
        sensors[prefix + "game_state"] = state
        sensors[prefix + "penalised"] = penalised
        sensors[prefix + "fallen"] = self.fall_detector(frame.imu)
        sensors[prefix + "cop"] = _coronal_cop(frame.foot_sensors)
        sensors[prefix + "kickoff"] = kickoff
        sensors["game_state"] = state
        self.link.receive(now, frame.team_packets)
        sensors[prefix + "other_ball_distance"] = self.link.teammate_ball_distance(
            now, among=self.field_players
        )
        self.clock.set(now)
        command = self.engine.tick(sensors)
        sent = self.link.send(now, self._report()) if self.link.ready(now) else None
        cut = len(prefix)
        targets = {effector[cut:]: value for effector, value in command.items()}
        return JointCommand(targets, self._camera(), () if sent is None else (sent,))

    def _report(self) -> Report:
        """What this robot tells its teammates after its tick: its ball (when Algorithm 1
        would count it), its pose, its state and its role."""
        ball = self.perception.ball_state()
        seen = None
        if math.isfinite(role_distance(ball)):
            seen = BallReport(ball.distance, ball.bearing, ball.estimate.age)
        pose = self.perception.pose_state()
        role = self.role()
        return Report(
            ball=seen,
            pose=PoseReport(pose.x, pose.y, pose.theta),
            localised=pose.block == "localised",
            fallen=self.sensors[self.prefix + "fallen"] is not None,
            penalised=bool(self.sensors[self.prefix + "penalised"]),
            role=Role[role.upper()] if role else Role.NONE,
        )

    def _camera(self) -> int:
        """One camera at a time: the bottom one for a ball tracked close by."""
        ball = self.perception.ball_state().estimate
        return choose_camera(ball.distance, ball.age)

    # ----------------------------------------------------------------- inspection
    def tree(self) -> TickRecord:
        """The last tick's execution tree: the game controller and this robot's branch,
        down to its leg motors (paper Fig. 7; requires ``trace=True``)."""
        return self.engine.record()

    def role(self) -> str | None:
        """The role this robot chose last (striker, supporter or goalie)."""
        inst = self.engine.instance(f"GameController/Player{self.player}/Role")
        role: str | None = inst.memory.role
        return role


class RunswiftTeam:
    """The rUNSWift team of one side of a match, as a team factory (``match.TeamFactory``):
    each call makes one robot's :class:`RunswiftRobot` with these options and keeps it in
    :attr:`robots` (by player number), so that a test or a benchmark can watch the team."""

    def __init__(
        self,
        *,
        mode: Mode | str = Mode.POLLING,
        thresholds: dict[str, float] | None = None,
        trace: bool = False,
        seed: int = 0,
    ) -> None:
        self.options: dict[str, Any] = {
            "mode": mode,
            "thresholds": thresholds,
            "trace": trace,
            "seed": seed,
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


def _coronal_cop(feet: Mapping[str, tuple[float, float, float, float]]) -> float | None:
    """Where the weight is between the feet, −1 (all on the right) to +1 (all on the left),
    from the force sensors; None when neither foot bears weight (lying, or in the air)."""
    left, right = sum(feet["L"]), sum(feet["R"])
    total = left + right
    return None if total <= 1e-6 else (left - right) / total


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
