"""Figures (a) and (d) of the rUNSWift issue: the rUNSWift 2010 team against the simple team.

Plays one match per seed: rUNSWift (team A, one task-hierarchy per robot, polling) against
the simple team (team B, one hierarchy per robot). Reports (a) goals for and against per
match (mean with a 95 % bootstrap interval, wins / draws / losses) and falls per team; (d)
from the same matches, the controller cost per robot per 10 ms tick: each call of a
`RunswiftRobot.act` is timed with `perf_counter_ns`, and each `act` of the simple team is
timed the same way, side by side in the same processes (both include the robots' layers
around the engine: GameController receiver, fall detector, filters, walk, team messages).
The rUNSWift robots' `engine.tick` is also timed alone, which leaves those layers out.
Median and 99th percentile over all ticks of all matches, and the median over seeds of the
match's real-time factor in one process.

The seeds run in `--workers` processes; each seed is independent and deterministic. The
other runswift_* benchmarks import the shared helpers (arguments, worker pool with progress
bar, bootstrap intervals, header) from this file.

Usage: python benchmarks/runswift_matches.py [--seeds 20] [--half-seconds 60] [--halves 2]
       [--workers 2] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Mapping
from typing import Any, Final, TypeVar

import numpy as np

import taskhier
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.sim.interface import Controller, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World
from taskhier.parallel import run_seeds

#: READY and SET are shortened (a referee's 45 s and 5 s) so that the playing time dominates.
READY_SECONDS: Final = 10.0
SET_SECONDS: Final = 2.0
BOOTSTRAP_RESAMPLES: Final = 10_000

Job = TypeVar("Job")
Out = TypeVar("Out")


# --- shared helpers (also used by runswift_disturbances.py and runswift_roles.py) ---------


def add_match_arguments(parser: argparse.ArgumentParser) -> None:
    """The options every runswift_* benchmark takes."""
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--half-seconds", type=float, default=60.0)
    parser.add_argument("--halves", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2, help="seeds at once (--ray: in flight)")
    parser.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="play the seeds on a Ray cluster: local, auto, HOST:PORT or ray://HOST:PORT",
    )
    parser.add_argument("--json", action="store_true", help="one JSON object, no progress bar")


def match_rules(args: argparse.Namespace) -> MatchRules:
    return MatchRules(
        halves=args.halves,
        half_seconds=args.half_seconds,
        ready_seconds=READY_SECONDS,
        set_seconds=SET_SECONDS,
    )


def run_jobs(
    work: Callable[[Job], Out],
    jobs: list[Job],
    workers: int,
    *,
    quiet: bool,
    label: str,
    ray: str | None = None,
) -> list[Out]:
    """`work(job)` for every job in `workers` processes, or on the Ray cluster at `ray`, in
    job order; a progress bar on stderr unless `quiet`."""
    return run_seeds(work, jobs, workers=workers, ray=ray, progress=None if quiet else label)


def mean_ci(values: Iterable[float]) -> dict[str, float | int | None]:
    """Mean with a 95 % percentile-bootstrap interval, and the median (None for no values)."""
    data = np.asarray(list(values), dtype=float)
    if data.size == 0:
        return {"n": 0, "mean": None, "lo": None, "hi": None, "median": None}
    rng = np.random.default_rng(0)
    means = data[rng.integers(0, data.size, (BOOTSTRAP_RESAMPLES, data.size))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    return {
        "n": int(data.size),
        "mean": float(data.mean()),
        "lo": float(lo),
        "hi": float(hi),
        "median": float(np.median(data)),
    }


def fmt_ci(summary: Mapping[str, Any], digits: int = 2) -> str:
    """``mean [lo, hi]``, or a dash when there is nothing."""
    if summary["mean"] is None:
        return "—"
    return f"{summary['mean']:.{digits}f} [{summary['lo']:.{digits}f}, {summary['hi']:.{digits}f}]"


def source_version() -> str:
    """The git commit of the taskhier package measured (the one imported), "+dirty" if its
    files differ from the commit; git is only read."""
    package = os.path.dirname(taskhier.__file__)

    def git(*command: str) -> str:
        env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0"}
        done = subprocess.run(
            ["git", "-C", package, *command], capture_output=True, text=True, env=env
        )
        return done.stdout.strip() if done.returncode == 0 else ""

    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    return commit + ("+dirty" if git("status", "--porcelain", "--", ".") else "")


def run_header(args: argparse.Namespace) -> dict[str, Any]:
    """The exact command, the code's commit, the machine and the match rules."""
    return {
        "command": shlex.join(["python", *sys.argv]),
        "commit": source_version(),
        "taskhier": os.path.dirname(taskhier.__file__),
        "machine": {
            "nproc": len(os.sched_getaffinity(0)),
            "python": platform.python_version(),
            "platform": platform.platform(),
        },
        "rules": {
            "halves": args.halves,
            "half_seconds": args.half_seconds,
            "ready_seconds": READY_SECONDS,
            "set_seconds": SET_SECONDS,
        },
        "seeds": args.seeds,
        "workers": args.workers,
    }


