"""What one rUNSWift robot knows, as perception modules of its hierarchy: the game from its
own GameController packets, its motion from its own leg joints, the ball, its pose, robots
nearby, a fall, and what its teammates last said.

Each is a module with inputs and outputs but no actions; its inputs are the robot's sensors
(scoped, e.g. ``P2.sightings``) and the blocks of other perception modules, and the filters
live in its memory. The engine keeps one instance of each per robot (docs/concepts.md, "One
perception instance per scope"), so the ball filter runs once a tick however many modules
steer by it. The Player reads the ball, so every filter runs every tick the robot does.
Data flows one way: the packets give the game, the game says where the handlers put the
robot, which restarts the filters; odometry moves them; the images correct them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Final, NamedTuple

from taskhier.core.module import Module
from taskhier.domains.soccer.comms import TeammateBoard
from taskhier.domains.soccer.gamecontroller.protocol import GameControlData, GameState
from taskhier.domains.soccer.gamecontroller.receiver import GameStateReceiver
from taskhier.domains.soccer.nao import Ends, FallDetector
from taskhier.domains.soccer.nao.kinematics import leg_stance
from taskhier.domains.soccer.nao.odometry import Odometer
from taskhier.domains.soccer.nao.places import DEFENDING, KICKOFF, RETURN_HEADING, START_X
from taskhier.domains.soccer.nao.robots import SeenRobots
from taskhier.domains.soccer.runswift.gait import gait
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import Sighting
from taskhier.perception import (
    BallEstimate,
    BallTracker,
    LazyPoseEstimate,
    Localiser,
    LocaliserSummary,
    field_map,
)

#: The ball counts as "kickable" within this distance of the pelvis (m), "near" within NEAR.
KICKABLE: Final = 0.3
NEAR: Final = 1.0
#: rUNSWift remembers robots seen this long (s), moved with the odometry meanwhile (the
#: simple team keeps them longer, :data:`~.teams.simple.SIMPLE_OBSTACLE_MEMORY`).
OBSTACLE_MEMORY: Final = 2.0
#: The 2010 team's players; player 1 is the goalie, the others are the field players.
PLAYERS: Final = (1, 2, 3)
GOALIE: Final = 1
#: Where the referee puts a robot back from a penalty: its kick-off x, on the −y touch line.
TOUCH_LINE_Y: Final = -DEFAULT_FIELD.half_width
#: The sensors a robot's senses read (in its scope): what a Nao's hardware and radio give.
SENSE_SENSORS: Final = (
    "time",
    "player",
    "joints",
    "foot_sensors",
    "imu",
    "sightings",
    "game_packets",
    "team_packets",
)

Pose = tuple[float, float, float]


class Ball(NamedTuple):
    """The ball tracker module's state: the estimate, plus the ball relative to the point
    midway between the feet (which does not rock with the walk; kicks aim with it)."""

    estimate: BallEstimate
    feet_x: float
    feet_y: float

    @property
    def block(self) -> str:
        return self.estimate.block

    @property
    def distance(self) -> float:
        return self.estimate.distance

    @property
    def bearing(self) -> float:
        return self.estimate.bearing

    def __repr__(self) -> str:
        return f"Ball({self.block}, {self.distance:.2f} m, {math.degrees(self.bearing):.0f}°)"


class Placement(NamedTuple):
    """Where the robot was just put by the handlers (start of a half, back from a penalty),
    and how sure that is (m): the filters start again there."""

    pose: Pose
    spread: float


class GameInfo(NamedTuple):
    """The game as this robot's GameController packets tell it: its state, whether this
    robot is penalised, which way the team attacks (+1: towards +x), where this robot kicks
    off, and whether the handlers placed it in this tick. It is passed up whole; its
    ``block`` names the game state."""

    state: GameState
    penalised: bool
    attack: float
    kickoff: Pose
    placed: Placement | None

    @property
    def block(self) -> str:
        return self.state._name_

    def __repr__(self) -> str:
        extra = ", penalised" if self.penalised else ""
        return f"GameInfo({self.state.name}{extra}, attack {self.attack:+.0f})"


@dataclass
class _GameMemory:
    team_number: int
    attack: float
    receiver: GameStateReceiver = field(init=False)
    ends: Ends = field(default_factory=Ends)
    was_penalised: bool = False
    started: bool = False
    #: The packet the last GameInfo was made from, and that GameInfo without a placement:
    #: what every tick until the next packet gives (packets come at 2 Hz).
    heard: GameControlData | None = None
    steady: GameInfo | None = None

    def __post_init__(self) -> None:
        self.receiver = GameStateReceiver(self.team_number)


def start_pose(player: int, attack: float) -> Pose:
    """Where the handlers put robot ``player`` at the start of a half: its touch-line spot on
    its own half, facing the field."""
    x = -attack * START_X[(player - 1) % len(START_X)]
    return x, TOUCH_LINE_Y, RETURN_HEADING


def kickoff_pose(player: int, attack: float, kicking: bool) -> Pose:
    """Robot ``player``'s place at kick-off (kicking or defending) for the attack direction."""
    table = KICKOFF if kicking else DEFENDING
    x, y = table[(player - 1) % len(table)]
    return (-x, -y, math.pi) if attack < 0 else (x, y, 0.0)


