"""A robot's perception modules read only its sensors and messages, keep their filters in
their memory, run once a tick per robot, and restart where the handlers put the robot."""

from __future__ import annotations

import math
from typing import Any

from taskhier import Engine, Hierarchy, Module, Primitive
from taskhier.domains.soccer.comms import BallReport, PoseReport, Report
from taskhier.domains.soccer.comms.message import TeamMessage, encode
from taskhier.domains.soccer.gamecontroller.protocol import (
    GameControlData,
    GameState,
    GoalColour,
    Penalty,
    RobotInfo,
    TeamColour,
    TeamInfo,
)
from taskhier.domains.soccer.gamecontroller.protocol import encode as encode_game
from taskhier.domains.soccer.runswift.perception import (
    SENSE_SENSORS,
    TOUCH_LINE_Y,
    Senses,
    senses,
    start_pose,
)
from taskhier.domains.soccer.sim.vision import Sighting
from taskhier.domains.soccer.sim.world import World

TEAM = 5


def packet(
    state: GameState = GameState.PLAYING,
    *,
    penalised: tuple[int, ...] = (),
    first_half: bool = True,
) -> bytes:
    """A version 7 packet: we are blue (and defend blue) in the first half, red after."""
    players = tuple(
        RobotInfo(Penalty.PUSHING if n in penalised else Penalty.NONE) for n in (1, 2, 3)
    )
    blue = TeamColour.BLUE if first_half else TeamColour.RED
    goal = GoalColour.BLUE if first_half else GoalColour.YELLOW
    ours = TeamInfo(TEAM, colour=blue, goal_colour=goal, players=players)
    theirs = TeamInfo(9, colour=1 - blue, goal_colour=1 - goal, players=(RobotInfo(),) * 3)
    data = GameControlData(7, state, (ours, theirs), first_half=first_half, kicking_team=blue)
    return encode_game(data)


def probe(parts: Senses) -> Module:
    """A robot that reads every sense and commands one dummy effector."""
    return Module(
        "Robot",
        inputs=(
            parts.game,
            parts.ball,
            parts.pose,
            parts.robots,
            parts.fallen,
            parts.cop,
            parts.teammates,
        ),
        actions=(Primitive("noop", 0),),
    )


def standing_frame() -> dict[str, Any]:
    """Joint angles and foot forces of a robot standing still, from a real world."""
    world = World()
    world.start()
    frame = next(iter(world.step({}).values()))
    return {"joints": frame.joints, "foot_sensors": frame.foot_sensors, "imu": frame.imu}


class Robot:
    """An engine over the probe, fed sensor dictionaries tick by tick."""

    def __init__(self, player: int = 2, seed: int = 0) -> None:
        self.parts = senses(TEAM, attack_guess=1.0, seed=seed)
        self.engine = Engine(Hierarchy(probe(self.parts), sensors=SENSE_SENSORS))
        self.player = player
        self.body = standing_frame()
        self.time = 0.0

    def tick(self, **sensors: Any) -> None:
        self.time += 0.01
        values: dict[str, Any] = {
            "time": self.time,
            "player": self.player,
            "sightings": (),
            "game_packets": (),
            "team_packets": (),
            **self.body,
        }
        values.update(sensors)
        self.engine.tick(values)

    def state(self, name: str) -> Any:
        return self.engine.instance(f"Robot/{name}").state


def test_every_sense_is_one_instance_read_from_sensors_only() -> None:
    robot = Robot()
    robot.tick(game_packets=(packet(GameState.READY),))
    assert robot.state("GameInfo").state is GameState.READY
    modules = [i.module.name for i in robot.engine.root.walk()]
    for name in ("GameInfo", "Odometry", "BallTracker", "Localiser", "Obstacles", "Teammates"):
        assert modules.count(name) == 1
    assert robot.engine.sensor_keys <= set(SENSE_SENSORS)


def test_the_first_tick_places_the_robot_on_its_touch_line() -> None:
    robot = Robot(player=3)
    robot.tick()
    info = robot.state("GameInfo")
    assert info.placed is not None and info.placed.pose == start_pose(3, 1.0)
    pose = robot.state("Localiser")
    assert math.hypot(pose.x - info.placed.pose[0], pose.y - TOUCH_LINE_Y) < 0.2
    robot.tick()
    assert robot.state("GameInfo").placed is None


