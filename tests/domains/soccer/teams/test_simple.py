"""The simple team: one robot's task-hierarchy controller against the body model.

Every test drives a :class:`SimpleRobot` with real :class:`SensorFrame`s built from a
:class:`RobotBody` (moved only by the robot's joint commands), noise-free camera sightings
inside the Nao's field of view, and GameController packets from the real encoder.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable

import numpy as np
import pytest

from taskhier.domains.soccer.gamecontroller.protocol import (
    GameControlData,
    GameState,
    Penalty,
    RobotInfo,
    TeamInfo,
    encode,
)
from taskhier.domains.soccer.nao.gait import Stand, stand_pose
from taskhier.domains.soccer.nao.getup import GETUP_BACK, GETUP_FRONT
from taskhier.domains.soccer.nao.joints import LEG_JOINTS
from taskhier.domains.soccer.nao.keyframes import Keyframes, MotionPlayer, duration, interpolate
from taskhier.domains.soccer.nao.kick_spot import KICK_X, KICK_Y
from taskhier.domains.soccer.nao.kicks import KICK_LEFT, KICK_RIGHT
from taskhier.domains.soccer.sim.ball import Ball
from taskhier.domains.soccer.sim.body import RobotBody
from taskhier.domains.soccer.sim.interface import TICK, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.joints import JointState
from taskhier.domains.soccer.sim.vision import Noise, Sighting, Vision, WorldObject
from taskhier.domains.soccer.teams import SimpleRobot, SimpleTeam

TEAM = 7
OTHER = 8
FOOT_RADIUS = 0.04
ROBOT_RADIUS = 0.1


def packet(state: GameState, *, penalised: bool = False, colour: int = 0) -> bytes:
    """A version 7 packet; ``colour`` is our team's (0 blue: we defend the blue −x goal)."""
    ours = tuple(
        RobotInfo(penalty=Penalty.PUSHING if penalised and i == 0 else 0) for i in range(3)
    )
    return encode(
        GameControlData(
            version=7,
            state=int(state),
            teams=(
                TeamInfo(TEAM, colour=colour, goal_colour=colour, players=ours),
                TeamInfo(OTHER, colour=1 - colour, goal_colour=1 - colour),
            ),
        )
    )


class Pitch:
    """One robot, a ball and the four goal posts; stepped like the world at 100 Hz."""

    def __init__(
        self,
        robot: SimpleRobot,
        *,
        ball: tuple[float, float] | None = (1.0, 0.0),
        state: GameState | None = GameState.PLAYING,
        penalised: bool = False,
        rolling: bool = False,
        robots: tuple[tuple[float, float], ...] = (),
        heading: float = 0.0,
        colour: int = 0,
    ) -> None:
        self.robot = robot
        self.colour = colour
        self.robots = robots
        self.joints = JointState(stand_pose())
        self.body = RobotBody(0.0, 0.0, heading)
        self.vision = Vision(np.random.default_rng(0), noise=Noise(0.0, 0.0, 0.0, 0.0, 0.0))
        self.ball = None if ball is None else Ball(x=ball[0], y=ball[1])
        self.rolling = rolling
        self.state = state
        self.penalised = penalised
        self.time = 0.0
        self.ticks = 0
        self.pose = (0.0, 0.0, heading)
        self.feet: dict[str, tuple[float, float]] = {}
        self.command = JointCommand()

    def things(self) -> list[WorldObject]:
        out = [
            WorldObject("post", colour, x, y, 0.0, 0.8, side)
            for colour, x, sides in (
                ("blue", -3.0, ("left", "right")),
                ("yellow", 3.0, ("right", "left")),
            )
            for y, side in zip((-0.7, 0.7), sides, strict=True)
        ]
        if self.ball is not None:
            out.append(WorldObject("ball", "ball", self.ball.x, self.ball.y, 0.0, 0.065))
        for i, (x, y) in enumerate(self.robots):
            out.append(WorldObject("robot", f"B{i + 1}", x, y, 0.0, 0.58))
        return out

    def frame(self) -> SensorFrame:
        angles = self.joints.as_dict()
        camera = self.vision.frame_due(self.time)
        seen: tuple[Sighting, ...] = ()
        if camera:
            seen = tuple(
                self.vision.observe(
                    self.pose, angles["HeadYaw"], angles["HeadPitch"], self.things()
                )
            )
        packets: tuple[bytes, ...] = ()
        if self.state is not None and self.ticks % 50 == 1:
            packets = (packet(self.state, penalised=self.penalised, colour=self.colour),)
        return SensorFrame(
            time=self.time,
            name="A1",
            team_number=TEAM,
            player=1,
            joints=angles,
            foot_sensors=self.body.foot_sensors(),
            imu=self.body.imu(),
            sightings=seen,
            game_packets=packets,
            camera_frame=camera,
        )

    def step(self) -> SensorFrame:
        """Apply the last command, move the body (and the ball), and sense: one world tick."""
        self.joints.command(self.command.targets)
        body = self.body
        before = self.pose
        body.step(TICK, self.joints)
        self.pose = (body.x, body.y, body.theta)
        dx, dy = body.x - before[0], body.y - before[1]
        if self.ball is not None and self.rolling:
            obstacles = [(body.x, body.y, ROBOT_RADIUS, dx / TICK, dy / TICK)]
            for leg in ("L", "R"):
                fx, fy, _ = body.foot_pose(leg)
                ox, oy = self.feet.get(leg, (fx, fy))
                obstacles.append((fx, fy, FOOT_RADIUS, (fx - ox) / TICK, (fy - oy) / TICK))
                self.feet[leg] = (fx, fy)
            self.ball.step(TICK, obstacles)
        self.time = round(self.time + TICK, 9)
        self.ticks += 1
        return self.frame()

    def tick(self) -> JointCommand:
        frame = self.step()
        self.command = self.robot.act(frame)
        return self.command

    def kick_off(self, seconds: float = 3.5) -> None:
        """SET for a while (the robot stands and looks round), then PLAYING."""
        self.state = GameState.SET
        self.run(seconds)
        assert self.robot.world.ball_age(self.time) < 0.5
        self.state = GameState.PLAYING

    def run(self, seconds: float, each: Callable[[Pitch], None] | None = None) -> None:
        for _ in range(round(seconds / TICK)):
            self.tick()
            if each is not None:
                each(self)


