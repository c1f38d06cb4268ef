"""Play a match in one process, in lockstep: every 10 ms each controller gets its frame and
answers with joint targets, then the world steps. The GameController's packets still go
through the real encoder and decoder, and the team messages the robots send through the
match's team networks (the lockstep rule of docs/runswift.md)."""

from __future__ import annotations

import logging
import math
import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Protocol, runtime_checkable

from taskhier.domains.soccer.comms import (
    DeliveryModel,
    LockstepPort,
    MessageError,
    TeamNetwork,
    Transport,
    decode,
)
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.record import (
    DEFAULT_RATE,
    Belief,
    Beliefs,
    Recorder,
    Sink,
    belief_of,
)
from taskhier.domains.soccer.sim.interface import Controller, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.profile import WorldProfile
from taskhier.domains.soccer.sim.world import World
from taskhier.domains.soccer.teams.simple import simple_team

_LOG = logging.getLogger(__name__)
#: A team of independent robots: (team number, attack direction in radians, player number)
#: → that robot's controller.
TeamFactory = Callable[[int, float, int], Controller]
HALF_TIME_PAUSE = 2.0
#: What a team network counts (see `comms.TeamNetwork`), reported per team in the result.
MESSAGE_COUNTS = ("sent", "refused", "lost", "delivered", "read")


@runtime_checkable
class Talker(Protocol):
    """A controller that talks to its teammates: the runtime gives it the transport its
    messages go out on (in lockstep a :class:`~.comms.LockstepPort` with the match's rate
    limit, with processes its robot process's :class:`~.comms.UdpRadio`)."""

    def connect(self, transport: Transport) -> None: ...


@dataclass(frozen=True)
class MatchResult:
    """The outcome of a match."""

    score: dict[str, int]
    falls: int
    getups: int
    penalties: int
    outs: int
    clipped: int
    simulated_seconds: float
    wall_seconds: float
    goals: list[tuple[float, str]]
    #: Per team label, what its team network counted: ``sent``, ``refused`` (rate limit),
    #: ``lost`` and ``delivered`` (per teammate), ``read``, ``rejected`` (not the robot's own).
    messages: dict[str, dict[str, int]] = field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.simulated_seconds / self.wall_seconds if self.wall_seconds > 0 else 0.0

    def to_json(self) -> dict[str, Any]:
        return {
            "score": self.score,
            "falls": self.falls,
            "getups": self.getups,
            "penalties": self.penalties,
            "outs": self.outs,
            "clipped_joint_commands": self.clipped,
            "simulated_seconds": round(self.simulated_seconds, 3),
            "wall_seconds": round(self.wall_seconds, 3),
            "realtime_factor": round(self.realtime_factor, 2),
            "goals": [[round(t, 2), team] for t, team in self.goals],
            "team_messages": self.messages,
        }


class MatchInterrupted(KeyboardInterrupt):
    """Ctrl-C during a match: still a KeyboardInterrupt, carrying the match so far."""

    def __init__(self, result: MatchResult) -> None:
        super().__init__(f"match interrupted at {result.simulated_seconds:.2f} s")
        self.result = result


Decide = Callable[[World, Mapping[str, SensorFrame]], dict[str, JointCommand]]


class Disturber(Protocol):
    """What disturbs a match (:class:`~.sim.disturbances.Disturbances`): after each world
    step it may act on the world and the team networks, and returns the frames as the robots
    get them."""

    def step(
        self, world: World, frames: Mapping[str, SensorFrame], wireless: TeamWireless
    ) -> Mapping[str, SensorFrame]: ...


