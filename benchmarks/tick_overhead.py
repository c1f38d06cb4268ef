"""Cost of one polling tick: taskhier Engine vs py_trees 2.6 vs a hand-written controller.

Three shapes, each built three ways in the same process:

  (a) 31 nodes: a concurrent root over 3 selectors, each over 3 sequences of
      (condition, running action).
  (b) the same shape with 5 selectors of 6 sequences: 1 + 5 + 30 + 60 = 96 nodes.
  (c) the four-room house (`taskhier.domains.fourroom.hierarchy.build_house`), fed a constant
      cell so that the robot "stays" in one room and the concurrent X ⊗ Y action keeps running.

Contenders per shape:

  taskhier        Engine(h, mode="polling"), one `tick(sensors)` per tick
  taskhier+trace  the same with trace=True (the per-tick execution tree is captured; building
                  a TickRecord with `record()` is not part of the timed tick)
  py_trees        the equivalent tree ticked with `root.tick_once()` (no BehaviourTree wrapper)
  plain           a hand-written Python function for the same shape (the floor)

In (a) and (b) exactly one sequence per selector has a true condition (the middle one, so
selectors fail over the ones before it). Conditions read a flag from the sensors dict; actions
run forever and write one effector of a fresh command dict each tick. py_trees behaviours read
the same plain dict (not a py_trees Blackboard), so only tree overhead is compared.

Timing: every contender is warmed up, then batches of N ticks (N sized to a target batch
duration) are timed with `time.perf_counter_ns`, interleaving contenders batch by batch; the
median over batches is reported. The garbage collector stays enabled (as in a control loop) and
is run between batches. Before timing, the contenders must agree on the command they produce.

Usage: python benchmarks/tick_overhead.py [--quick] [--json]
"""

from __future__ import annotations

import argparse
import gc
import json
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

Sensors = dict[str, Any]
Command = dict[str, Any]
Tick = Callable[[Sensors], Command]

FOURROOM_CELL: Sensors = {"x": 9, "y": 0}  # lower-right room: X moves left, Y moves up

PER_MODULE_LIMIT_US = 1.0
PY_TREES_SPEEDUP = 3.0
TRACE_SLOWDOWN = 1.30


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

    __slots__ = ("command", "sensors")

    def __init__(self) -> None:
        self.sensors: Sensors = {}
        self.command: Command = {}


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


def py_trees_ticked(root: Behaviour, board: Board, sensors: Sensors) -> int:
    """How many nodes one tick updates (py_trees yields each ticked node once)."""
    board.sensors = sensors
    board.command = {}
    return len({id(node) for node in root.tick()})


def active_modules(hierarchy: Hierarchy, sensors: Sensors) -> int:
    """Distinct instance paths in the execution tree of one traced polling tick."""
    engine = Engine(hierarchy, mode="polling", trace=True)
    engine.tick(sensors)
    return len({n.path for n in engine.record().nodes})


@dataclass
class Contender:
    name: str
    tick: Tick
    units: int | None = None  # active modules (taskhier) or nodes ticked (py_trees)
    unit: str = ""
    samples: list[float] = field(default_factory=list)  # ns per tick, one per batch
    per_batch: int = 0


@dataclass
class Shape:
    key: str
    title: str
    sensors: Sensors
    hierarchy: Hierarchy
    contenders: list[Contender]
    info: dict[str, Any]
    engines: dict[str, Engine]


def make_grid_shape(key: str, grid: Grid) -> Shape:
    h = grid_hierarchy(grid)
    sensors = grid.sensors()
    return finish_shape(
        key,
        f"{grid.nodes} nodes: concurrent root › {grid.selectors} selectors › "
        f"{grid.sequences} sequences (condition, running action)",
        h,
        sensors,
        lambda board: grid_py_trees(grid, board),
        grid_plain(grid),
        {"nodes": grid.nodes, "selectors": grid.selectors, "sequences": grid.sequences},
    )