def robot() -> SimpleRobot:
    return SimpleRobot(TEAM, 1, 0.0, start_heading=0.0)


def legs(command: JointCommand) -> dict[str, float]:
    return {n: command.targets[n] for n in LEG_JOINTS}


def bearing(pitch: Pitch, x: float, y: float) -> float:
    return math.remainder(
        math.atan2(y - pitch.body.y, x - pitch.body.x) - pitch.body.theta, 2 * math.pi
    )


# --- not playing ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "state", [None, GameState.INITIAL, GameState.READY, GameState.SET, GameState.FINISHED]
)
def test_not_playing_stands_at_the_stand_pose(state: GameState | None) -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.3), state=state)
    pitch.run(2.0)
    assert legs(pitch.command) == pytest.approx(Stand().targets())
    assert pitch.robot.mode == "stand"
    assert math.hypot(pitch.body.x, pitch.body.y) < 0.005
    assert pitch.body.fallen is None
    yaw = pitch.command.targets["HeadYaw"]
    if state in (GameState.READY, GameState.SET):  # the head may look at the ball
        assert yaw == pytest.approx(math.atan2(0.3, 1.0), abs=0.05)
    else:
        assert yaw == 0.0


def test_in_ready_a_robot_put_down_facing_the_field_turns_to_face_the_attack() -> None:
    # The handlers put it on the touch line facing the field (+y); it attacks +x.
    put_down = SimpleRobot(TEAM, 2, 0.0)
    pitch = Pitch(put_down, ball=None, state=GameState.READY, heading=math.pi / 2)
    pitch.run(12.0)
    assert abs(pitch.body.theta) < 0.3, "it turned by its own odometry to face +x"
    assert abs(put_down.world.face_error()) < 0.2
    assert math.hypot(pitch.body.x, pitch.body.y) < 0.3, "turning in place, not walking off"


def test_penalised_from_the_packet_stands_although_playing() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.0), penalised=True)
    pitch.run(3.0)
    assert pitch.robot.receiver.penalised(1)
    assert pitch.robot.mode == "stand"
    assert legs(pitch.command) == pytest.approx(Stand().targets())
    assert abs(pitch.body.x) < 0.005
    # Unpenalised, the same robot plays.
    pitch.penalised = False
    pitch.run(3.0)
    assert pitch.robot.mode == "play"
    assert pitch.body.x > 0.1