def play_match(
    team_a: TeamFactory,
    team_b: TeamFactory,
    *,
    rules: MatchRules | None = None,
    seed: int = 0,
    record: Sink | None = None,
    on_tick: Callable[[World], None] | None = None,
    profile: str | WorldProfile = "realistic",
    comms: DeliveryModel | None = None,
    disturbances: Disturber | None = None,
    record_rate: float = DEFAULT_RATE,
    teams: Mapping[str, str] | None = None,
) -> MatchResult:
    """Play until the GameController says FINISHED; the referee restarts after half-time.
    ``profile`` is the world's (``"realistic"`` or ``"benign"``, see :mod:`.sim.profile`);
    ``comms`` the team wireless (default: the defaults of :class:`~.comms.DeliveryModel`,
    seeded with ``seed``); ``disturbances`` what disturbs the match (see `run_match`).

    `record` receives the match record (see `taskhier.domains.soccer.record`): a header
    (naming the ``teams``, if given), then the physical state ``record_rate`` times a
    simulated second with each robot's belief where its controller keeps one
    (`record.belief_of`, read after the controllers' tick), and every event and state
    change. Ctrl-C raises `MatchInterrupted` with the result so far.
    """
    model = comms if comms is not None else DeliveryModel(seed=seed)
    world = World(seed=seed, rules=rules, profile=profile)
    controllers: dict[str, Controller] = {}
    for label, team, attack in (("A", team_a, 0.0), ("B", team_b, math.pi)):
        for robot in world.robots.values():
            if robot.team == label:
                controller = team(robot.team_number, attack, robot.player)
                if isinstance(controller, Talker):
                    controller.connect(LockstepPort(model))
                controllers[robot.name] = controller

    def decide(_: World, frames: Mapping[str, SensorFrame]) -> dict[str, JointCommand]:
        return {name: controllers[name].act(frame) for name, frame in frames.items()}

    def beliefs() -> dict[str, Belief]:
        held = {name: belief_of(controller) for name, controller in controllers.items()}
        return {name: belief for name, belief in held.items() if belief is not None}

    return run_match(
        world,
        decide,
        record=record,
        on_tick=on_tick,
        comms=model,
        disturbances=disturbances,
        record_rate=record_rate,
        beliefs=beliefs,
        teams=teams,
    )


class TeamWireless:
    """The match's team networks, one per team, with one model (the lockstep rule): each
    tick the messages a robot returned with its command enter its team's network at the
    time of its frame, and each next frame carries what was delivered to that robot. A
    message that is not one of the robot's own is dropped and counted as ``rejected``."""

    def __init__(self, world: World, model: DeliveryModel) -> None:
        players: dict[int, list[int]] = {}
        self.labels: dict[int, str] = {}
        for robot in world.robots.values():
            players.setdefault(robot.team_number, []).append(robot.player)
            self.labels[robot.team_number] = robot.team
        self.networks = {n: TeamNetwork(n, sorted(p), model) for n, p in players.items()}
        self.rejected: Counter[int] = Counter()

    def send(self, frames: Mapping[str, SensorFrame], commands: Mapping[str, JointCommand]) -> None:
        """Put each robot's messages into its network (robots in name order)."""
        for name in sorted(commands):
            frame = frames.get(name)
            if frame is None:
                continue
            for packet in commands[name].messages:
                if self._own(frame, packet):
                    self.networks[frame.team_number].send(packet, frame.time)

    def _own(self, frame: SensorFrame, packet: bytes) -> bool:
        try:
            message = decode(packet)
        except MessageError as error:
            return self._reject(frame, str(error))
        if (message.team, message.player) != (frame.team_number, frame.player):
            return self._reject(frame, f"from team {message.team} player {message.player}")
        return True

    def _reject(self, frame: SensorFrame, why: str) -> bool:
        if not self.rejected[frame.team_number]:
            _LOG.warning("%s sent a team message that is not its own, dropped: %s", frame.name, why)
        self.rejected[frame.team_number] += 1
        return False

    def deliver(self, frames: Mapping[str, SensorFrame]) -> dict[str, SensorFrame]:
        """The frames, each carrying the messages readable by its robot at its time."""
        out = {}
        for name, frame in frames.items():
            packets = self.networks[frame.team_number].deliver(frame.player, frame.time)
            out[name] = replace(frame, team_packets=packets) if packets else frame
        return out

    def blackout(self, team_number: int, start: float, end: float) -> None:
        """Lose every message of team ``team_number`` sent in [``start``, ``end``) s."""
        self.networks[team_number].add_blackout(start, end)

    def counts(self) -> dict[str, dict[str, int]]:
        """Per team label, its network's counts and the messages rejected."""
        return {
            self.labels[n]: {
                **{key: network.counts[key] for key in MESSAGE_COUNTS},
                "rejected": self.rejected[n],
            }
            for n, network in sorted(self.networks.items())
        }