def print_header(title: str, header: Mapping[str, Any]) -> None:
    m, r = header["machine"], header["rules"]
    print(f"# {title}")
    print(f"$ {header['command']}")
    print(
        f"{header['seeds']} seeds, {r['halves']} × {r['half_seconds']:g} s halves (READY "
        f"{r['ready_seconds']:g} s, SET {r['set_seconds']:g} s); nproc {m['nproc']}, "
        f"Python {m['python']}, {header['workers']} worker processes; taskhier from "
        f"{header['taskhier']} at commit {header['commit']}"
    )
    print()


def fall_events(world: World, team: str, was: dict[str, str | None]) -> Iterable[tuple[str, str]]:
    """(robot, "fell" | "stood") for each change of `body.fallen` of `team`'s robots since
    the last call; `was` keeps each robot's last value."""
    for name, robot in world.robots.items():
        if robot.team != team:
            continue
        now, before = robot.body.fallen, was.get(name)
        if (now is None) != (before is None):
            yield name, "fell" if before is None else "stood"
        was[name] = now


# --- figure (a) + (d) ---------------------------------------------------------------------


class TimedRobot:
    """A per-robot controller whose act() calls are timed, in ns."""

    def __init__(self, inner: Controller, samples: list[int]) -> None:
        self.inner = inner
        self.samples = samples

    def act(self, frame: SensorFrame) -> JointCommand:
        started = time.perf_counter_ns()
        command = self.inner.act(frame)
        self.samples.append(time.perf_counter_ns() - started)
        return command


def play_one(job: tuple[int, MatchRules]) -> dict[str, Any]:
    """One match; its result, falls per team, and the two teams' cost samples (ns)."""
    seed, rules = job
    runswift_ns: list[int] = []
    engine_ns: list[int] = []
    simple_ns: list[int] = []
    simple = TEAMS["simple"]

    team = RunswiftTeam(seed=seed)

    def make(number: int, attack: float, player: int) -> Controller:
        robot = team(number, attack, player)
        tick = robot.engine.tick

        def timed_tick(sensors: Mapping[str, Any]) -> dict[str, Any]:
            started = time.perf_counter_ns()
            command = tick(sensors)
            engine_ns.append(time.perf_counter_ns() - started)
            return command

        robot.engine.tick = timed_tick  # type: ignore[method-assign]
        return TimedRobot(robot, runswift_ns)

    def opponent(number: int, attack: float, player: int) -> Controller:
        return TimedRobot(simple(number, attack, player), simple_ns)

    falls = {"A": 0, "B": 0}
    was: dict[str, str | None] = {}
    worlds: list[World] = []

    def on_tick(world: World) -> None:
        if not worlds:
            worlds.append(world)
        for team in falls:
            falls[team] += sum(what == "fell" for _, what in fall_events(world, team, was))

    result = play_match(make, opponent, rules=rules, seed=seed, on_tick=on_tick)
    return {
        "seed": seed,
        "result": result.to_json(),
        "falls": falls,
        "penalties": penalty_reasons(worlds[0].log),
        "runswift_ns": np.asarray(runswift_ns, dtype=np.int64),
        "engine_ns": np.asarray(engine_ns, dtype=np.int64),
        "simple_ns": np.asarray(simple_ns, dtype=np.int64),
    }


def penalty_reasons(log: Iterable[tuple[float, str]]) -> dict[str, dict[str, int]]:
    """The referee's calls per team (A, B) by reason, from the world's log (the reason's
    numbers, such as "10 s", are kept: each rule words its calls one way)."""
    counts: dict[str, dict[str, int]] = {"A": {}, "B": {}}
    for _, entry in log:
        name, sep, reason = entry.partition(" penalised: ")
        if sep and name[:1] in counts:
            kinds = counts[name[:1]]
            kinds[reason] = kinds.get(reason, 0) + 1
    return counts