def test_stopping_play_winds_the_walk_down_to_a_stand() -> None:
    pitch = Pitch(robot(), ball=(2.0, 0.0))
    pitch.run(2.0)
    assert not pitch.robot.walk.standing
    pitch.state = GameState.READY
    pitch.run(2.0)
    assert pitch.robot.walk.standing
    assert legs(pitch.command) == pytest.approx(Stand().targets())
    assert pitch.body.fallen is None


# --- walking to the ball ---------------------------------------------------------------------


def test_ball_ahead_walks_forward_towards_it() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.0))
    hips = []
    pitch.run(0.5, lambda p: hips.append(p.command.targets["LHipPitch"]))
    assert pitch.robot.mode == "play"
    assert "Robot/Play/Body/Approach" in pitch.robot.path()
    assert pitch.robot.walk.activation > 0.0
    pitch.run(2.5, lambda p: hips.append(p.command.targets["LHipPitch"]))
    assert max(hips) - min(hips) > 0.05  # the legs move
    assert pitch.robot.walk.command[0] > 0.0  # the walk strides forward
    assert pitch.body.fallen is None
    assert 0.15 < pitch.body.x < 1.0
    assert abs(pitch.body.y) < 0.06
    # It knows where the ball is: ahead, nearer by about as much as it walked.
    assert pitch.robot.world.ball_distance() == pytest.approx(1.0 - pitch.body.x, abs=0.05)


def test_ball_to_the_left_turns_the_body_left() -> None:
    b = 0.8
    pitch = Pitch(robot(), ball=(math.cos(b), math.sin(b)))
    pitch.kick_off()
    turns: list[float] = []
    pitch.run(1.5, lambda p: turns.append(p.robot.walk.command[2]))
    assert min(turns) >= 0.0 and max(turns) > 0.1  # the walk turns left, never right
    pitch.run(1.5)
    assert pitch.body.fallen is None
    assert pitch.body.theta > 0.3  # the body turned left
    assert pitch.ball is not None
    assert abs(bearing(pitch, *pitch.ball.position)) < b - 0.3


def test_ball_to_the_right_turns_the_body_right() -> None:
    pitch = Pitch(robot(), ball=(math.cos(-0.8), math.sin(-0.8)))
    pitch.kick_off()
    pitch.run(3.0)
    assert pitch.body.theta < -0.3


def test_head_tracks_the_ball_bearing() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.4))
    pitch.run(0.5)
    target = pitch.command.targets
    assert target["HeadYaw"] == pytest.approx(bearing(pitch, 1.0, 0.4), abs=0.05)
    assert target["HeadPitch"] > 0.0  # looking down at a ball about a metre away


def test_unseen_ball_searches_by_turning_in_place_and_sweeping_the_head() -> None:
    pitch = Pitch(robot(), ball=None)
    yaws: list[float] = []
    pitch.run(6.0, lambda p: yaws.append(p.command.targets["HeadYaw"]))
    assert "Robot/Play/Body/Search" in pitch.robot.path()
    assert abs(pitch.body.theta) > 0.5
    assert math.hypot(pitch.body.x, pitch.body.y) < 0.05
    assert max(yaws) > 1.0 and min(yaws) < -1.0
    assert pitch.body.fallen is None


def test_ball_behind_is_found_by_searching_then_approached() -> None:
    pitch = Pitch(robot(), ball=(-1.0, 0.2))
    pitch.run(12.0)
    assert abs(bearing(pitch, -1.0, 0.2)) < 0.5
    assert pitch.robot.world.ball_age(pitch.time) < 0.5
    assert math.hypot(pitch.body.x + 1.0, pitch.body.y - 0.2) < 0.9
    assert pitch.body.fallen is None


def test_goal_bearing_comes_from_the_opponent_posts() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.0))
    pitch.kick_off(6.0)  # a whole sweep of the head: both far posts are seen
    world = pitch.robot.world
    assert all(t is not None and pitch.time - t < 6.0 for t in world.post_seen)
    assert world.goal_bearing(pitch.time) == pytest.approx(0.0, abs=0.03)
    # As the red team (after half time), attacking −x and facing it, the blue posts are it.
    red = SimpleRobot(TEAM, 1, 0.0, start_heading=math.pi)
    other = Pitch(red, ball=(-1.0, 0.3), heading=math.pi, colour=1)
    other.kick_off(6.0)
    assert other.robot.world.opponent == "blue"
    world = other.robot.world
    assert all(t is not None and other.time - t < 6.0 for t in world.post_seen)
    assert world.goal_bearing(other.time) == pytest.approx(0.0, abs=0.03)
    # Turned away, it knows the goal is behind, from the odometry, without seeing posts.
    world.replaced(math.pi)
    world.heading = 0.0
    assert abs(world.goal_bearing(other.time)) == pytest.approx(math.pi)