def make_fourroom_shape(key: str) -> Shape:
    h = build_house()
    return finish_shape(
        key,
        f"four-room house (House → X ⊗ Y) at constant cell {FOURROOM_CELL}",
        h,
        dict(FOURROOM_CELL),
        fourroom_py_trees,
        fourroom_plain(),
        {"cell": dict(FOURROOM_CELL)},
    )


def finish_shape(
    key: str,
    title: str,
    h: Hierarchy,
    sensors: Sensors,
    build_tree: Callable[[Board], Behaviour],
    plain: Tick,
    info: dict[str, Any],
) -> Shape:
    engine = Engine(h, mode="polling")
    traced = Engine(h, mode="polling", trace=True)
    board = Board()
    root = build_tree(board)
    active = active_modules(h, sensors)
    ticked = py_trees_ticked(root, board, sensors)
    info = {
        **info,
        "taskhier_instances": len(engine.instances),
        "active_modules_per_tick": active,
        "py_trees_nodes": sum(1 for _ in root.iterate()),
        "py_trees_nodes_ticked_per_tick": ticked,
    }
    contenders = [
        Contender("taskhier", engine.tick, active, "active module"),
        Contender("taskhier+trace", traced.tick, active, "active module"),
        Contender("py_trees", py_trees_tick(root, board), ticked, "node ticked"),
        Contender("plain", plain),
    ]
    return Shape(key, title, sensors, h, contenders, info, {"engine": engine, "trace": traced})


# --------------------------------------------------------------------------- agreement
class Disagreement(RuntimeError):
    pass


def check_agree(label: str, commands: dict[str, Command]) -> Command:
    reference = next(iter(commands.values()))
    if any(c != reference for c in commands.values()) or not reference:
        shown = ", ".join(f"{k}={v}" for k, v in commands.items())
        raise Disagreement(f"{label}: contenders disagree on the command: {shown}")
    return reference


def check_shape(shape: Shape, ticks: int = 3) -> Command:
    """Each contender ticks a few times on the timing sensors; the commands must be equal."""
    commands = {}
    for c in shape.contenders:
        for _ in range(ticks):
            command = c.tick(dict(shape.sensors))
        commands[c.name] = command
    return check_agree(f"shape ({shape.key})", commands)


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
def run_batch(tick: Tick, sensors: Sensors, n: int) -> int:
    loop = range(n)
    start = time.perf_counter_ns()
    for _ in loop:
        tick(sensors)
    return time.perf_counter_ns() - start


def warm_up(tick: Tick, sensors: Sensors, seconds: float) -> float:
    """Tick for about `seconds`; return the estimated ns per tick."""
    n = 16
    spent = 0
    done = 0
    budget = int(seconds * 1e9)
    while spent < budget:
        spent += run_batch(tick, sensors, n)
        done += n
        n *= 2
    return spent / done


def measure(shape: Shape, repeats: int, batch_s: float, warm_s: float) -> None:
    for c in shape.contenders:
        estimate = warm_up(c.tick, shape.sensors, warm_s)
        c.per_batch = max(1, int(batch_s * 1e9 / estimate))
    order = list(shape.contenders)
    for r in range(repeats):
        for c in order[r % len(order) :] + order[: r % len(order)]:
            gc.collect()
            c.samples.append(run_batch(c.tick, shape.sensors, c.per_batch) / c.per_batch)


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
    if c.unit == "active module":
        out["active_modules"] = c.units
        out["us_per_active_module"] = median / c.units if c.units else None
    elif c.unit == "node ticked":
        out["nodes_ticked"] = c.units
        out["us_per_node_ticked"] = median / c.units if c.units else None
    return out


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
    return info


def ratio(a: float, b: float) -> float | None:
    return a / b if b else None


def shape_result(shape: Shape, command: Command) -> dict[str, Any]:
    results = {c.name: summary(c) for c in shape.contenders}
    med = {name: r["median_us_per_tick"] for name, r in results.items()}
    steady = len({n.path for n in shape.engines["trace"].record().nodes})
    return {
        "title": shape.title,
        **shape.info,
        "active_modules_steady_state": steady,
        "command": command,
        "contenders": results,
        "ratios": {
            "py_trees/taskhier": ratio(med["py_trees"], med["taskhier"]),
            "taskhier/plain": ratio(med["taskhier"], med["plain"]),
            "trace/no_trace": ratio(med["taskhier+trace"], med["taskhier"]),
        },
    }