def run_match(
    world: World,
    decide: Decide,
    *,
    record: Sink | None = None,
    on_tick: Callable[[World], None] | None = None,
    comms: DeliveryModel | None = None,
    disturbances: Disturber | None = None,
    record_rate: float = DEFAULT_RATE,
    beliefs: Beliefs | None = None,
    teams: Mapping[str, str] | None = None,
) -> MatchResult:
    """The match loop shared by the runtimes: frames out, commands in, the world steps, and
    the team messages go through a `TeamWireless` of model ``comms`` (default: the
    defaults of :class:`~.comms.DeliveryModel`). After each step ``disturbances`` (if any)
    acts on the world and the team networks and filters the frames, before the team
    messages are added and before ``on_tick``. ``record`` receives a `record.Recorder`'s
    lines at ``record_rate`` with the ``beliefs`` (if given) and the ``teams`` names.

    A KeyboardInterrupt inside the loop becomes `MatchInterrupted` with the result so far
    (the record holds every tick played)."""
    started = time.perf_counter()
    wireless = TeamWireless(world, comms if comms is not None else DeliveryModel())
    recorder = (
        Recorder(record, world, rate=record_rate, beliefs=beliefs, teams=teams)
        if record is not None
        else None
    )
    world.start()

    def sense(commands: Mapping[str, JointCommand]) -> dict[str, SensorFrame]:
        frames: Mapping[str, SensorFrame] = world.step(commands)
        if disturbances is not None:
            frames = disturbances.step(world, frames, wireless)
        return wireless.deliver(frames)

    frames: Mapping[str, SensorFrame] = sense({})
    half_time_since: float | None = None
    try:
        while world.gc.state is not GameState.FINISHED:
            commands = decide(world, frames)
            wireless.send(frames, commands)
            frames = sense(commands)
            if world.gc.state is GameState.INITIAL:
                half_time_since = world.time if half_time_since is None else half_time_since
                if world.time - half_time_since >= HALF_TIME_PAUSE:
                    world.start()
                    half_time_since = None
            if recorder is not None:
                recorder.tick()
            if on_tick is not None:
                on_tick(world)
    except KeyboardInterrupt:
        raise MatchInterrupted(_result(world, started, wireless)) from None
    if recorder is not None:
        recorder.finish()
    return _result(world, started, wireless)


def _result(world: World, started: float, wireless: TeamWireless) -> MatchResult:
    stats = world.stats
    return MatchResult(
        score=world.score(),
        falls=stats.falls,
        getups=stats.getups,
        penalties=stats.penalties,
        outs=stats.outs,
        clipped=world.clipped(),
        simulated_seconds=world.time,
        wall_seconds=time.perf_counter() - started,
        goals=list(stats.goals),
        messages=wireless.counts(),
    )


def standing_team(team_number: int, attack: float, player: int) -> Controller:
    """A team that only stands (a control for tests and benchmarks)."""
    return _Stand()


class _Stand:
    def act(self, frame: SensorFrame) -> JointCommand:
        return JointCommand()


def runswift_robot(team_number: int, attack: float, player: int) -> Controller:
    """A robot of the rUNSWift 2010 team: its own hierarchy, the game controller over its
    player branch (paper §III), with the default options."""
    from taskhier.domains.soccer.runswift.team import RunswiftRobot

    return RunswiftRobot(team_number, attack, player)


#: Teams by name, for the command line and for robot processes.
TEAMS: dict[str, TeamFactory] = {
    "stand": standing_team,
    "simple": simple_team,
    "runswift2010": runswift_robot,
}