def test_near_the_ball_with_the_goal_off_to_the_side_walks_round_it() -> None:
    # The ball is beside the robot: facing it, the goal is off to the side.
    pitch = Pitch(robot(), ball=(0.0, 0.35))
    pitch.kick_off()
    pitch.run(3.0)
    assert "Robot/Play/Body/Circle" in pitch.robot.path()
    assert pitch.body.theta > 1.0
    gaps: list[float] = []
    pitch.run(8.0, lambda p: gaps.append(math.hypot(p.ball.x - p.body.x, p.ball.y - p.body.y)))  # type: ignore[union-attr]
    assert pitch.body.fallen is None
    assert pitch.body.theta < 0.6  # it has come round towards the goal
    assert max(gaps) < 0.55  # staying near the ball


def test_a_robot_close_in_front_is_stepped_away_from() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.0), robots=((0.28, 0.05),))
    pitch.kick_off()
    pitch.run(0.5)
    assert "Robot/Play/Body/Avoid" in pitch.robot.path()
    pitch.run(4.0)
    assert pitch.body.fallen is None
    assert math.hypot(0.28 - pitch.body.x, 0.05 - pitch.body.y) > 0.33
    assert pitch.body.y < -0.02  # aside, away from it (it is to the left)


# --- falls -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("side", "frames"), [("front", GETUP_FRONT), ("back", GETUP_BACK)])
def test_fall_plays_the_matching_getup_and_stands_again(side: str, frames: Keyframes) -> None:
    pitch = Pitch(robot(), ball=(1.5, 0.0))
    pitch.run(1.5)  # walking
    pitch.body.fall(side)
    fell_at = pitch.time
    commands: list[tuple[float, str | None, JointCommand]] = []
    up_at = None
    for _ in range(1000):
        command = pitch.tick()
        commands.append((pitch.time, pitch.robot.mode, command))
        if up_at is None and pitch.body.fallen is None:
            up_at = pitch.time
    assert up_at is not None and up_at - fell_at < duration(frames) + 1.0
    # The get-up started soon after the fall, and the command followed its keyframes.
    start = next(t for t, mode, _ in commands if mode == "getup")
    assert start - fell_at < 0.5
    checked = 0
    for t, _, c in commands:
        if start <= t < start + duration(frames) - 1e-6:
            expected = interpolate(frames, t - start)
            assert {n: c.targets[n] for n in expected} == pytest.approx(expected, abs=1e-9)
            checked += 1
    assert checked > 300
    # And then it plays again: up, walking, not falling.
    x_up = pitch.body.x
    pitch.run(3.0)
    assert pitch.robot.mode == "play"
    assert pitch.body.fallen is None
    assert pitch.body.x > x_up + 0.05


# --- kicking ---------------------------------------------------------------------------------


def foot_speeds(pitch: Pitch, leg: str, seconds: float) -> list[float]:
    """Forward speed (m/s, along the heading) of a foot each tick, from body.foot_pose."""
    out = []
    prev = pitch.body.foot_pose(leg)
    heading = pitch.body.theta
    for _ in range(round(seconds / TICK)):
        pitch.tick()
        cur = pitch.body.foot_pose(leg)
        dx, dy = cur[0] - prev[0], cur[1] - prev[1]
        out.append((math.cos(heading) * dx + math.sin(heading) * dy) / TICK)
        prev = cur
        assert pitch.body.fallen is None
    return out


def kick_started(pitch: Pitch, within: float = 1.0) -> float:
    """Run until the kick's strike begins; its start time."""
    kick = pitch.robot.engine.instance("Robot/Play/Body/Kick")
    for _ in range(round(within / TICK)):
        pitch.tick()
        if kick.active and kick.memory.start is not None:
            start: float = kick.memory.start
            return start
    raise AssertionError("no kick")