def targets(shapes: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for key, s in shapes.items():
        per = s["contenders"]["taskhier"]["us_per_active_module"]
        out.append(
            {
                "shape": key,
                "target": f"taskhier ≤ {PER_MODULE_LIMIT_US:g} µs per active module per tick",
                "value": per,
                "shown": f"{per:.3f} µs",
                "pass": per is not None and per <= PER_MODULE_LIMIT_US,
            }
        )
    for key in ("a", "b"):
        if key not in shapes:
            continue
        r = shapes[key]["ratios"]["py_trees/taskhier"]
        out.append(
            {
                "shape": key,
                "target": f"taskhier ≥ {PY_TREES_SPEEDUP:g}× faster than py_trees",
                "value": r,
                "shown": f"{r:.2f}×",
                "pass": r is not None and r >= PY_TREES_SPEEDUP,
            }
        )
    for key, s in shapes.items():
        r = s["ratios"]["trace/no_trace"]
        out.append(
            {
                "shape": key,
                "target": f"tracing ≤ {round((TRACE_SLOWDOWN - 1) * 100)} % slower",
                "value": r,
                "shown": f"+{(r - 1) * 100:.1f} %",
                "pass": r is not None and r <= TRACE_SLOWDOWN,
            }
        )
    return out


def print_table(report: dict[str, Any]) -> None:
    m = report["machine"]
    st = report["settings"]
    print(
        f"taskhier {m['taskhier']} vs py_trees {m['py_trees']} — {m['implementation']} "
        f"{m['python']}, {m['platform']}, {m['cpu_count']} CPUs"
        + (f", git {m['git_commit']}{' (src dirty)' if m.get('src_dirty') else ''}")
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
            f"    taskhier: {s['taskhier_instances']} instances, "
            f"{s['active_modules_per_tick']} active modules per tick; "
            f"py_trees: {s['py_trees_nodes']} nodes, "
            f"{s['py_trees_nodes_ticked_per_tick']} ticked per tick; "
            f"command: {s['command']}"
        )
        if s["active_modules_steady_state"] != s["active_modules_per_tick"]:
            print(
                f"    note: steady-state traced tick had {s['active_modules_steady_state']} "
                "active modules"
            )
        print(f"    {'contender':<16}{'µs/tick':>10}{'p25':>9}{'p75':>9}{'min':>9}   per unit")
        for name, r in s["contenders"].items():
            if "us_per_active_module" in r:
                unit = f"{r['us_per_active_module']:.3f} µs / active module"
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
            f"trace/no-trace {ra['trace/no_trace']:.3f}"
        )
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
    parser.add_argument("--repeats", type=int, help="batches per contender (default 25; quick 5)")
    args = parser.parse_args(argv)

    repeats = args.repeats or (5 if args.quick else 25)
    batch_s = 0.01 if args.quick else 0.1
    warm_s = 0.02 if args.quick else 0.2

    checks = [
        f"grid variants agree ({sum(check_grid_variants(g) for g in (Grid(3, 3), Grid(5, 6)))})",
        f"four-room moving cells agree ({check_fourroom_cells()})",
    ]
    shapes = [
        make_grid_shape("a", Grid(3, 3)),
        make_grid_shape("b", Grid(5, 6)),
        make_fourroom_shape("c"),
    ]
    results = run(shapes, repeats, batch_s, warm_s)
    report = {
        "machine": machine_info(),
        "settings": {
            "quick": args.quick,
            "repeats": repeats,
            "batch_ms": batch_s * 1000,
            "warmup_ms": warm_s * 1000,
            "gc": "enabled, collected between batches",
            "py_trees_tick": "root.tick_once() (no BehaviourTree wrapper)",
            "engine_mode": "polling",
        },
        "checks": checks,
        "shapes": results,
    }
    report["targets"] = targets(results)
    if args.json:
        print(json.dumps(report, indent=2, ensure_ascii=False))
    else:
        print_table(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
