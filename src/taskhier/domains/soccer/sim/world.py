"""The simulated match: field, ball, six Nao bodies and the GameController, stepped at 100 Hz.

Each `step(commands)` applies every robot's joint targets, moves the bodies (only through
their legs), resolves robot–robot contacts (hard ones make robots fall), rolls the ball
against posts, bodies and feet (a swinging foot is what kicks it), applies the rules (goals,
ball out, robots leaving the field are penalised for 30 s) and returns each robot's sensor
frame. GameController packets travel through the real encoder at 2 Hz and on every change;
with a `RemoteGameController` the GameController runs in its own process and the frames
carry the bytes it broadcast.

How hostile the world is, is its :class:`~.profile.WorldProfile`. In the realistic one (the
default) the feet slip by a share that varies per robot and per step, so the odometry a robot
computes from its legs drifts; each robot sees through one camera at a time, from the camera's
real pose, with occlusion and false detections (:mod:`.vision`); the teams change ends (and
colours) at half time, carried by their handlers to their new half's touch line, and walk to
their kick-off places in READY; a :class:`~.referee.Referee` judges the 2010 rules every tick
(pushing, illegal defender, ball holding, inactive robots), moves the robots that are not
legally placed when the game enters SET, and the ball goes back on the field by the 2010
throw-in rule. In the benign profile every robot is carried to its kick-off
spot when the game enters SET, both cameras see at once and nothing is hidden or false.

A penalised robot stands off the field beside the halfway line and comes back on the −y
touch line, at its kick-off x, when the penalty ends.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from taskhier.domains.soccer.gamecontroller.broadcaster import PACKET_PERIOD, packet_due
from taskhier.domains.soccer.gamecontroller.controller import GameController, MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState, GoalColour, Penalty, encode
from taskhier.domains.soccer.nao.gait import stand_pose
from taskhier.domains.soccer.nao.kinematics import leg_stance
from taskhier.domains.soccer.nao.places import DEFENDING, KICKOFF, RETURN_HEADING, START_X
from taskhier.domains.soccer.nao.sway import STEP_CYCLE
from taskhier.domains.soccer.sim.ball import Ball, Obstacle
from taskhier.domains.soccer.sim.body import RobotBody
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD, BallEvent, FieldGeometry
from taskhier.domains.soccer.sim.interface import TICK, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.joints import JointState
from taskhier.domains.soccer.sim.profile import WorldProfile, profile_named
from taskhier.domains.soccer.sim.referee import Call, PlayView, Referee, RobotView
from taskhier.domains.soccer.sim.vision import (
    FALLEN_CAMERA_HEIGHT,
    TOP_CAMERA,
    FieldFeatures,
    Noise,
    Sighting,
    Vision,
    WorldObject,
)

if TYPE_CHECKING:
    from taskhier.domains.soccer.runtime.gamecontroller_process import RemoteGameController

ROBOT_RADIUS = 0.1
#: Weight of each tick's velocity in the walking velocity (an average over about one step).
WALKING_GAIN = TICK / STEP_CYCLE
FOOT_RADIUS = 0.04
ROBOT_HEIGHT = 0.58
#: Jersey colours by GameController team colour (0 blue, 1 red).
JERSEYS = ("blue", "red")
#: A thing that can be seen and the name of the robot it is (None if it is not one).
Seen = tuple[str | None, WorldObject]
#: The pelvis height of the stand pose, at which the camera is `Camera.height` high.
_STAND_HEIGHT = leg_stance(stand_pose())[6]


@dataclass
class SimRobot:
    """One robot on (or beside) the field."""

    name: str
    team: str
    team_number: int
    player: int
    body: RobotBody
    joints: JointState
    vision: Vision
    penalised: bool = False
    limp: bool = False
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    velocity: tuple[float, float] = (0.0, 0.0)
    #: The velocity averaged over about one step: the body's walking motion without the
    #: pelvis's side-to-side rock, which is what two robots bump with.
    walking_velocity: tuple[float, float] = (0.0, 0.0)
    feet: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)
    was_fallen: bool = False
    #: The camera streaming (one at a time in the realistic profile); a switch costs an image.
    camera: int = TOP_CAMERA
    switching: bool = False
    #: The feet's grip: this robot's mean slip, and which foot bore the weight last tick.
    slip_mean: float = 0.9
    left_bearing: bool = True
    slip_rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))


@dataclass
class MatchStats:
    """What happened so far."""

    falls: int = 0
    getups: int = 0
    penalties: int = 0
    goals: list[tuple[float, str]] = field(default_factory=list)
    outs: int = 0
    clipped: int = 0


class World:
    """A deterministic SPL 2010 match between teams "A" (`team_numbers[0]`, attacking +x)
    and "B". `game_controller` replaces the in-process GameController by one in its own
    process (made for the same teams and rules)."""

    def __init__(
        self,
        *,
        seed: int = 0,
        rules: MatchRules | None = None,
        team_numbers: tuple[int, int] = (1, 2),
        packet_version: int = 7,
        geometry: FieldGeometry = DEFAULT_FIELD,
        game_controller: RemoteGameController | None = None,
        profile: str | WorldProfile = "realistic",
    ) -> None:
        self.profile = profile_named(profile)
        self.rules = rules or MatchRules()
        self.field = geometry
        self.team_numbers = {"A": team_numbers[0], "B": team_numbers[1]}
        if game_controller is not None and (
            game_controller.rules != self.rules or game_controller.team_numbers != team_numbers
        ):
            raise ValueError("the GameController must be made for this match's teams and rules")
        self.gc = game_controller or GameController(
            team_numbers, self.rules, version=packet_version
        )
        self.ball = Ball()
        self.ball.place(*geometry.kickoff_spot())
        self.time = 0.0
        self.last_touch: str | None = None
        self.stats = MatchStats()
        self.log: list[tuple[float, str]] = []
        self._last_packet: float | None = None
        self._touching: set[tuple[str, str]] = set()
        self._pending: tuple[bytes, ...] = ()
        self._half = self.gc.half
        self.referee = Referee(geometry) if self.profile.referee_places else None
        self._toucher_x: float | None = None
        self._features = FieldFeatures.of(geometry)
        self._posts = self._post_objects()
        self.robots: dict[str, SimRobot] = {}
        profile = self.profile
        noise = Noise(false_rate=profile.false_rate)
        for index, (team, player) in enumerate(
            (t, p) for t in ("A", "B") for p in range(1, self.rules.players_per_team + 1)
        ):
            joints = JointState()
            joints.set(stand_pose())
            slip_rng = np.random.default_rng([seed, index, 1])
            slip = profile.slip + profile.slip_robot * float(slip_rng.standard_normal())
            robot = SimRobot(
                name=f"{team}{player}",
                team=team,
                team_number=self.team_numbers[team],
                player=player,
                body=RobotBody(),
                joints=joints,
                vision=Vision(
                    np.random.default_rng([seed, index]), noise=noise, post_sides=profile.post_sides
                ),
                slip_mean=min(1.0, max(0.5, slip)),
                slip_rng=slip_rng,
            )
            self.robots[robot.name] = robot
        self._place_for_half()

    # ----------------------------------------------------------------- placement
    def defends(self, team: str) -> str:
        """Which goal (named as in :mod:`.field`: "A" is the −x goal, the blue one) ``team``
        defends now: the goal of its current team colour's match (blue team, blue goal)."""
        goal = self.gc.colours_of(self.team_numbers[team]).goal
        return "A" if goal is GoalColour.BLUE else "B"

    def own_goal_sign(self, team: str) -> float:
        """−1.0 if ``team`` defends the −x goal now, +1.0 if it defends the +x goal."""
        return -1.0 if self.defends(team) == "A" else 1.0

    def _goal_signs(self) -> dict[str, float]:
        """:meth:`own_goal_sign` of both teams, as the referee and the field rules take it."""
        return {team: self.own_goal_sign(team) for team in ("A", "B")}

    def _kickoff_spot(self, robot: SimRobot) -> tuple[float, float, float]:
        kicking = self.gc.kicking_team == robot.team_number
        table = KICKOFF if kicking else DEFENDING
        x, y = table[(robot.player - 1) % len(table)]
        if self.own_goal_sign(robot.team) > 0:
            return -x, -y, math.pi
        return x, y, 0.0

    def _start_spot(self, robot: SimRobot) -> tuple[float, float, float]:
        x = START_X[(robot.player - 1) % len(START_X)] * -self.own_goal_sign(robot.team)
        return x, -self.field.half_width, RETURN_HEADING

    def _place_for_half(self) -> None:
        """The handlers put the robots down for a half: on their touch line (realistic) or on
        their kick-off spots (benign)."""
        if not self.profile.referee_places:
            self._place_for_kickoff()
            return
        for robot in self.robots.values():
            if not robot.penalised:
                self._put(robot, *self._start_spot(robot))
        self.ball.place(*self.field.kickoff_spot())

    def _place_for_kickoff(self) -> None:
        for robot in self.robots.values():
            if not robot.penalised:
                self._carry(robot, *self._kickoff_spot(robot))
        self.ball.place(*self.field.kickoff_spot())

    def _put(self, robot: SimRobot, x: float, y: float, theta: float) -> None:
        robot.body.place(x, y, theta)
        robot.joints.set(stand_pose())
        robot.pose = (x, y, theta)
        robot.velocity = robot.walking_velocity = (0.0, 0.0)
        robot.feet = {}
        robot.was_fallen = False
        robot.switching = False

    def _carry(self, robot: SimRobot, x: float, y: float, theta: float) -> None:
        """The referee moves a robot as it is (a fallen one is stood up and put down)."""
        if robot.body.fallen is not None:
            self._put(robot, x, y, theta)
            return
        robot.body.carry(x, y, theta)
        robot.pose = (robot.body.x, robot.body.y, robot.body.theta)
        robot.velocity = robot.walking_velocity = (0.0, 0.0)
        robot.feet = {}

    def _sideline(self, robot: SimRobot) -> tuple[float, float, float]:
        side = 1.0 if robot.team == "A" else -1.0
        y = -(self.field.half_width + 0.4)
        return -0.3 * side * robot.player, y, math.pi / 2

    # ----------------------------------------------------------------- stepping
    def start(self) -> None:
        """Leave INITIAL (the referee's whistle)."""
        self.gc.start(self.time)
        self.log.append((self.time, self.gc.events[-1][1]))

    def step(self, commands: Mapping[str, JointCommand]) -> dict[str, SensorFrame]:
        """One 10 ms tick; `commands` maps robot names to their joint targets."""
        self.time = round(self.time + TICK, 9)
        now = self.time
        state_before = self.gc.state
        for name, robot in self.robots.items():
            command = commands.get(name)
            if command is not None and not (robot.penalised or robot.limp):
                if command.targets:
                    robot.joints.command(command.targets)
                if command.camera is not None and command.camera != robot.camera:
                    robot.camera = command.camera
                    robot.switching = self.profile.one_camera
            if robot.limp and robot.body.fallen is None:
                robot.body.fall("front", "limp")
            self._move(robot)
        self._collide_robots()
        event = self.ball.step(TICK, self._obstacles(), self.field)
        self._note_touch()
        if event is not None:
            self._ball_event(event, now)
        self._robots_off_field(now)
        self.gc.update(now)
        self._rejoin(now)
        entered_set = self.gc.state is GameState.SET and state_before is not GameState.SET
        if self.gc.half != self._half:
            self._half = self.gc.half
            self._place_for_half()
        elif entered_set and self.referee is None:
            self._place_for_kickoff()
        if self.referee is not None:
            self._judge(now, entered_set)
        self._count_falls()
        packets = self._packets(now)
        things: list[Seen] | None = None
        frames = {}
        for name, robot in self.robots.items():
            image = robot.vision.frame_due(now) and not robot.penalised
            if image and things is None:
                things = self._things()
            frames[name] = self._frame(robot, things if image else None, packets, now)
        return frames

    def play_view(self) -> PlayView:
        """What the referee sees this tick: every robot, the ball and who touched it last."""
        kicking = next(
            (team for team, number in self.team_numbers.items() if number == self.gc.kicking_team),
            None,
        )
        robots = tuple(
            RobotView(
                name=r.name,
                team=r.team,
                player=r.player,
                x=r.body.x,
                y=r.body.y,
                theta=r.body.theta,
                vx=r.walking_velocity[0],
                vy=r.walking_velocity[1],
                fallen=r.body.fallen is not None,
                penalised=r.penalised,
            )
            for r in self.robots.values()
        )
        ball = self.ball
        return PlayView(
            time=self.time,
            state=self.gc.state,
            kicking_team=kicking,
            own_goal_sign=self._goal_signs(),
            ball=(ball.x, ball.y, ball.vx, ball.vy),
            last_touch=self.last_touch,
            robots=robots,
            contacts=tuple(sorted(self._touching)),
        )

    def _judge(self, now: float, entered_set: bool) -> None:
        """The referee's calls of this tick, and at SET its placements."""
        assert self.referee is not None
        view = self.play_view()
        for call in self.referee.judge(view):
            self._penalise(self.robots[call.robot], call, now)
        if entered_set:
            for name, spot in self.referee.placements(view).items():
                self._carry(self.robots[name], *spot)
                self.log.append((now, f"{name} placed by the referee"))

    def _penalise(self, robot: SimRobot, call: Call, now: float) -> None:
        """Take the robot off for ``call`` (the referee calls only in PLAYING; leaving the
        field is penalised in any state)."""
        if robot.penalised:
            return
        seconds = call.seconds
        if seconds is None:  # out for the rest of the half
            seconds = self.gc.secs_remaining + 1.0
        self.gc.penalise(robot.team_number, robot.player, call.penalty, now, seconds)
        robot.penalised = True
        self.stats.penalties += 1
        self.log.append((now, f"{robot.name} penalised: {call.reason}"))
        self._put(robot, *self._sideline(robot))

    def _move(self, robot: SimRobot) -> None:
        if robot.penalised:
            return
        body = robot.body
        x0, y0, _ = robot.pose
        feet_before = robot.feet
        left_bearing = body.load_left >= 0.5
        if left_bearing != robot.left_bearing:
            robot.left_bearing = left_bearing
            step = self.profile.slip_step * float(robot.slip_rng.standard_normal())
            body.slip = min(1.0, max(0.3, robot.slip_mean + step))
        body.step(TICK, robot.joints)
        x = body.x
        y = body.y
        robot.pose = (x, y, body.theta)
        vx, vy = (x - x0) / TICK, (y - y0) / TICK
        robot.velocity = (vx, vy)
        wx, wy = robot.walking_velocity
        robot.walking_velocity = (wx + WALKING_GAIN * (vx - wx), wy + WALKING_GAIN * (vy - wy))
        (lx, ly, _), (rx, ry, _) = body.feet()
        if feet_before:  # both feet, or none just after the robot was put down
            old_l = feet_before["L"]
            old_r = feet_before["R"]
            robot.feet = {
                "L": (lx, ly, (lx - old_l[0]) / TICK, (ly - old_l[1]) / TICK),
                "R": (rx, ry, (rx - old_r[0]) / TICK, (ry - old_r[1]) / TICK),
            }
        else:
            robot.feet = {"L": (lx, ly, 0.0, 0.0), "R": (rx, ry, 0.0, 0.0)}

    def _collide_robots(self) -> None:
        """Keep robots apart; the tick two robots first touch is an impact, and its closing
        speed (of their walking velocities, along the line between them) may make them
        fall."""
        active = [r for r in self.robots.values() if not r.penalised]
        touching: set[tuple[str, str]] = set()
        reach = 2 * ROBOT_RADIUS
        for i, a in enumerate(active):
            a_body = a.body
            for b in active[i + 1 :]:
                b_body = b.body
                # Apart by the reach along x or y: hypot(dx, dy) >= |dx| in floating point
                # too, so the overlap below would not be positive (most pairs, most ticks).
                dx = b_body.x - a_body.x
                if dx >= reach or dx <= -reach:
                    continue
                dy = b_body.y - a_body.y
                if dy >= reach or dy <= -reach:
                    continue
                distance = math.hypot(dx, dy)
                overlap = reach - distance
                if overlap <= 0:
                    continue
                touching.add((a.name, b.name))
                nx, ny = (dx / distance, dy / distance) if distance > 1e-9 else (1.0, 0.0)
                if (a.name, b.name) not in self._touching:
                    (avx, avy), (bvx, bvy) = a.walking_velocity, b.walking_velocity
                    closing = (avx - bvx) * nx + (avy - bvy) * ny
                    for robot, direction in ((a, math.atan2(ny, nx)), (b, math.atan2(-ny, -nx))):
                        if robot.body.fallen is None and closing > 0:
                            robot.body.collide(closing, direction)
                for robot, sign in ((a, -0.5), (b, 0.5)):
                    if robot.body.fallen is None:
                        self._shift(robot, sign * overlap * nx, sign * overlap * ny)
        self._touching = touching

    @staticmethod
    def _shift(robot: SimRobot, dx: float, dy: float) -> None:
        """Push a standing robot aside (contact), keeping its joints, gait and balance."""
        body = robot.body
        body.slide(dx, dy)
        robot.pose = (body.x, body.y, body.theta)

    def _obstacles(self) -> list[Obstacle]:
        out: list[Obstacle] = []
        for robot in self.robots.values():
            if robot.penalised:
                continue
            vx, vy = robot.velocity
            out.append((robot.body.x, robot.body.y, ROBOT_RADIUS, vx, vy))
            for fx, fy, fvx, fvy in robot.feet.values():
                out.append((fx, fy, FOOT_RADIUS, fvx, fvy))
        return out

    def _note_touch(self) -> None:
        bx, by, reach = self.ball.x, self.ball.y, self.ball.radius + 0.01
        body_reach = ROBOT_RADIUS + reach
        foot_reach = FOOT_RADIUS + reach
        hypot = math.hypot
        for robot in self.robots.values():
            if robot.penalised:
                continue
            body = robot.body
            if hypot(bx - body.x, by - body.y) <= body_reach or any(
                hypot(bx - fx, by - fy) <= foot_reach for fx, fy, _, _ in robot.feet.values()
            ):
                self.last_touch = robot.team
                self._toucher_x = body.x
                return

    def _ball_event(self, event: BallEvent, now: float) -> None:
        if event.kind == "goal" and event.team is not None:
            scorer = self.field.scorer(event, self._goal_signs())
            counts = self.referee is None or self.referee.goal_counts(self.play_view())
            self.log.append((now, f"goal for {scorer}" if counts else f"no goal for {scorer}"))
            if self.gc.state is GameState.PLAYING:
                if counts:
                    self.gc.goal(self.team_numbers[scorer], now)
                    self.stats.goals.append((now, scorer))
                else:
                    self.gc.no_goal(self.team_numbers[scorer], now)
            self.ball.place(*self.field.kickoff_spot())
            return
        self.stats.outs += 1
        spot = self.field.placement(event, self.last_touch, self._goal_signs(), self._toucher_x)
        self.log.append((now, f"ball out ({event.kind}) → {spot[0]:.2f}, {spot[1]:.2f}"))
        self.ball.place(*spot)

    def _robots_off_field(self, now: float) -> None:
        limit_x = self.field.half_length + 0.3
        limit_y = self.field.half_width + 0.3
        for robot in self.robots.values():
            body = robot.body
            if robot.penalised or (abs(body.x) <= limit_x and abs(body.y) <= limit_y):
                continue
            left = Call(
                robot.name, Penalty.LEAVING_THE_FIELD, "left the field", self.rules.penalty_seconds
            )
            self._penalise(robot, left, now)

    def _rejoin(self, now: float) -> None:
        for robot in self.robots.values():
            if robot.penalised and self.gc.penalty_of(robot.team_number, robot.player) is (
                Penalty.NONE
            ):
                robot.penalised = False
                x, _, _ = self._kickoff_spot(robot)
                y = -self.field.half_width
                self._put(robot, x, y, math.pi / 2)
                self.log.append((now, f"{robot.name} back on the field"))

    def _count_falls(self) -> None:
        for robot in self.robots.values():
            fallen = robot.body.fallen is not None
            if fallen and not robot.was_fallen:
                self.stats.falls += 1
                self.log.append((self.time, f"{robot.name} fell ({robot.body.fall_cause})"))
            elif robot.was_fallen and not fallen:
                self.stats.getups += 1
            robot.was_fallen = fallen

    def _packets(self, now: float) -> tuple[bytes, ...]:
        gc = self.gc
        if not isinstance(gc, GameController):
            return gc.packets(now)
        if not (packet_due(self._last_packet, now, PACKET_PERIOD) or gc.changed):
            return ()
        self._last_packet = now
        gc.changed = False
        return (encode(gc.data(now)),)

    def _frame(
        self,
        robot: SimRobot,
        things: list[Seen] | None,
        packets: tuple[bytes, ...],
        now: float,
    ) -> SensorFrame:
        body = robot.body
        angles = robot.joints.readings()
        sightings: tuple[Sighting, ...] = ()
        camera: int | None = None
        if things is not None:
            if robot.switching:
                robot.switching = False
                things = None
            else:
                camera = robot.camera if self.profile.one_camera else None
                sightings = self._look(robot, angles, camera, things)
        return SensorFrame(
            time=now,
            name=robot.name,
            team_number=robot.team_number,
            player=robot.player,
            joints=angles,
            foot_sensors=body.foot_sensors(),
            imu=body.imu(),
            sightings=sightings,
            game_packets=packets,
            camera_frame=things is not None,
            camera=camera,
        )

    def _look(
        self,
        robot: SimRobot,
        angles: Mapping[str, float],
        camera: int | None,
        things: list[Seen],
    ) -> tuple[Sighting, ...]:
        """One image from the robot's camera where it really is: the pelvis rocks, bent legs
        lower the camera, and a fallen robot's lies on the carpet tilted with the torso."""
        body = robot.body
        vision = robot.vision
        profile = self.profile
        height = vision.camera.height + (body.height - _STAND_HEIGHT)
        tilt = 0.0
        if profile.fallen_camera and body.fallen is not None:
            tilt = body.imu()[1]
            height = FALLEN_CAMERA_HEIGHT + (height - FALLEN_CAMERA_HEIGHT) * math.cos(tilt)
        name = robot.name
        others = [thing for owner, thing in things if owner != name]
        occluders = [(t.x, t.y) for t in others if t.kind == "robot"] if profile.occlusion else []
        seen = vision.observe(
            robot.pose,
            angles["HeadYaw"],
            angles["HeadPitch"],
            others,
            camera=camera,
            height=height,
            torso_pitch=tilt,
            occluders=occluders,
            features=self._features,
        )
        return tuple(seen)

    def _post_objects(self) -> list[WorldObject]:
        """The four posts by colour, with their side seen facing the goal from the field."""
        posts = []
        for goal in ("A", "B"):
            colour = self.field.goal_colour(goal)
            for (x, y), side in zip(self.field.goal_posts(goal), ("left", "right"), strict=True):
                if goal == "B":
                    side = "right" if side == "left" else "left"
                posts.append(WorldObject("post", colour, x, y, 0.0, self.field.goal_height, side))
        return posts

    def _things(self) -> list[Seen]:
        """Everything that can be seen this tick, as vision knows it (a robot by its jersey
        colour, not its name), each with the name of the robot it is (None for the rest):
        made once a tick for every camera that takes an image."""
        ball = self.ball
        things: list[Seen] = [
            (None, WorldObject("ball", "ball", ball.x, ball.y, 0.0, 2 * ball.radius))
        ]
        things += [(None, post) for post in self._posts]
        for other in self.robots.values():
            if not other.penalised:
                jersey = JERSEYS[self.gc.colours_of(other.team_number).team % 2]
                body = other.body
                things.append(
                    (other.name, WorldObject("robot", jersey, body.x, body.y, 0.0, ROBOT_HEIGHT))
                )
        return things

    def carry(self, name: str, x: float, y: float, theta: float, why: str) -> None:
        """The referee picks robot ``name`` up and puts it down at ``(x, y, theta)`` as it is
        (a fallen one stood up), logged as ``why``: the robot is not told (a disturbance,
        :mod:`.disturbances`)."""
        self._carry(self.robots[name], x, y, theta)
        self.log.append((self.time, f"{name} {why}"))

    def go_limp(self, name: str, why: str) -> None:
        """The robot's controller is gone (a crashed or stalled process): like a real Nao
        whose motors lose stiffness, it collapses and takes no more commands."""
        robot = self.robots[name]
        robot.limp = True
        self.log.append((self.time, f"{name} went limp: {why}"))

    # ----------------------------------------------------------------- views
    def score(self) -> dict[str, int]:
        """Goals per team label."""
        return {team: self.gc.teams[i].score for i, team in enumerate(("A", "B"))}

    def clipped(self) -> int:
        """Joint commands clipped to the Nao's limits so far, over all robots."""
        return sum(sum(r.joints.clipped.values()) for r in self.robots.values())

    def snapshot(self) -> tuple[float, ...]:
        """The match's physical state as numbers (for determinism checks and logs)."""
        values = [self.time, self.ball.x, self.ball.y, self.ball.vx, self.ball.vy]
        for robot in self.robots.values():
            values += [robot.body.x, robot.body.y, robot.body.theta]
        return tuple(round(v, 9) for v in values)