def _kicking(receiver: GameStateReceiver, team_number: int) -> bool:
    data, team = receiver.latest, receiver.our_team
    if data is None or team is None:
        return True
    if data.version == 7:
        return data.kicking_team == team.colour
    return data.kicking_team == team_number


def game_info(team_number: int, attack_guess: float = 1.0) -> Module:
    """The GameController as the robot hears it: feeds its packets to a receiver that keeps
    the last good one, follows the colours (the attack direction swaps at half time) and says
    when the handlers put the robot somewhere. ``attack_guess`` is the direction before the
    first packet."""

    def observe(m: _GameMemory, packets: Sequence[bytes], now: float, player: int) -> GameInfo:
        receiver = m.receiver
        for packet in packets:
            receiver.feed(packet, now)
        if m.steady is not None and receiver.latest is m.heard:
            return m.steady
        placed: Placement | None = None
        if not m.started:
            m.started = True
            placed = Placement(start_pose(player, m.attack), 0.05)
        followed = m.ends.follow(receiver)
        if followed is not None:
            blue, new_half = followed
            m.attack = 1.0 if blue else -1.0
            if new_half:
                placed = Placement(start_pose(player, m.attack), 0.1)
        kickoff = kickoff_pose(player, m.attack, _kicking(receiver, m.team_number))
        penalised = receiver.penalised(player)
        if m.was_penalised and not penalised:
            placed = Placement((kickoff[0], TOUCH_LINE_Y, RETURN_HEADING), 0.1)
        m.was_penalised = penalised
        state = receiver.state or GameState.INITIAL
        info = GameInfo(state, penalised, m.attack, kickoff, placed)
        m.heard = receiver.latest
        m.steady = info if placed is None else info._replace(placed=None)
        return info

    return Module(
        "GameInfo",
        inputs=("game_packets", "time", "player"),
        memory=lambda: _GameMemory(team_number, 1.0 if attack_guess >= 0 else -1.0),
        observe=observe,
        doc="the robot's GameController packets: state, penalty, attack direction, placements",
    )


def attack_direction(game: Module) -> Module:
    """Which way the team attacks: +1 towards +x (the yellow goal), −1 towards −x."""
    return Module(
        "Attack",
        inputs=(game,),
        observe=lambda info: info.attack,
        doc="+1 attacking towards +x, -1 towards -x (from the goal colour we defend)",
    )