@pytest.mark.parametrize(("leg", "side"), [("R", -1.0), ("L", 1.0)])
def test_ball_at_the_kick_spot_is_kicked_without_falling(leg: str, side: float) -> None:
    pitch = Pitch(robot(), ball=(KICK_X, side * KICK_Y))
    pitch.kick_off()
    playing = pitch.time
    start = kick_started(pitch)
    assert start - playing < 0.05
    assert pitch.robot.engine.instance("Robot/Play/Body/Kick").memory.leg == leg
    frames = KICK_RIGHT if leg == "R" else KICK_LEFT
    player = MotionPlayer()
    player.start(frames, start)
    x0, y0 = pitch.body.x, pitch.body.y
    prev = pitch.body.foot_pose(leg)
    speeds = []
    while pitch.time < start + duration(frames) - 1e-6:
        assert legs(pitch.command) == pytest.approx(player.targets(pitch.time), abs=1e-9)
        pitch.tick()
        cur = pitch.body.foot_pose(leg)
        speeds.append((cur[0] - prev[0]) / TICK)  # heading 0: forward is +x
        prev = cur
        assert pitch.body.fallen is None
    assert 0.8 < max(speeds) < 2.0
    assert math.hypot(pitch.body.x - x0, pitch.body.y - y0) < 0.01  # kicked where it stood
    pitch.run(1.0)  # (the ball does not roll here, so it kicks again)
    assert pitch.body.fallen is None


def test_the_support_foot_stays_put_during_the_kick() -> None:
    pitch = Pitch(robot(), ball=(KICK_X, -KICK_Y))
    pitch.kick_off()
    kick_started(pitch)
    start = pitch.body.foot_pose("L")
    support = foot_speeds(pitch, "L", duration(KICK_RIGHT))
    assert max(abs(v) for v in support) < 0.05
    assert pitch.body.foot_pose("L")[0] == pytest.approx(start[0], abs=0.01)
    assert pitch.body.support in ("L", "both")


def test_a_kick_sends_the_ball_towards_the_goal() -> None:
    pitch = Pitch(robot(), ball=(KICK_X, -KICK_Y), rolling=True)
    pitch.kick_off()
    pitch.run(4.0)
    ball = pitch.ball
    assert ball is not None
    assert pitch.body.fallen is None
    assert ball.x > 0.6
    assert abs(ball.y + KICK_Y) < 0.4 * ball.x


def test_walks_to_a_ball_and_kicks_it_forward() -> None:
    pitch = Pitch(robot(), ball=(1.0, 0.15), rolling=True)
    pitch.kick_off()
    kicked: list[float] = []
    pitch.run(
        25.0,
        lambda p: (
            kicked.append(p.time)
            if any(x.endswith("/Kick") for x in p.robot.path()) and not kicked
            else None
        ),
    )
    ball = pitch.ball
    assert ball is not None
    assert kicked, "never kicked"
    assert pitch.body.fallen is None
    assert ball.x > 1.8


# --- the team and the cost ---------------------------------------------------------------------


def test_the_hierarchy_and_its_trace() -> None:
    r = SimpleRobot(TEAM, 2, 0.0, trace=True)
    described = r.hierarchy.describe()["modules"]
    assert set(described) == {
        "Robot", "GetUp", "Stand", "Play", "Head", "Body",
        "Search", "Avoid", "Approach", "Circle", "Kick",
    }  # fmt: skip
    assert described["Robot"]["effectors"] == ["arms", "head", "legs"]
    assert described["Body"]["effectors"] == ["legs"]
    pitch = Pitch(r, ball=(1.0, 0.0))
    pitch.run(0.3)
    paths = [n.path for n in r.engine.record().nodes]
    assert "Robot/Play/Body/Approach" in paths and "Robot/Play/Head" in paths
    assert set(r.last_command) == {"head", "arms", "legs"}


def test_team_makes_three_independent_players() -> None:
    team = SimpleTeam(TEAM, math.pi)
    robots = [team.robot(p) for p in (1, 2, 3)]
    assert [r.player for r in robots] == [1, 2, 3]
    assert robots[0].walk is not robots[1].walk
    assert robots[0].world.opponent == "blue"
    with pytest.raises(ValueError):
        team.robot(4)


def test_cost_per_act_call() -> None:
    pitch = Pitch(robot(), ball=(1.5, 0.3))
    frames = [pitch.step() for _ in range(5)]
    costs = []
    for _ in range(600):
        frame = pitch.step()
        t0 = time.perf_counter()
        pitch.command = pitch.robot.act(frame)
        costs.append(time.perf_counter() - t0)
    assert frames
    median = statistics.median(costs) * 1e6
    print(f"median act(): {median:.1f} µs")
    assert median < 1000.0  # generous for slow CI; typically well under 150 µs