def penalties_per_match(runs: list[dict[str, Any]], team: str) -> dict[str, float]:
    """Mean calls per match against ``team``, by reason, most frequent first."""
    totals: dict[str, int] = {}
    for run in runs:
        for reason, n in run["penalties"][team].items():
            totals[reason] = totals.get(reason, 0) + n
    ranked = sorted(totals.items(), key=lambda item: -item[1])
    return {reason: n / len(runs) for reason, n in ranked}


def cost_us(samples: list[np.ndarray]) -> dict[str, float]:
    pooled = np.concatenate(samples) / 1e3
    return {
        "median": float(np.median(pooled)),
        "p99": float(np.percentile(pooled, 99)),
        "ticks": int(pooled.size),
    }


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    scores = [(r["result"]["score"]["A"], r["result"]["score"]["B"]) for r in runs]
    return {
        "goals_for": mean_ci(a for a, _ in scores),
        "goals_against": mean_ci(b for _, b in scores),
        "goal_difference": mean_ci(a - b for a, b in scores),
        "wins": sum(a > b for a, b in scores),
        "draws": sum(a == b for a, b in scores),
        "losses": sum(a < b for a, b in scores),
        "falls_runswift": mean_ci(r["falls"]["A"] for r in runs),
        "falls_simple": mean_ci(r["falls"]["B"] for r in runs),
        "penalties_runswift": penalties_per_match(runs, "A"),
        "penalties_simple": penalties_per_match(runs, "B"),
        "runswift_us_per_robot_tick": cost_us([r["runswift_ns"] for r in runs]),
        "runswift_engine_us_per_robot_tick": cost_us([r["engine_ns"] for r in runs]),
        "simple_us_per_robot_tick": cost_us([r["simple_ns"] for r in runs]),
        "median_realtime_factor": statistics.median(r["result"]["realtime_factor"] for r in runs),
        "median_wall_seconds": statistics.median(r["result"]["wall_seconds"] for r in runs),
    }


def print_report(report: Mapping[str, Any]) -> None:
    """The tables of figures (a) and (d) from a report (as printed with --json)."""
    s = report["summary"]
    print_header("rUNSWift 2010 (A) v simple (B)", report["header"])
    print("(a) outcome per match (mean [95 % bootstrap CI])")
    print()
    print("| goals for | goals against | goal difference | W / D / L | falls A | falls B |")
    print("|---|---|---|---|---|---|")
    print(
        f"| {fmt_ci(s['goals_for'])} | {fmt_ci(s['goals_against'])} | "
        f"{fmt_ci(s['goal_difference'])} | "
        f"{s['wins']} / {s['draws']} / {s['losses']} | {fmt_ci(s['falls_runswift'], 1)} | "
        f"{fmt_ci(s['falls_simple'], 1)} |"
    )
    for team, key in (("rUNSWift (A)", "penalties_runswift"), ("simple (B)", "penalties_simple")):
        calls = ", ".join(f"{reason} {n:.2f}" for reason, n in s[key].items()) or "none"
        print(f"referee's calls per match against {team}: {calls}")
    print()
    print("(d) controller cost per robot per 10 ms tick (all ticks of all matches)")
    print()
    print("| controller | median µs | p99 µs | timed act() calls |")
    print("|---|---|---|---|")
    for label, key in (
        ("rUNSWift (one engine per robot)", "runswift_us_per_robot_tick"),
        ("rUNSWift engine.tick alone", "runswift_engine_us_per_robot_tick"),
        ("simple (one engine per robot)", "simple_us_per_robot_tick"),
    ):
        c = s[key]
        print(f"| {label} | {c['median']:.1f} | {c['p99']:.1f} | {c['ticks']} |")
    print()
    print(
        f"real-time factor of a whole match in one process (both teams and the world): "
        f"{s['median_realtime_factor']:.1f}× median over seeds "
        f"({s['median_wall_seconds']:.1f} s wall per match)"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_match_arguments(parser)
    args = parser.parse_args(argv)
    header = run_header(args)
    rules = match_rules(args)
    jobs = [(seed, rules) for seed in range(args.seeds)]
    runs = run_jobs(play_one, jobs, args.workers, quiet=args.json, label="matches", ray=args.ray)
    report = {
        "header": header,
        "summary": summarise(runs),
        "runs": [
            {k: v for k, v in r.items() if k not in ("runswift_ns", "engine_ns", "simple_ns")}
            for r in runs
        ],
    }
    if args.json:
        print(json.dumps(report))
    else:
        print_report(report)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