def game_state(team_number: int) -> Module:
    """The game state alone, from the GameController packets (the root's view: it runs the
    players concurrently in every state)."""

    def observe(m: GameStateReceiver, packets: Sequence[bytes], now: float) -> GameState:
        for packet in packets:
            m.feed(packet, now)
        return m.state or GameState.INITIAL

    return Module(
        "GameState",
        inputs=("game_packets", "time"),
        memory=lambda: GameStateReceiver(team_number),
        observe=observe,
        partition=lambda state: state._name_,
        doc="the game state from the GameController packets",
    )


def odometry(game: Module) -> Module:
    """This tick's motion (forward, left, turn) from the measured leg joints, forgotten when
    the handlers carry the robot."""

    def observe(
        m: Odometer,
        joints: Mapping[str, float],
        feet: Mapping[str, tuple[float, float, float, float]],
        info: GameInfo,
    ) -> tuple[float, float, float]:
        if info.placed is not None:
            m.reset()
        return m.update(joints, feet)

    return Module(
        "Odometry",
        inputs=("joints", "foot_sensors", game),
        memory=Odometer,
        observe=observe,
        doc="dead reckoning from the leg joints (scaled by 0.9, as rUNSWift's walk)",
    )


def ball_tracker(game: Module, motion: Module) -> Module:
    """The Kalman filter over the ball (robot frame). Its block is the whole :class:`Ball`,
    whose ``block`` names lost / far / near / kickable: its readers steer by the estimate."""

    def observe(
        m: BallTracker,
        info: GameInfo,
        moved: tuple[float, float, float],
        sightings: Sequence[Sighting],
        joints: Mapping[str, float],
    ) -> Ball:
        if info.placed is not None:
            m.reset()
        m.predict(TICK, moved, 1.0)
        for seen in sightings:
            if seen.kind == "ball":
                m.update(seen.distance, seen.bearing)
        estimate = m.estimate(KICKABLE, NEAR)
        lx, ly, _, rx, ry, _, _, _ = leg_stance(joints)
        return Ball(estimate, estimate.x - 0.5 * (lx + rx), estimate.y - 0.5 * (ly + ry))

    return Module(
        "BallTracker",
        inputs=(game, motion, "sightings", "joints"),
        memory=BallTracker,
        observe=observe,
        doc="Kalman filter over the ball; blocks lost / far / near / kickable",
    )


@dataclass
class _LocaliserMemory:
    seed: int
    filter: Localiser | None = None


def localiser(
    game: Module, motion: Module, seed: int = 0, summary: LocaliserSummary = "exact"
) -> Module:
    """The particle filter over the robot's field pose (posts, lines, corners, the circle and
    odometry). Its block is the whole :class:`PoseEstimate` (lost / uncertain / localised),
    worked out when first read: the filter runs every tick, the behaviours (each every
    third tick, not all in step) read it only in some. Each robot's particles draw from
    ``seed`` and its player number. ``summary``: the filter's (:class:`Localiser`);
    ``"moments"`` reads the pose between frames from the belief's moments, the same up to
    rounding at about a third of the cost."""

    def observe(
        m: _LocaliserMemory,
        info: GameInfo,
        moved: tuple[float, float, float],
        sightings: Sequence[Sighting],
        player: int,
    ) -> LazyPoseEstimate:
        belief = m.filter
        if belief is None:
            belief = m.filter = Localiser(
                field_map(DEFAULT_FIELD), rng=m.seed * 10 + player, summary=summary
            )
        if info.placed is not None:
            belief.reset(info.placed.pose, spread=info.placed.spread, heading_spread=0.05)
        belief.predict(moved, 1.0)
        if sightings:
            belief.update(sightings)
        return belief.lazy_estimate()

    return Module(
        "Localiser",
        inputs=(game, motion, "sightings", "player"),
        memory=lambda: _LocaliserMemory(seed),
        observe=observe,
        doc="particle filter over posts, lines and odometry; blocks lost / uncertain / localised",
    )


#: The nearest robot seen lately: (distance, bearing), or None.
Obstacle = tuple[float, float] | None


