"""Cost of one polling tick: taskhier Engine vs py_trees 2.6 vs a hand-written controller.

Five shapes, each built every way in the same process:

  (a) 31 nodes: a concurrent root over 3 selectors, each over 3 sequences of
      (condition, running action).
  (b) the same shape with 5 selectors of 6 sequences: 1 + 5 + 30 + 60 = 96 nodes.
  (c) the four-room house (`taskhier.domains.fourroom.hierarchy.build_house`), fed a constant
      cell so that the robot "stays" in one room and the concurrent X ⊗ Y action keeps running.
  (d) a soccer player (31 instances): head ⊗ body ⊗ arms under a CONTINUE ⊗; the body picks
      by game state (table), then role (from ball and pose perception), the striker
      approaches or kicks, every behaviour walks through `@args` set by its state, and the
      walk drives two scoped legs of six joint primitives whose values are the legs' state.
      The sensors change every tick (a 240-tick feed: the ball comes closer, is lost now and
      then, is kicked, the robot is penalised for 10 ticks), so paths switch now and then.
  (e) a nine-level chain like rUNSWift's: game controller › player › role › striker › kick ›
      body › walk › legs › two legs of six motor primitives, with a varying phase.

Contenders per shape:

  taskhier        Engine(h, mode="polling"), one `tick(sensors)` per tick (compiled)
  taskhier+trace  the same with trace=True, and `engine.record()` after every tick
  interpreted     Engine(h, compiled=False): the same rules interpreted (the debugging path)
  py_trees        the equivalent tree ticked with `root.tick_once()` (no BehaviourTree wrapper)
  plain           a hand-written Python function for the same shape (the floor); for (d)
                  and (e) it calls the same observation, policy and joint functions

Work counted: per tick, the module instances in the execution tree plus the primitives
written ("work units"), for taskhier and plain; py_trees per node ticked. In (a) and (b)
exactly one sequence per selector has a true condition (the middle one). py_trees
behaviours read the same plain dict (not a py_trees Blackboard), so only tree overhead is
compared.

Timing: every contender is warmed up, then batches of N ticks (N sized to a target batch
duration) are timed with `time.perf_counter_ns` (`--cpu-time`: the thread's CPU time, for
a loaded machine), interleaving contenders batch by batch; the
median over batches is reported. The garbage collector stays enabled (as in a control loop) and
is run between batches. Before timing, the contenders must agree on the command at every tick
of the feed. Last, shape (d) runs for 1 to 600 robots, one engine per robot as rUNSWift
runs them, to show whether the cost per unit of work grows with the number of robots; a
last run builds as many engines as the largest but ticks only ten of them per step, which
tells the engines that exist apart from the memory one step touches.

Usage: python benchmarks/tick_overhead.py [--quick] [--json] [--cpu-time] [--shapes abcde]
       [--robots 1,10]
"""

from __future__ import annotations

import argparse
import gc
import itertools
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import ParallelPolicy, Status
from py_trees.composites import Parallel, Selector, Sequence

import taskhier
from taskhier import Concurrent, Engine, Hierarchy, Invoke, Module, Primitive, Scheme
from taskhier.domains.fourroom.env import ROOM, SIZE
from taskhier.domains.fourroom.hierarchy import DOWN, LEFT, RIGHT, ROOMS, ROUTE, UP, build_house
from taskhier.execution.engine import PRIMITIVE

Sensors = dict[str, Any]
Command = dict[str, Any]
Tick = Callable[[Sensors], Command]

FOURROOM_CELL: Sensors = {"x": 9, "y": 0}  # lower-right room: X moves left, Y moves up


# --------------------------------------------------------------------------- shapes (a), (b)
@dataclass(frozen=True)
class Grid:
    """A concurrent root over `selectors` selectors of `sequences` (condition, action) pairs."""

    selectors: int
    sequences: int

    @property
    def nodes(self) -> int:
        return 1 + self.selectors + 3 * self.selectors * self.sequences

    @property
    def true_index(self) -> int:
        return self.sequences // 2

    def cond(self, i: int, j: int) -> str:
        return f"c{i}_{j}"

    def eff(self, i: int, j: int) -> str:
        return f"e{i}_{j}"

    def conds(self) -> list[str]:
        return [self.cond(i, j) for i in range(self.selectors) for j in range(self.sequences)]

    def sensors(self, true_index: int | None = None) -> Sensors:
        k = self.true_index if true_index is None else true_index
        return {
            self.cond(i, j): j == k for i in range(self.selectors) for j in range(self.sequences)
        }


def first_true(*flags: bool) -> int:
    """Selector state: the index of the first sequence whose condition holds (-1 if none)."""
    for index, flag in enumerate(flags):
        if flag:
            return index
    return -1


def grid_hierarchy(grid: Grid) -> Hierarchy:
    selectors = []
    for i in range(grid.selectors):
        calls = []
        for j in range(grid.sequences):
            seq = Module(
                f"Seq{i}_{j}",
                inputs=(grid.cond(i, j),),
                actions=(Primitive(grid.eff(i, j), 1),),
            )
            calls.append(Invoke(seq))
        selectors.append(
            Module(
                f"Sel{i}",
                inputs=tuple(grid.cond(i, j) for j in range(grid.sequences)),
                observe=first_true,
                actions=tuple(calls),
                policy=dict(enumerate(calls)),
            )
        )
    root = Module("Root", actions=(Concurrent(*selectors, scheme=Scheme.CONTINUE),))
    return Hierarchy(root, sensors=grid.conds())


class Board:
    """What py_trees behaviours read and write: this tick's sensors and command."""

    __slots__ = ("command", "scratch", "sensors")

    def __init__(self) -> None:
        self.sensors: Sensors = {}
        self.command: Command = {}
        self.scratch: dict[str, Any] = {}


class Flag(Behaviour):
    """Condition: SUCCESS when the sensor flag is true, FAILURE otherwise."""

    def __init__(self, name: str, board: Board, key: str) -> None:
        super().__init__(name)
        self.board = board
        self.key = key

    def update(self) -> Status:
        return Status.SUCCESS if self.board.sensors[self.key] else Status.FAILURE


class Hold(Behaviour):
    """Action: writes a constant to one effector and keeps RUNNING forever."""

    def __init__(self, name: str, board: Board, effector: str, value: Any) -> None:
        super().__init__(name)
        self.board = board
        self.effector = effector
        self.value = value

    def update(self) -> Status:
        self.board.command[self.effector] = self.value
        return Status.RUNNING