def test_the_second_half_swaps_the_attack_and_places_the_robot_again() -> None:
    robot = Robot(player=2)
    robot.tick(game_packets=(packet(first_half=True),))
    assert robot.state("GameInfo").attack == 1.0  # blue defends the blue goal, at -x
    robot.tick()
    assert robot.state("GameInfo").placed is None
    robot.tick(game_packets=(packet(first_half=False),))
    info = robot.state("GameInfo")
    assert info.attack == -1.0
    assert info.placed is not None and info.placed.pose == start_pose(2, -1.0)


def test_coming_back_from_a_penalty_puts_the_belief_on_the_touch_line_at_the_kickoff_x() -> None:
    robot = Robot(player=2)
    robot.tick(game_packets=(packet(penalised=(2,)),))
    assert robot.state("GameInfo").penalised
    robot.tick(game_packets=(packet(),))
    info = robot.state("GameInfo")
    assert not info.penalised and info.placed is not None
    x, y, _ = info.placed.pose
    assert (x, y) == (info.kickoff[0], TOUCH_LINE_Y)
    pose = robot.state("Localiser")
    assert math.hypot(pose.x - x, pose.y - y) < 0.3


def test_the_ball_tracker_confirms_a_ball_seen_in_consecutive_images() -> None:
    robot = Robot()
    robot.tick()
    assert robot.state("BallTracker").block == "lost"
    for _ in range(6):
        robot.tick(sightings=(Sighting("ball", "ball", 0.8, 0.1),))
    ball = robot.state("BallTracker")
    assert ball.block == "near"
    assert abs(ball.distance - 0.8) < 0.1


def message(player: int, sent: float, ball: float | None) -> bytes:
    seen = None if ball is None else BallReport(ball, 0.0, 0.0)
    report = Report(seen, PoseReport(0.0, 0.0, 0.0))
    return encode(TeamMessage(TEAM, player, 0, sent, report))


def test_algorithm_1_reads_the_last_message_and_forgets_a_stale_one() -> None:
    robot = Robot(player=2)
    robot.tick()
    assert robot.state("Teammates") == math.inf
    robot.tick(team_packets=(message(3, robot.time, 1.25), message(1, robot.time, 0.2)))
    assert robot.state("Teammates") == 1.25  # the goalie does not count
    for _ in range(50):
        robot.tick()
    assert robot.state("Teammates") == 1.25  # still the last message, half a second old
    for _ in range(60):
        robot.tick()
    assert robot.state("Teammates") == math.inf  # older than a second: stale


def test_a_robot_lying_on_its_front_is_seen_as_fallen() -> None:
    robot = Robot()
    robot.tick(imu=(0.0, 1.4, 0.0, 0.0, 0.0))
    assert robot.state("FallDetector") == "front"
    robot.tick()
    assert robot.state("FallDetector") is None


def test_the_filters_of_two_robots_with_one_seed_differ_by_player() -> None:
    a, b = Robot(player=2, seed=1), Robot(player=3, seed=1)
    same = Robot(player=2, seed=1)
    sightings = (Sighting("ball", "ball", 2.0, 0.3),)
    for robot in (a, b, same):
        for _ in range(3):
            robot.tick(sightings=sightings)
    assert a.state("Localiser") == same.state("Localiser")
    assert a.state("Localiser") != b.state("Localiser")


def test_between_packets_the_game_is_what_the_last_packet_said_without_a_placement() -> None:
    robot = Robot(player=2)
    robot.tick(game_packets=(packet(GameState.READY),))
    first = robot.state("GameInfo")
    assert first.placed is not None
    robot.tick()
    robot.tick()
    quiet = robot.state("GameInfo")
    assert quiet == first._replace(placed=None)
    robot.tick(game_packets=(packet(GameState.SET),))
    assert robot.state("GameInfo").state is GameState.SET


def test_the_pose_read_late_is_the_pose_of_its_tick() -> None:
    robot = Robot(player=2)
    robot.tick()
    early = robot.state("Localiser")
    belief = robot.engine.instance("Robot/Localiser").memory.filter
    then = belief.estimate()
    robot.tick(sightings=(Sighting("post", "yellow", 3.0, 0.3, "left"),))
    assert early == then