def obstacles(game: Module, motion: Module) -> Module:
    """The nearest robot seen in the last :data:`OBSTACLE_MEMORY` s, moved with the odometry
    meanwhile, as (distance, bearing), or None: walking modules step round it."""

    def observe(
        m: SeenRobots,
        info: GameInfo,
        moved: tuple[float, float, float],
        sightings: Sequence[Sighting],
        now: float,
    ) -> Obstacle:
        if info.placed is not None:
            m.clear()
        if m.tracks:
            m.move(*moved)
        if sightings:
            m.update(sightings, now)
        return m.nearest(now)

    return Module(
        "Obstacles",
        inputs=(game, motion, "sightings", "time"),
        memory=lambda: SeenRobots(OBSTACLE_MEMORY),
        observe=observe,
        doc="robots seen in the last 2 s, moved with the odometry; the nearest one",
    )


def fall_detector() -> Module:
    """Fallen front or back from the IMU's torso pitch, or None."""
    return Module(
        "FallDetector",
        inputs=("imu",),
        observe=FallDetector(),
        doc="fallen front / back from the IMU pitch",
    )


def centre_of_pressure() -> Module:
    """Where the weight is between the feet, −1 (all on the right) to +1 (all on the left),
    from the force sensors; None when neither foot bears weight (lying, or in the air)."""

    def observe(feet: Mapping[str, tuple[float, float, float, float]]) -> float | None:
        left, right = sum(feet["L"]), sum(feet["R"])
        total = left + right
        return None if total <= 1e-6 else (left - right) / total

    return Module(
        "CentreOfPressure",
        inputs=("foot_sensors",),
        observe=observe,
        doc="coronal centre of pressure from the foot force sensors",
    )


@dataclass
class _BoardMemory:
    team_number: int
    board: TeammateBoard | None = None
    field_players: tuple[int, ...] = ()


def teammates(team_number: int) -> Module:
    """Algorithm 1's input from the radio: the nearest field-playing teammate's ball distance
    from the last message each sent, infinity when that message is stale (older than
    :data:`~.comms.STALE_AFTER`) or missing, or the teammate is fallen or penalised."""

    def observe(m: _BoardMemory, packets: Sequence[bytes], now: float, player: int) -> float:
        board = m.board
        if board is None:
            board = m.board = TeammateBoard(m.team_number, player)
            m.field_players = tuple(q for q in PLAYERS if q not in (GOALIE, player))
        for packet in packets:
            board.feed(packet, now)
        return board.nearest_ball_distance(now, m.field_players)

    return Module(
        "Teammates",
        inputs=("team_packets", "time", "player"),
        memory=lambda: _BoardMemory(team_number),
        observe=observe,
        doc="the teammates' last messages; the nearest field player's ball distance",
    )


class Senses(NamedTuple):
    """One robot's perception modules, built together so that they share the game and the
    odometry they read."""

    game: Module
    attack: Module
    motion: Module
    ball: Module
    pose: Module
    robots: Module
    fallen: Module
    cop: Module
    teammates: Module
    gait: Module


def senses(
    team_number: int = 0,
    *,
    attack_guess: float = 1.0,
    seed: int = 0,
    localiser_summary: LocaliserSummary = "exact",
) -> Senses:
    """The perception modules of a robot of team ``team_number`` (``localiser_summary``: see
    :func:`localiser`)."""
    game = game_info(team_number, attack_guess)
    motion = odometry(game)
    fallen, cop = fall_detector(), centre_of_pressure()
    return Senses(
        game=game,
        attack=attack_direction(game),
        motion=motion,
        ball=ball_tracker(game, motion),
        pose=localiser(game, motion, seed, localiser_summary),
        robots=obstacles(game, motion),
        fallen=fallen,
        cop=cop,
        teammates=teammates(team_number),
        gait=gait(game, fallen, cop),
    )


__all__ = ["Ball", "GameInfo", "Obstacle", "Placement", "Senses", "senses"]