def grid_py_trees(grid: Grid, board: Board) -> Behaviour:
    selectors = []
    for i in range(grid.selectors):
        seqs = [
            Sequence(
                f"Seq{i}_{j}",
                memory=False,
                children=[
                    Flag(grid.cond(i, j), board, grid.cond(i, j)),
                    Hold(grid.eff(i, j), board, grid.eff(i, j), 1),
                ],
            )
            for j in range(grid.sequences)
        ]
        selectors.append(Selector(f"Sel{i}", memory=False, children=seqs))
    return Parallel(
        "Root", policy=ParallelPolicy.SuccessOnAll(synchronise=False), children=selectors
    )


def grid_plain(grid: Grid) -> Tick:
    table = tuple(
        tuple((grid.cond(i, j), grid.eff(i, j)) for j in range(grid.sequences))
        for i in range(grid.selectors)
    )

    def control(sensors: Sensors) -> Command:
        command: Command = {}
        for options in table:
            for cond, effector in options:
                if sensors[cond]:
                    command[effector] = 1
                    break
        return command

    return control


# --------------------------------------------------------------------------- shape (c)
class InRoom(Behaviour):
    """Condition: SUCCESS when the (x, y) cell lies in the given room (x block, y block)."""

    def __init__(self, name: str, board: Board, room: tuple[int, int]) -> None:
        super().__init__(name)
        self.board = board
        self.room = room

    def update(self) -> Status:
        s = self.board.sensors
        return Status.SUCCESS if (s["x"] // ROOM, s["y"] // ROOM) == self.room else Status.FAILURE


class MoveAxis(Behaviour):
    """Action: steps one coordinate toward a goal, RUNNING; SUCCESS (no command) at the goal.

    The goal's exit action and the ALL scheme's waiting are not modelled: the timed cell and
    the cross-checked cells all have both coordinates away from their goals.
    """

    def __init__(
        self, name: str, board: Board, sensor: str, goal: int, lower: Primitive, higher: Primitive
    ) -> None:
        super().__init__(name)
        self.board = board
        self.sensor = sensor
        self.goal = goal
        self.effector = lower.effector
        self.lower = lower.value
        self.higher = higher.value

    def update(self) -> Status:
        position = self.board.sensors[self.sensor]
        if position < self.goal:
            self.board.command[self.effector] = self.higher
            return Status.RUNNING
        if position > self.goal:
            self.board.command[self.effector] = self.lower
            return Status.RUNNING
        return Status.SUCCESS


def fourroom_py_trees(board: Board) -> Behaviour:
    rooms = []
    for room, name in ROOMS.items():
        (gx, _), (gy, _) = ROUTE[name]
        move = Parallel(
            f"move-{name}",
            policy=ParallelPolicy.SuccessOnAll(synchronise=False),
            children=[
                MoveAxis(f"X-{name}", board, "x", gx, LEFT, RIGHT),
                MoveAxis(f"Y-{name}", board, "y", gy, DOWN, UP),
            ],
        )
        rooms.append(
            Sequence(name, memory=False, children=[InRoom(f"in-{name}", board, room), move])
        )
    return Selector("House", memory=False, children=rooms)


def fourroom_plain() -> Tick:
    goals = {room: (ROUTE[name][0][0], ROUTE[name][1][0]) for room, name in ROOMS.items()}
    left, right, down, up = LEFT.value, RIGHT.value, DOWN.value, UP.value

    def control(sensors: Sensors) -> Command:
        x = sensors["x"]
        y = sensors["y"]
        gx, gy = goals[x // ROOM, y // ROOM]
        command: Command = {}
        if x < gx:
            command["x"] = right
        elif x > gx:
            command["x"] = left
        if y < gy:
            command["y"] = up
        elif y > gy:
            command["y"] = down
        return command

    return control


def moving_cells() -> list[Sensors]:
    """Cells where neither coordinate is at its room's goal (both axes are moving)."""
    cells = []
    for x in range(SIZE):
        for y in range(SIZE):
            (gx, _), (gy, _) = ROUTE[ROOMS[x // ROOM, y // ROOM]]
            if x != gx and y != gy:
                cells.append({"x": x, "y": y})
    return cells


# --------------------------------------------------------------------------- shape (d)
JOINTS = ("HipYaw", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
PLAYING, READY, PENALISED = "playing", "ready", "penalised"
STRIKER, SUPPORTER, GOALIE = "striker", "supporter", "goalie"


def ball_state(distance: float, bearing: float, seen: bool) -> tuple[float, float, bool]:
    return (distance, bearing, seen)


def pose_state(x: float, y: float, theta: float) -> tuple[float, float, float]:
    return (x, y, theta)


def head_state(ball: tuple[float, float, bool], now: float) -> tuple[float, float, bool, float]:
    return (ball[0], ball[1], ball[2], now)


def head_pitch(s: tuple[float, float, bool, float]) -> float:
    return 0.5 if s[0] < 0.5 else 0.2


def head_yaw(s: tuple[float, float, bool, float]) -> float:
    return s[1]


def scan_yaw(s: tuple[float, float, bool, float]) -> float:
    return math.sin(s[3])


def role_for(ball: tuple[float, float, bool], pose: tuple[float, float, float]) -> str:
    """The role a robot plays: goalie in its own box, striker near the ball, else support."""
    if pose[0] < -3.5:
        return GOALIE
    return STRIKER if ball[0] < 2.5 else SUPPORTER


def can_kick(ball: tuple[float, float, bool]) -> bool:
    return ball[0] < 0.25 and abs(ball[1]) < 0.3


def kick_foot(ball: tuple[float, float, bool]) -> float:
    return 1.0 if ball[1] >= 0.0 else -1.0


def approach_forward(ball: tuple[float, float, bool]) -> float:
    return min(0.06, ball[0] / 4)


def approach_turn(ball: tuple[float, float, bool]) -> float:
    return ball[1] / 2


def support_forward(s: tuple[Any, ...]) -> float:
    return min(0.04, max(0.0, s[0][0] - 2.0) / 8)


def support_turn(s: tuple[Any, ...]) -> float:
    return s[0][1] / 3


def guard_turn(s: tuple[Any, ...]) -> float:
    return s[0][1] / 4


def gait(forward: float, left: float, turn: float, phase: float) -> tuple[float, ...]:
    """The walk's state: step sizes and the phase's sine and cosine."""
    return (forward, left, turn, math.sin(phase), math.cos(phase))


def leg_angles(side: float, g: tuple[float, ...]) -> tuple[float, ...]:
    """Six joint angles of one leg from the gait (a stand-in for inverse kinematics)."""
    forward, left, turn, sin_p, cos_p = g
    swing = side * sin_p
    return (
        side * turn * cos_p,
        left * swing + 0.01 * side,
        -0.4 - forward * swing,
        0.8 + 0.5 * forward * abs(swing),
        -0.4 + forward * swing,
        -left * swing,
    )


def kick_angles(foot: float) -> tuple[float, ...]:
    return tuple(foot * k for k in (0.0, 0.05, -0.9, 1.2, -0.3, 0.0))


STAND = (0.0, 0.0, -0.4, 0.8, -0.4, 0.0)


def motor(index: int) -> Callable[[tuple[float, ...]], float]:
    def value(s: tuple[float, ...]) -> float:
        return s[index]

    value.__name__ = f"q{index}"
    return value


def leg_module(name: str, inputs: tuple[str, ...], observe: Callable[..., Any]) -> Module:
    """A leg: six joint primitives whose values are its state (scoped per leg: L., R.)."""
    return Module(
        name,
        inputs=inputs,
        observe=observe,
        actions=(Concurrent(*(Primitive(j, motor(i)) for i, j in enumerate(JOINTS))),),
    )


def soccer_hierarchy() -> Hierarchy:
    """A soccer player's behaviour: head ⊗ body ⊗ arms; the body picks by game state and
    role, walks with parameters set by state (`@args`), and the walk drives 2 × 6 joints."""
    ball = Module("Ball", inputs=("ball_distance", "ball_bearing", "ball_seen"), observe=ball_state)
    pose = Module("Pose", inputs=("x", "y", "theta"), observe=pose_state)
    game = Module("Game", inputs=("game_state",))
    track = Concurrent(Primitive("head.yaw", head_yaw), Primitive("head.pitch", head_pitch))
    scan = Concurrent(Primitive("head.yaw", scan_yaw), Primitive("head.pitch", 0.3))
    head = Module(
        "Head",
        inputs=(ball, "time"),
        observe=head_state,
        actions=(track, scan),
        policy=lambda s: track if s[2] else scan,
    )
    arms = Module(
        "Arms", actions=(Concurrent(Primitive("LShoulder", 1.5), Primitive("RShoulder", 1.5)),)
    )
    leg = leg_module("Leg", ("@side", "@gait"), leg_angles)
    walk = Module(
        "Walk",
        inputs=("@forward", "@left", "@turn", "phase"),
        observe=gait,
        actions=(
            Concurrent(
                Invoke(leg, instance="LeftLeg", scope="L", side=1.0, gait=lambda s: s),
                Invoke(leg, instance="RightLeg", scope="R", side=-1.0, gait=lambda s: s),
            ),
        ),
    )
    kick_leg = leg_module("KickLeg", ("@foot",), kick_angles)
    stand_leg = leg_module("StandLeg", (), lambda: STAND)
    kick = Module(
        "Kick",
        inputs=("@foot",),
        actions=(
            Concurrent(
                Invoke(kick_leg, instance="LeftLeg", scope="L", foot=lambda f: f),
                Invoke(stand_leg, instance="RightLeg", scope="R"),
            ),
        ),
    )
    approach = Module(
        "Approach",
        inputs=(ball,),
        actions=(Invoke(walk, forward=approach_forward, left=0.0, turn=approach_turn),),
    )
    kick_it = Invoke(kick, foot=kick_foot)
    go_approach = Invoke(approach)
    striker = Module(
        "Striker",
        inputs=(ball,),
        actions=(go_approach, kick_it),
        policy=lambda b: kick_it if can_kick(b) else go_approach,
    )
    supporter = Module(
        "Supporter",
        inputs=(ball, pose),
        actions=(Invoke(walk, forward=support_forward, left=0.0, turn=support_turn),),
    )
    goalie = Module(
        "Goalie",
        inputs=(ball, pose),
        actions=(Invoke(walk, forward=0.0, left=0.0, turn=guard_turn),),
    )
    roles = {STRIKER: Invoke(striker), SUPPORTER: Invoke(supporter), GOALIE: Invoke(goalie)}
    play = Module(
        "Play",
        inputs=(ball, pose),
        observe=role_for,
        actions=tuple(roles.values()),
        policy=roles,
    )
    ready = Module(
        "Ready",
        inputs=(ball, pose),
        actions=(Invoke(walk, forward=0.02, left=0.0, turn=guard_turn),),
    )
    stand = Module(
        "Stand",
        actions=(
            Concurrent(
                Invoke(stand_leg, instance="LeftLeg", scope="L"),
                Invoke(stand_leg, instance="RightLeg", scope="R"),
            ),
        ),
    )
    states = {PLAYING: Invoke(play), READY: Invoke(ready), PENALISED: Invoke(stand)}
    body = Module("Body", inputs=(game,), actions=tuple(states.values()), policy=states)
    root = Module("Player", actions=(Concurrent(head, body, arms, scheme=Scheme.CONTINUE),))
    return Hierarchy(
        root,
        sensors=[
            "ball_distance",
            "ball_bearing",
            "ball_seen",
            "x",
            "y",
            "theta",
            "game_state",
            "time",
            "phase",
        ],
    )


def soccer_feed(ticks: int = 240) -> list[Sensors]:
    """A striker walking onto the ball and kicking it, then a phase as supporter and a
    moment penalised: the sensors change every tick, the path now and then."""
    feed = []
    for t in range(ticks):
        distance = max(0.1, 3.0 - 0.015 * t)
        feed.append(
            {
                "ball_distance": distance,
                "ball_bearing": 0.2 * math.sin(t / 7),
                "ball_seen": t % 30 < 26,
                "x": -1.0 + 0.01 * t,
                "y": 0.3,
                "theta": 0.1,
                "game_state": PENALISED if 200 <= t < 210 else PLAYING,
                "time": t * 0.01,
                "phase": t * 0.25,
            }
        )
    return feed


class Check(Behaviour):
    """Condition on the sensors: SUCCESS when `test(sensors)` holds."""

    def __init__(self, name: str, board: Board, test: Callable[[Sensors], bool]) -> None:
        super().__init__(name)
        self.board = board
        self.test = test

    def update(self) -> Status:
        return Status.SUCCESS if self.test(self.board.sensors) else Status.FAILURE


class Compute(Behaviour):
    """Stores `fn(board)` under `key` in the board's scratch space; SUCCESS."""

    def __init__(self, name: str, board: Board, key: str, fn: Callable[[Board], Any]) -> None:
        super().__init__(name)
        self.board = board
        self.key = key
        self.fn = fn

    def update(self) -> Status:
        self.board.scratch[self.key] = self.fn(self.board)
        return Status.SUCCESS


class Motor(Behaviour):
    """Writes `fn(board)` to one effector and keeps RUNNING."""

    def __init__(self, name: str, board: Board, effector: str, fn: Callable[[Board], Any]) -> None:
        super().__init__(name)
        self.board = board
        self.effector = effector
        self.fn = fn

    def update(self) -> Status:
        self.board.command[self.effector] = self.fn(self.board)
        return Status.RUNNING


def sensed_ball(s: Sensors) -> tuple[float, float, bool]:
    return ball_state(s["ball_distance"], s["ball_bearing"], s["ball_seen"])


def sensed_pose(s: Sensors) -> tuple[float, float, float]:
    return pose_state(s["x"], s["y"], s["theta"])


def together(name: str, children: list[Behaviour]) -> Parallel:
    return Parallel(name, policy=ParallelPolicy.SuccessOnAll(synchronise=False), children=children)


def pt_leg(
    board: Board, name: str, prefix: str, angles: Callable[[Board], tuple[float, ...]]
) -> Behaviour:
    """Joint angles computed once, then six motors writing them."""
    key = name + ".angles"
    motors = [
        Motor(f"{name}.{j}", board, prefix + j, lambda b, key=key, i=i: b.scratch[key][i])
        for i, j in enumerate(JOINTS)
    ]
    return Sequence(
        name,
        memory=False,
        children=[Compute(key, board, key, angles), together(name + "⊗", motors)],
    )


def pt_walk(
    board: Board, name: str, params: Callable[[Sensors], tuple[float, float, float]]
) -> Behaviour:
    key = name + ".gait"

    def walk_gait(b: Board) -> tuple[float, ...]:
        forward, left, turn = params(b.sensors)
        return gait(forward, left, turn, b.sensors["phase"])

    legs = together(
        name + "⊗",
        [
            pt_leg(board, name + ".L", "L.", lambda b: leg_angles(1.0, b.scratch[key])),
            pt_leg(board, name + ".R", "R.", lambda b: leg_angles(-1.0, b.scratch[key])),
        ],
    )
    return Sequence(name, memory=False, children=[Compute(key, board, key, walk_gait), legs])


def soccer_py_trees(board: Board) -> Behaviour:
    def ball_pose(s: Sensors) -> tuple[Any, ...]:
        return (sensed_ball(s), sensed_pose(s))

    def head(b: Board) -> tuple[float, float, bool, float]:
        return head_state(sensed_ball(b.sensors), b.sensors["time"])

    track = together(
        "track",
        [
            Motor("yaw", board, "head.yaw", lambda b: head_yaw(head(b))),
            Motor("pitch", board, "head.pitch", lambda b: head_pitch(head(b))),
        ],
    )
    scan = together(
        "scan",
        [
            Motor("scan.yaw", board, "head.yaw", lambda b: scan_yaw(head(b))),
            Motor("scan.pitch", board, "head.pitch", lambda b: 0.3),
        ],
    )
    head_tree = Selector(
        "Head",
        memory=False,
        children=[
            Sequence(
                "seen?",
                memory=False,
                children=[Check("seen", board, lambda s: s["ball_seen"]), track],
            ),
            scan,
        ],
    )
    stand = [
        Motor(f"stand.{p}{j}", board, p + j, lambda b, i=i: STAND[i])
        for p in ("L.", "R.")
        for i, j in enumerate(JOINTS)
    ]
    kick = together(
        "Kick",
        [
            pt_leg(board, "Kick.L", "L.", lambda b: kick_angles(kick_foot(sensed_ball(b.sensors)))),
            together(
                "Kick.R",
                [
                    Motor(f"kick.R.{j}", board, "R." + j, lambda b, i=i: STAND[i])
                    for i, j in enumerate(JOINTS)
                ],
            ),
        ],
    )
    approach = pt_walk(
        board,
        "Approach",
        lambda s: (approach_forward(sensed_ball(s)), 0.0, approach_turn(sensed_ball(s))),
    )
    striker = Selector(
        "Striker",
        memory=False,
        children=[
            Sequence(
                "kick?",
                memory=False,
                children=[Check("can kick", board, lambda s: can_kick(sensed_ball(s))), kick],
            ),
            approach,
        ],
    )
    goalie = pt_walk(board, "Goalie", lambda s: (0.0, 0.0, guard_turn(ball_pose(s))))
    supporter = pt_walk(
        board,
        "Supporter",
        lambda s: (support_forward(ball_pose(s)), 0.0, support_turn(ball_pose(s))),
    )
    play = Selector(
        "Play",
        memory=False,
        children=[
            Sequence(
                "goalie?",
                memory=False,
                children=[
                    Check(
                        "goalie",
                        board,
                        lambda s: role_for(sensed_ball(s), sensed_pose(s)) == GOALIE,
                    ),
                    goalie,
                ],
            ),
            Sequence(
                "striker?",
                memory=False,
                children=[
                    Check(
                        "striker",
                        board,
                        lambda s: role_for(sensed_ball(s), sensed_pose(s)) == STRIKER,
                    ),
                    striker,
                ],
            ),
            supporter,
        ],
    )
    ready = pt_walk(board, "Ready", lambda s: (0.02, 0.0, guard_turn(ball_pose(s))))
    body = Selector(
        "Body",
        memory=False,
        children=[
            Sequence(
                "playing?",
                memory=False,
                children=[Check("playing", board, lambda s: s["game_state"] == PLAYING), play],
            ),
            Sequence(
                "ready?",
                memory=False,
                children=[Check("ready", board, lambda s: s["game_state"] == READY), ready],
            ),
            together("Stand", stand),
        ],
    )
    arms = together(
        "Arms",
        [
            Motor("LShoulder", board, "LShoulder", lambda b: 1.5),
            Motor("RShoulder", board, "RShoulder", lambda b: 1.5),
        ],
    )
    return together("Player", [head_tree, body, arms])


LEFT_KEYS = tuple("L." + j for j in JOINTS)
RIGHT_KEYS = tuple("R." + j for j in JOINTS)


def plain_legs(command: Command, g: tuple[float, ...]) -> None:
    for key, value in zip(LEFT_KEYS, leg_angles(1.0, g), strict=True):
        command[key] = value
    for key, value in zip(RIGHT_KEYS, leg_angles(-1.0, g), strict=True):
        command[key] = value


def soccer_plain() -> Tick:
    def control(s: Sensors) -> Command:
        command: Command = {}
        ball = ball_state(s["ball_distance"], s["ball_bearing"], s["ball_seen"])
        pose = pose_state(s["x"], s["y"], s["theta"])
        hs = head_state(ball, s["time"])
        if hs[2]:
            command["head.yaw"] = head_yaw(hs)
            command["head.pitch"] = head_pitch(hs)
        else:
            command["head.yaw"] = scan_yaw(hs)
            command["head.pitch"] = 0.3
        game = s["game_state"]
        phase = s["phase"]
        if game == PLAYING:
            role = role_for(ball, pose)
            if role == STRIKER:
                if can_kick(ball):
                    for key, value in zip(LEFT_KEYS, kick_angles(kick_foot(ball)), strict=True):
                        command[key] = value
                    for key, value in zip(RIGHT_KEYS, STAND, strict=True):
                        command[key] = value
                else:
                    plain_legs(
                        command, gait(approach_forward(ball), 0.0, approach_turn(ball), phase)
                    )
            elif role == SUPPORTER:
                bp = (ball, pose)
                plain_legs(command, gait(support_forward(bp), 0.0, support_turn(bp), phase))
            else:
                plain_legs(command, gait(0.0, 0.0, guard_turn((ball, pose)), phase))
        elif game == READY:
            plain_legs(command, gait(0.02, 0.0, guard_turn((ball, pose)), phase))
        else:
            for key, value in zip(LEFT_KEYS + RIGHT_KEYS, STAND + STAND, strict=True):
                command[key] = value
        command["LShoulder"] = 1.5
        command["RShoulder"] = 1.5
        return command

    return control


# --------------------------------------------------------------------------- shape (e)
def chain_hierarchy() -> Hierarchy:
    """Nine levels, each invoking the next: game controller → player → role → striker →
    kick → body → walk → legs → two legs of six motor primitives each."""
    leg = leg_module("Leg", ("@side", "@gait"), leg_angles)
    legs = Module(
        "Legs",
        inputs=("@gait",),
        actions=(
            Concurrent(
                Invoke(leg, instance="LeftLeg", scope="L", side=1.0, gait=lambda g: g),
                Invoke(leg, instance="RightLeg", scope="R", side=-1.0, gait=lambda g: g),
            ),
        ),
    )
    walk = Module(
        "Walk",
        inputs=("@forward", "phase"),
        observe=lambda forward, phase: gait(forward, 0.0, 0.0, phase),
        actions=(Invoke(legs, gait=lambda s: s),),
    )
    body = Module("Body", actions=(Invoke(walk, forward=0.05),))
    kick = Module("Kick", inputs=("@power",), actions=(Invoke(body),))
    striker = Module("Striker", actions=(Invoke(kick, power=lambda s: 1.0),))
    role = Module("Role", inputs=("ball_distance",), actions=(Invoke(striker),))
    player = Module("Player", actions=(Invoke(role),))
    gc_ = Module("GameController", inputs=("game_state",), actions=(Invoke(player),))
    return Hierarchy(gc_, sensors=["game_state", "ball_distance", "phase"])


def chain_feed(ticks: int = 240) -> list[Sensors]:
    return [
        {"game_state": PLAYING, "ball_distance": 1.0 + 0.01 * t, "phase": 0.25 * t}
        for t in range(ticks)
    ]


def chain_py_trees(board: Board) -> Behaviour:
    legs = together(
        "Legs",
        [
            pt_leg(board, "LeftLeg", "L.", lambda b: leg_angles(1.0, b.scratch["gait"])),
            pt_leg(board, "RightLeg", "R.", lambda b: leg_angles(-1.0, b.scratch["gait"])),
        ],
    )
    node: Behaviour = Sequence(
        "Walk",
        memory=False,
        children=[
            Compute("gait", board, "gait", lambda b: gait(0.05, 0.0, 0.0, b.sensors["phase"])),
            legs,
        ],
    )
    for name in ("Body", "Kick", "Striker", "Role", "Player", "GameController"):
        node = Sequence(name, memory=False, children=[node])
    return node


def chain_plain() -> Tick:
    def legs(command: Command, g: tuple[float, ...]) -> None:
        plain_legs(command, g)

    def walk(command: Command, s: Sensors, forward: float) -> None:
        legs(command, gait(forward, 0.0, 0.0, s["phase"]))

    def body(command: Command, s: Sensors) -> None:
        walk(command, s, 0.05)

    def kick(command: Command, s: Sensors) -> None:
        body(command, s)

    def striker(command: Command, s: Sensors) -> None:
        kick(command, s)

    def role(command: Command, s: Sensors) -> None:
        striker(command, s)

    def player(command: Command, s: Sensors) -> None:
        role(command, s)

    def control(s: Sensors) -> Command:
        command: Command = {}
        player(command, s)
        return command

    return control


# --------------------------------------------------------------------------- contenders
def py_trees_tick(root: Behaviour, board: Board) -> Tick:
    tick_once = root.tick_once

    def tick(sensors: Sensors) -> Command:
        board.sensors = sensors
        command: Command = {}
        board.command = command
        tick_once()
        return command

    return tick


def traced_tick(engine: Engine) -> Tick:
    """A traced tick and its record (`engine.record()`), as a tracing user does."""
    tick, record = engine.tick, engine.record

    def run(sensors: Sensors) -> Command:
        command = tick(sensors)
        record()
        return command

    return run


def py_trees_ticked(root: Behaviour, board: Board, feed: list[Sensors]) -> float:
    """Nodes one tick updates, on average over the feed (py_trees yields each once)."""
    counts = []
    for sensors in feed:
        board.sensors = sensors
        board.command = {}
        counts.append(len({id(node) for node in root.tick()}))
    return statistics.fmean(counts)


def work_done(hierarchy: Hierarchy, feed: list[Sensors]) -> tuple[float, float, float]:
    """Per tick on average over the feed: distinct instance paths in the execution tree
    (primitive parts of a ⊗ included, as `record()` lists them), module instances alone,
    and effectors written."""
    engine = Engine(hierarchy, mode="polling", trace=True)
    nodes, modules, writes = [], [], []
    for sensors in feed:
        command = engine.tick(sensors)
        record = engine.record()
        nodes.append(len({n.path for n in record.nodes}))
        modules.append(len({n.path for n in record.nodes if n.module != PRIMITIVE}))
        writes.append(len(command))
    return statistics.fmean(nodes), statistics.fmean(modules), statistics.fmean(writes)


@dataclass
class Contender:
    name: str
    tick: Tick
    units: float | None = None  # work units (taskhier) or nodes ticked (py_trees)
    unit: str = ""
    samples: list[float] = field(default_factory=list)  # ns per tick, one per batch
    per_batch: int = 0


@dataclass
class Shape:
    key: str
    title: str
    feed: list[Sensors]
    hierarchy: Hierarchy
    contenders: list[Contender]
    info: dict[str, Any]


def make_grid_shape(key: str, grid: Grid) -> Shape:
    h = grid_hierarchy(grid)
    return finish_shape(
        key,
        f"{grid.nodes} nodes: concurrent root › {grid.selectors} selectors › "
        f"{grid.sequences} sequences (condition, running action)",
        h,
        [grid.sensors()],
        lambda board: grid_py_trees(grid, board),
        grid_plain(grid),
        {"nodes": grid.nodes, "selectors": grid.selectors, "sequences": grid.sequences},
    )


def make_fourroom_shape(key: str) -> Shape:
    return finish_shape(
        key,
        f"four-room house (House → X ⊗ Y) at constant cell {FOURROOM_CELL}",
        build_house(),
        [dict(FOURROOM_CELL)],
        fourroom_py_trees,
        fourroom_plain(),
        {"cell": dict(FOURROOM_CELL)},
    )


def make_soccer_shape(key: str) -> Shape:
    return finish_shape(
        key,
        "soccer player: head ⊗ body ⊗ arms, body by game state › role › striker › "
        "approach/kick › walk(@args) › 2 legs × 6 joints; sensors change every tick",
        soccer_hierarchy(),
        soccer_feed(),
        soccer_py_trees,
        soccer_plain(),
        {"feed_ticks": len(soccer_feed())},
    )


def make_chain_shape(key: str) -> Shape:
    return finish_shape(
        key,
        "nine-level chain: game controller › player › role › striker › kick › body › "
        "walk › legs › 2 × 6 motor primitives",
        chain_hierarchy(),
        chain_feed(),
        chain_py_trees,
        chain_plain(),
        {"feed_ticks": len(chain_feed())},
    )


def finish_shape(
    key: str,
    title: str,
    h: Hierarchy,
    feed: list[Sensors],
    build_tree: Callable[[Board], Behaviour],
    plain: Tick,
    info: dict[str, Any],
) -> Shape:
    engine = Engine(h, mode="polling")
    interpreted = Engine(h, mode="polling", compiled=False)
    traced = Engine(h, mode="polling", trace=True)
    board = Board()
    root = build_tree(board)
    nodes, modules, writes = work_done(h, feed)
    counting = Board()
    ticked = py_trees_ticked(build_tree(counting), counting, feed)
    units = modules + writes
    info = {
        **info,
        "taskhier_instances": len(engine.instances),
        "active_modules_per_tick": modules,
        "tree_nodes_per_tick": nodes,
        "primitives_per_tick": writes,
        "work_units_per_tick": units,
        "py_trees_nodes": sum(1 for _ in root.iterate()),
        "py_trees_nodes_ticked_per_tick": ticked,
    }
    contenders = [
        Contender("taskhier", engine.tick, units, "work unit"),
        Contender("taskhier+trace", traced_tick(traced), units, "work unit"),
        Contender("interpreted", interpreted.tick, units, "work unit"),
        Contender("py_trees", py_trees_tick(root, board), ticked, "node ticked"),
        Contender("plain", plain, units, "work unit"),
    ]
    return Shape(key, title, feed, h, contenders, info)


# --------------------------------------------------------------------------- agreement
class Disagreement(RuntimeError):
    pass


def check_agree(label: str, commands: dict[str, Command]) -> Command:
    reference = next(iter(commands.values()))
    if any(c != reference for c in commands.values()) or not reference:
        shown = ", ".join(f"{k}={v}" for k, v in commands.items())
        raise Disagreement(f"{label}: contenders disagree on the command: {shown}")
    return reference


def check_shape(shape: Shape, rounds: int = 2) -> Command:
    """Every contender ticks through the feed (twice for a one-tick feed's steady state);
    the commands must be equal at every tick."""
    feed = shape.feed * (3 if len(shape.feed) == 1 else rounds)
    command: Command = {}
    for number, sensors in enumerate(feed, 1):
        commands = {c.name: c.tick(dict(sensors)) for c in shape.contenders}
        command = check_agree(f"shape ({shape.key}) tick {number}", commands)
    return command


def check_grid_variants(grid: Grid) -> int:
    """Fresh contenders agree whichever sequence's condition is true (first, middle, last)."""
    h = grid_hierarchy(grid)
    done = 0
    for k in sorted({0, grid.true_index, grid.sequences - 1}):
        sensors = grid.sensors(k)
        board = Board()
        ticks = {
            "taskhier": Engine(h).tick,
            "py_trees": py_trees_tick(grid_py_trees(grid, board), board),
            "plain": grid_plain(grid),
        }
        check_agree(f"grid {grid} true={k}", {n: t(sensors) for n, t in ticks.items()})
        done += 1
    return done


def check_fourroom_cells() -> int:
    """Fresh contenders agree on the first command in every cell where both axes move."""
    h = build_house()
    plain = fourroom_plain()
    cells = moving_cells()
    for cell in cells:
        board = Board()
        commands = {
            "taskhier": Engine(h).tick(cell),
            "py_trees": py_trees_tick(fourroom_py_trees(board), board)(cell),
            "plain": plain(cell),
        }
        check_agree(f"four-room cell {cell}", commands)
    return len(cells)


# --------------------------------------------------------------------------- timing
#: The clock batches are timed with: wall time, or with --cpu-time this thread's CPU time
#: (on a shared machine the wall clock also counts the time the neighbours hold the core).
CLOCK = {"wall": time.perf_counter_ns, "cpu": time.thread_time_ns}
clock_ns = CLOCK["wall"]


def run_batch(tick: Tick, feed: list[Sensors]) -> int:
    start = clock_ns()
    for sensors in feed:
        tick(sensors)
    return clock_ns() - start


def batch_feed(feed: list[Sensors], n: int) -> list[Sensors]:
    return list(itertools.islice(itertools.cycle(feed), n))


def warm_up(tick: Tick, feed: list[Sensors], seconds: float) -> float:
    """Tick for about `seconds`; return the estimated ns per tick."""
    n = 16
    spent = 0
    done = 0
    budget = int(seconds * 1e9)
    while spent < budget:
        spent += run_batch(tick, batch_feed(feed, n))
        done += n
        n *= 2
    return spent / done


def measure(shape: Shape, repeats: int, batch_s: float, warm_s: float) -> None:
    feeds = {}
    for c in shape.contenders:
        estimate = warm_up(c.tick, shape.feed, warm_s)
        c.per_batch = max(len(shape.feed), int(batch_s * 1e9 / estimate))
        feeds[c.name] = batch_feed(shape.feed, c.per_batch)
    order = list(shape.contenders)
    for r in range(repeats):
        for c in order[r % len(order) :] + order[: r % len(order)]:
            gc.collect()
            c.samples.append(run_batch(c.tick, feeds[c.name]) / c.per_batch)


def summary(c: Contender) -> dict[str, Any]:
    us = sorted(s / 1000 for s in c.samples)
    q1, _, q3 = statistics.quantiles(us, n=4) if len(us) > 1 else (us[0], us[0], us[0])
    median = statistics.median(us)
    out: dict[str, Any] = {
        "median_us_per_tick": median,
        "min_us_per_tick": us[0],
        "p25_us_per_tick": q1,
        "p75_us_per_tick": q3,
        "batches": len(us),
        "ticks_per_batch": c.per_batch,
    }
    if c.unit == "work unit":
        out["work_units"] = c.units
        out["us_per_work_unit"] = median / c.units if c.units else None
    elif c.unit == "node ticked":
        out["nodes_ticked"] = c.units
        out["us_per_node_ticked"] = median / c.units if c.units else None
    return out


# --------------------------------------------------------------------------- many robots
def measure_robots(
    counts: tuple[int, ...], repeats: int, batch_s: float, warm_s: float
) -> dict[str, Any]:
    """Shape (d) for N robots, as rUNSWift runs them: one engine per robot (each robot's
    process has its own), all ticked once per simulator step on the same feed."""
    feed = soccer_feed()
    _, modules, writes = work_done(soccer_hierarchy(), feed)
    units = modules + writes
    runs: dict[str, Contender] = {}
    engines: list[Tick] = []
    for n in counts:
        ticks = [Engine(soccer_hierarchy()).tick for _ in range(n)]
        engines = ticks if len(ticks) > len(engines) else engines
        runs[str(n)] = Contender(f"{n} robots", stepper(ticks), units * n, "work unit")
    if counts:
        # The same number of engines in memory as the largest run, but only ten of them
        # ticked per step: whether the cost grows with the engines that exist or with the
        # memory one step touches (every robot's instances, once per step).
        few = engines[:: max(1, len(engines) // 10)][:10]
        name = f"{len(few)} of {len(engines)}"
        runs[name] = Contender(f"{name} robots", stepper(few), units * len(few), "work unit")
    for c in runs.values():
        estimate = warm_up(c.tick, feed, warm_s)
        c.per_batch = max(len(feed), int(batch_s * 1e9 / estimate))
    order = list(runs.values())
    feeds = {c.name: batch_feed(feed, c.per_batch) for c in order}
    for r in range(repeats):
        for c in order[r % len(order) :] + order[: r % len(order)]:
            gc.collect()
            c.samples.append(run_batch(c.tick, feeds[c.name]) / c.per_batch)
    out = {n: summary(c) for n, c in runs.items()}
    per = [out[str(n)]["us_per_work_unit"] for n in counts]
    return {
        "what": "N engines (one per robot, as in rUNSWift), shape (d), ticked in turn",
        "work_units_per_robot_tick": units,
        "robots": out,
        "spread": max(per) / min(per),
    }


def stepper(ticks: list[Tick]) -> Tick:
    """One simulator step: every robot's engine ticked once on the same sensors."""

    def step(sensors: Sensors) -> Command:
        for tick in ticks:
            tick(sensors)
        return {}

    return step


# --------------------------------------------------------------------------- reporting
def machine_info() -> dict[str, Any]:
    info: dict[str, Any] = {
        "python": sys.version.split()[0],
        "implementation": platform.python_implementation(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or None,
        "cpu_count": os.cpu_count(),
        "py_trees": metadata.version("py_trees"),
        "taskhier": taskhier.__version__,
    }
    if hasattr(os, "sched_getaffinity"):
        info["cpus_usable"] = len(os.sched_getaffinity(0))
    repo = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
            timeout=5,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--", "src"],
            capture_output=True,
            text=True,
            check=True,
            timeout=5,
        ).stdout.strip()
        info["git_commit"] = commit
        info["src_dirty"] = bool(dirty)
    except (OSError, subprocess.SubprocessError):
        info["git_commit"] = None
    if hasattr(os, "getloadavg"):
        info["load_average"] = os.getloadavg()
    return info


def ratio(a: float, b: float) -> float | None:
    return a / b if b else None


def shape_result(shape: Shape, command: Command) -> dict[str, Any]:
    results = {c.name: summary(c) for c in shape.contenders}
    med = {name: r["median_us_per_tick"] for name, r in results.items()}
    return {
        "title": shape.title,
        **shape.info,
        "command": command,
        "contenders": results,
        "ratios": {
            "py_trees/taskhier": ratio(med["py_trees"], med["taskhier"]),
            "taskhier/plain": ratio(med["taskhier"], med["plain"]),
            "trace/no_trace": ratio(med["taskhier+trace"], med["taskhier"]),
            "interpreted/compiled": ratio(med["interpreted"], med["taskhier"]),
        },
    }


PLAIN_RATIO = 4.0
PY_TREES_SPEEDUP = 10.0
TRACE_SLOWDOWN = 1.30
ROBOT_SPREAD = 1.30


def targets(
    shapes: dict[str, dict[str, Any]], robots: dict[str, Any] | None
) -> list[dict[str, Any]]:
    out = []

    def add(shape: str, target: str, value: float | None, shown: str, ok: bool) -> None:
        out.append({"shape": shape, "target": target, "value": value, "shown": shown, "pass": ok})

    for key, s in shapes.items():
        r = s["ratios"]["taskhier/plain"]
        add(key, f"taskhier ≤ {PLAIN_RATIO:g}× plain", r, f"{r:.2f}×", r <= PLAIN_RATIO)
    for key, s in shapes.items():
        r = s["ratios"]["py_trees/taskhier"]
        add(
            key,
            f"taskhier ≥ {PY_TREES_SPEEDUP:g}× faster than py_trees",
            r,
            f"{r:.2f}×",
            r >= PY_TREES_SPEEDUP,
        )
    for key, s in shapes.items():
        r = s["ratios"]["trace/no_trace"]
        add(
            key,
            f"tracing + record() ≤ {round((TRACE_SLOWDOWN - 1) * 100)} % slower",
            r,
            f"+{(r - 1) * 100:.1f} %",
            r <= TRACE_SLOWDOWN,
        )
    if robots is not None:
        r = robots["spread"]
        add(
            "d×N",
            f"cost per work unit within {ROBOT_SPREAD:g}× from 1 to "
            f"{max(int(n) for n in robots['robots'] if n.isdigit())} robots",
            r,
            f"{r:.2f}×",
            r <= ROBOT_SPREAD,
        )
    return out


def print_table(report: dict[str, Any]) -> None:
    m = report["machine"]
    st = report["settings"]
    print(
        f"taskhier {m['taskhier']} vs py_trees {m['py_trees']} — {m['implementation']} "
        f"{m['python']}, {m['platform']}, {m['cpu_count']} CPUs"
        + (f", git {m['git_commit']}{' (src dirty)' if m.get('src_dirty') else ''}")
        + (f", load {m['load_average'][0]:.2f}" if "load_average" in m else "")
    )
    print(
        f"{st['repeats']} interleaved batches per contender of ~{st['batch_ms']:g} ms "
        f"after ~{st['warmup_ms']:g} ms warm-up; GC on; median of batches"
        + (" [quick]" if st["quick"] else "")
    )
    print(f"checks: {', '.join(report['checks'])}")
    for key, s in report["shapes"].items():
        print()
        print(f"({key}) {s['title']}")
        print(
            f"    taskhier: {s['taskhier_instances']} instances; per tick "
            f"{s['active_modules_per_tick']:.1f} active modules + "
            f"{s['primitives_per_tick']:.1f} primitives = {s['work_units_per_tick']:.1f} "
            f"work units; py_trees: {s['py_trees_nodes']} nodes, "
            f"{s['py_trees_nodes_ticked_per_tick']:.1f} ticked per tick"
        )
        print(f"    {'contender':<16}{'µs/tick':>10}{'p25':>9}{'p75':>9}{'min':>9}   per unit")
        for name, r in s["contenders"].items():
            if "us_per_work_unit" in r:
                unit = f"{r['us_per_work_unit']:.3f} µs / work unit"
            elif "us_per_node_ticked" in r:
                unit = f"{r['us_per_node_ticked']:.3f} µs / node ticked"
            else:
                unit = "—"
            print(
                f"    {name:<16}{r['median_us_per_tick']:>10.2f}{r['p25_us_per_tick']:>9.2f}"
                f"{r['p75_us_per_tick']:>9.2f}{r['min_us_per_tick']:>9.2f}   {unit}"
            )
        ra = s["ratios"]
        print(
            f"    ratios: py_trees/taskhier {ra['py_trees/taskhier']:.2f}×   "
            f"taskhier/plain {ra['taskhier/plain']:.2f}×   "
            f"trace+record/no-trace {ra['trace/no_trace']:.3f}   "
            f"interpreted/compiled {ra['interpreted/compiled']:.2f}×"
        )
    robots = report.get("robots")
    if robots:
        print()
        print(f"(d×N) {robots['what']}")
        for n, r in robots["robots"].items():
            print(
                f"    {n:>9} robots {r['median_us_per_tick']:>10.1f} µs/step   "
                f"{r['us_per_work_unit']:.3f} µs / work unit"
            )
        print(f"    spread of µs per work unit: {robots['spread']:.2f}×")
    print()
    print("targets (reported, not enforced)")
    for t in report["targets"]:
        verdict = "PASS" if t["pass"] else "FAIL"
        print(f"    {verdict}  ({t['shape']}) {t['target']}: {t['shown']}")


def run(shapes: Iterable[Shape], repeats: int, batch_s: float, warm_s: float) -> dict[str, Any]:
    results = {}
    for shape in shapes:
        command = check_shape(shape)
        measure(shape, repeats, batch_s, warm_s)
        results[shape.key] = shape_result(shape, command)
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quick", action="store_true", help="fast smoke run (fewer repeats)")
    parser.add_argument(
        "--cpu-time",
        action="store_true",
        help="time batches by this thread's CPU time, not the wall clock (a loaded machine)",
    )
    parser.add_argument("--repeats", type=int, help="batches per contender (default 25; quick 5)")
    parser.add_argument("--shapes", default="abcde", help="which shapes to time (default abcde)")
    parser.add_argument(
        "--robots",
        default="1,10,100,600",
        help="robot counts for the many-robots run of shape (d); empty to skip",
    )
    args = parser.parse_args(argv)

    global clock_ns
    clock_ns = CLOCK["cpu" if args.cpu_time else "wall"]
    repeats = args.repeats or (5 if args.quick else 25)
    batch_s = 0.01 if args.quick else 0.1
    warm_s = 0.02 if args.quick else 0.2

    checks = [
        f"grid variants agree ({sum(check_grid_variants(g) for g in (Grid(3, 3), Grid(5, 6)))})",
        f"four-room moving cells agree ({check_fourroom_cells()})",
        "soccer and chain feeds agree tick by tick (each contender, two passes)",
    ]
    makers = {
        "a": lambda: make_grid_shape("a", Grid(3, 3)),
        "b": lambda: make_grid_shape("b", Grid(5, 6)),
        "c": lambda: make_fourroom_shape("c"),
        "d": lambda: make_soccer_shape("d"),
        "e": lambda: make_chain_shape("e"),
    }
    results = run([makers[k]() for k in args.shapes], repeats, batch_s, warm_s)
    counts = tuple(int(n) for n in args.robots.split(",") if n.strip())
    robots = measure_robots(counts, repeats, batch_s, warm_s) if counts else None
    report = {
        "machine": machine_info(),
        "settings": {
            "quick": args.quick,
            "repeats": repeats,
            "batch_ms": batch_s * 1000,
            "warmup_ms": warm_s * 1000,
            "gc": "enabled, collected between batches",
            "clock": "thread CPU time" if args.cpu_time else "wall (perf_counter)",
            "py_trees_tick": "root.tick_once() (no BehaviourTree wrapper)",
            "engine_mode": "polling",
        },
        "checks": checks,
        "shapes": results,
        "robots": robots,
    }
    report["targets"] = targets(results, robots)
    if args.json:
        print(json.dumps(report, indent=2, ensure_ascii=False))
    else:
        print_table(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
