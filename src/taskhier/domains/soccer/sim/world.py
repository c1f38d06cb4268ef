"""The simulated match: field, ball, six Nao bodies and the GameController, stepped at 100 Hz.

Each `step(commands)` applies every robot's joint targets, moves the bodies (only through
their legs), resolves robot–robot contacts (hard ones make robots fall), rolls the ball
against posts, bodies and feet (a swinging foot is what kicks it), applies the rules (goals,
ball out, robots leaving the field are penalised for 30 s) and returns each robot's sensor
frame. GameController packets travel through the real encoder at 2 Hz and on every change;
with a `RemoteGameController` the GameController runs in its own process and the frames
carry the bytes it broadcast.

Simplifications, by design: the teams keep their ends for both halves; when the game enters
SET the referee puts every robot on its kick-off position (as a referee would move robots
that did not get there in READY); a penalised robot stands off the field beside the halfway
line and comes back on its own touch line when the penalty ends.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from taskhier.domains.soccer.gamecontroller.broadcaster import PACKET_PERIOD, packet_due
from taskhier.domains.soccer.gamecontroller.controller import GameController, MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState, Penalty, encode
from taskhier.domains.soccer.sim.ball import Ball, Obstacle
from taskhier.domains.soccer.sim.body import STEP_CYCLE, RobotBody
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD, BallEvent, FieldGeometry
from taskhier.domains.soccer.sim.gait import stand_pose
from taskhier.domains.soccer.sim.interface import TICK, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.joints import JointState
from taskhier.domains.soccer.sim.vision import Sighting, Vision, WorldObject

if TYPE_CHECKING:
    from taskhier.domains.soccer.runtime.gamecontroller_process import RemoteGameController

ROBOT_RADIUS = 0.1
#: Weight of each tick's velocity in the walking velocity (an average over about one step).
WALKING_GAIN = TICK / STEP_CYCLE
FOOT_RADIUS = 0.04
ROBOT_HEIGHT = 0.58
#: Kick-off places of team A (attacking +x); team B's are mirrored. The kicking team's second
#: player stands nearer the centre.
KICKOFF = ((-2.7, 0.0), (-0.6, 0.0), (-1.2, -1.0))
DEFENDING = ((-2.7, 0.0), (-1.4, 0.3), (-1.4, -0.9))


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
    ) -> None:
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
        self.robots: dict[str, SimRobot] = {}
        for index, (team, player) in enumerate(
            (t, p) for t in ("A", "B") for p in range(1, self.rules.players_per_team + 1)
        ):
            joints = JointState()
            joints.set(stand_pose())
            robot = SimRobot(
                name=f"{team}{player}",
                team=team,
                team_number=self.team_numbers[team],
                player=player,
                body=RobotBody(),
                joints=joints,
                vision=Vision(np.random.default_rng([seed, index])),
            )
            self.robots[robot.name] = robot
        self._place_for_kickoff()

    # ----------------------------------------------------------------- placement
    def _kickoff_spot(self, robot: SimRobot) -> tuple[float, float, float]:
        kicking = self.gc.kicking_team == robot.team_number
        table = KICKOFF if kicking else DEFENDING
        x, y = table[(robot.player - 1) % len(table)]
        if robot.team == "B":
            return -x, -y, math.pi
        return x, y, 0.0

    def _place_for_kickoff(self) -> None:
        for robot in self.robots.values():
            if not robot.penalised:
                self._put(robot, *self._kickoff_spot(robot))
        self.ball.place(*self.field.kickoff_spot())

    def _put(self, robot: SimRobot, x: float, y: float, theta: float) -> None:
        robot.body.place(x, y, theta)
        robot.joints.set(stand_pose())
        robot.pose = (x, y, theta)
        robot.velocity = robot.walking_velocity = (0.0, 0.0)
        robot.feet = {}
        robot.was_fallen = False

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
        odometry: dict[str, tuple[float, float, float]] = {}
        for name, robot in self.robots.items():
            command = commands.get(name)
            if command is not None and command.targets and not (robot.penalised or robot.limp):
                robot.joints.command(command.targets)
            if robot.limp and robot.body.fallen is None:
                robot.body.fall("front", "limp")
            odometry[name] = self._move(robot)
        self._collide_robots()
        event = self.ball.step(TICK, self._obstacles(), self.field)
        self._note_touch()
        if event is not None:
            self._ball_event(event, now)
        self._robots_off_field(now)
        self.gc.update(now)
        self._rejoin(now)
        if self.gc.state is GameState.SET and state_before is not GameState.SET:
            self._place_for_kickoff()
        self._count_falls()
        packets = self._packets(now)
        return {
            name: self._frame(robot, odometry[name], packets, now)
            for name, robot in self.robots.items()
        }

    def _move(self, robot: SimRobot) -> tuple[float, float, float]:
        if robot.penalised:
            return 0.0, 0.0, 0.0
        body = robot.body
        before = robot.pose
        feet_before = robot.feet
        body.step(TICK, robot.joints)
        after = (body.x, body.y, body.theta)
        robot.pose = after
        dx, dy = after[0] - before[0], after[1] - before[1]
        vx, vy = dx / TICK, dy / TICK
        robot.velocity = (vx, vy)
        wx, wy = robot.walking_velocity
        robot.walking_velocity = (wx + WALKING_GAIN * (vx - wx), wy + WALKING_GAIN * (vy - wy))
        feet = {}
        for leg in ("L", "R"):
            fx, fy, _ = body.foot_pose(leg)
            old = feet_before.get(leg)
            vx, vy = ((fx - old[0]) / TICK, (fy - old[1]) / TICK) if old else (0.0, 0.0)
            feet[leg] = (fx, fy, vx, vy)
        robot.feet = feet
        cos, sin = math.cos(before[2]), math.sin(before[2])
        slip = body.slip or 1.0
        forward = (cos * dx + sin * dy) / slip
        left = (-sin * dx + cos * dy) / slip
        turn = math.remainder(after[2] - before[2], 2 * math.pi) / slip
        return forward, left, turn

    def _collide_robots(self) -> None:
        """Keep robots apart; the tick two robots first touch is an impact, and its closing
        speed (of their walking velocities, along the line between them) may make them
        fall."""
        active = [r for r in self.robots.values() if not r.penalised]
        touching: set[tuple[str, str]] = set()
        for i, a in enumerate(active):
            for b in active[i + 1 :]:
                dx, dy = b.body.x - a.body.x, b.body.y - a.body.y
                distance = math.hypot(dx, dy)
                overlap = 2 * ROBOT_RADIUS - distance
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
        for robot in self.robots.values():
            if robot.penalised:
                continue
            circles = [(robot.body.x, robot.body.y, ROBOT_RADIUS)]
            circles += [(fx, fy, FOOT_RADIUS) for fx, fy, _, _ in robot.feet.values()]
            if any(math.hypot(bx - x, by - y) <= r + reach for x, y, r in circles):
                self.last_touch = robot.team
                return

    def _ball_event(self, event: BallEvent, now: float) -> None:
        if event.kind == "goal" and event.team is not None:
            self.log.append((now, f"goal for {event.team}"))
            if self.gc.state is GameState.PLAYING:
                self.gc.goal(self.team_numbers[event.team], now)
                self.stats.goals.append((now, event.team))
            self.ball.place(*self.field.kickoff_spot())
            return
        self.stats.outs += 1
        spot = self.field.placement(event, self.last_touch)
        self.log.append((now, f"ball out ({event.kind}) → {spot[0]:.2f}, {spot[1]:.2f}"))
        self.ball.place(*spot)

    def _robots_off_field(self, now: float) -> None:
        limit_x = self.field.half_length + 0.3
        limit_y = self.field.half_width + 0.3
        for robot in self.robots.values():
            body = robot.body
            if robot.penalised or (abs(body.x) <= limit_x and abs(body.y) <= limit_y):
                continue
            self.gc.penalise(robot.team_number, robot.player, Penalty.LEAVING_THE_FIELD, now)
            robot.penalised = True
            self.stats.penalties += 1
            self.log.append((now, f"{robot.name} left the field: penalised"))
            self._put(robot, *self._sideline(robot))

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
        odometry: tuple[float, float, float],
        packets: tuple[bytes, ...],
        now: float,
    ) -> SensorFrame:
        body = robot.body
        angles = robot.joints.as_dict()
        sightings: tuple[Sighting, ...] = ()
        camera = robot.vision.frame_due(now) and not robot.penalised
        if camera:
            things = self._things(robot)
            sightings = tuple(
                robot.vision.observe(robot.pose, angles["HeadYaw"], angles["HeadPitch"], things)
            )
        return SensorFrame(
            time=now,
            name=robot.name,
            team_number=robot.team_number,
            player=robot.player,
            joints=angles,
            foot_sensors=body.foot_sensors(),
            imu=body.imu(),
            odometry=odometry,
            sightings=sightings,
            game_packets=packets,
            camera_frame=camera,
        )

    def _things(self, viewer: SimRobot) -> list[WorldObject]:
        things = [WorldObject("ball", "ball", self.ball.x, self.ball.y, 0.0, 2 * self.ball.radius)]
        for side in ("A", "B"):
            for index, (x, y) in enumerate(self.field.goal_posts(side)):
                things.append(
                    WorldObject("post", f"{side}{index}", x, y, 0.0, self.field.goal_height)
                )
        for other in self.robots.values():
            if other is not viewer and not other.penalised:
                things.append(
                    WorldObject("robot", other.name, other.body.x, other.body.y, 0.0, ROBOT_HEIGHT)
                )
        return things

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
