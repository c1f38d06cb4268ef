"""Soccer throughput: simulated seconds per wall second for a match in one process.

Plays full matches of each pairing (standing teams as the floor of the world alone, simple
team against simple team, and the nine-level rUNSWift team against itself), interleaved
seed by seed so that a busy machine slows every pairing alike, and reports per pairing the
real-time factor (also per CPU second of the process, which a machine busy with other work
disturbs less than the wall clock), its ratio to simple v simple (the median of the per-seed
ratios), and the cost per robot per 10 ms tick split into the world's step (one step moves
all robots, so its time is shared out over them) and the robot's controller; and what
happened (score, falls, get-ups, penalties). With `--processes` it also plays simple v
simple with one process per robot and the GameController in its own process broadcasting UDP
(lockstep, pyzmq), checks that its match log equals the in-process one and counts the
packets that crossed UDP.

Usage: python benchmarks/soccer_realtime.py [--half-seconds 600] [--seeds 1]
       [--pairings stand,simple,runswift] [--mode polling|hierarchical] [--processes]
       [--world realistic|benign] [--json]
"""

from __future__ import annotations

import argparse
import io
import json
import math
import statistics
import time
from collections.abc import Callable, Mapping
from typing import Any

from taskhier.domains.soccer.comms import DeliveryModel, LockstepPort
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import Talker, play_match, run_match, standing_team
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.runtime.processes import play_match_processes
from taskhier.domains.soccer.sim.interface import Controller, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World
from taskhier.domains.soccer.teams.simple import simple_team

Factory = Callable[[int, float, int], Controller]
#: The pairings by option name (the team both sides field) and their labels.
PAIRINGS = {
    "stand": "stand v stand",
    "simple": "simple v simple",
    "runswift": "runswift v runswift",
}


class Timed:
    """Wraps a controller and records the time of each act() call."""

    def __init__(self, inner: Controller, samples: list[float]) -> None:
        self.inner = inner
        self.samples = samples

    def act(self, frame: SensorFrame) -> JointCommand:
        started = time.perf_counter()
        command = self.inner.act(frame)
        self.samples.append(time.perf_counter() - started)
        return command


def timed_match(
    factory: Factory, rules: MatchRules, seed: int, profile: str
) -> tuple[dict[str, Any], list[float], list[float]]:
    """One match of ``factory`` against itself as `play_match` plays it, with each robot's
    act() times and each world step's time."""
    model = DeliveryModel(seed=seed)
    world = World(seed=seed, rules=rules, profile=profile)
    acts: list[float] = []
    steps: list[float] = []
    controllers: dict[str, Controller] = {}
    for label, attack in (("A", 0.0), ("B", math.pi)):
        for robot in world.robots.values():
            if robot.team == label:
                inner = factory(robot.team_number, attack, robot.player)
                if isinstance(inner, Talker):
                    inner.connect(LockstepPort(model))
                controllers[robot.name] = Timed(inner, acts)
    step = world.step

    def timed_step(commands: Mapping[str, JointCommand]) -> dict[str, SensorFrame]:
        started = time.perf_counter()
        frames = step(commands)
        steps.append(time.perf_counter() - started)
        return frames

    world.step = timed_step  # type: ignore[method-assign]

    def decide(_: World, frames: Mapping[str, SensorFrame]) -> dict[str, JointCommand]:
        return {name: controllers[name].act(frame) for name, frame in frames.items()}

    cpu = time.process_time()
    result = run_match(world, decide, comms=model)
    cpu = time.process_time() - cpu
    out = result.to_json()
    out["cpu_seconds"] = round(cpu, 3)
    out["cpu_realtime_factor"] = round(result.simulated_seconds / cpu, 2) if cpu > 0 else 0.0
    return out, acts, steps


def summary(samples: list[float], share: int = 1) -> dict[str, float]:
    """Median and p99 in µs of ``samples`` divided by ``share``."""
    ordered = sorted(samples)
    if not ordered:
        return {"median": 0.0, "p99": 0.0}
    return {
        "median": 1e6 * statistics.median(ordered) / share,
        "p99": 1e6 * ordered[int(0.99 * (len(ordered) - 1))] / share,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half-seconds", type=float, default=600.0)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument(
        "--pairings",
        default="stand,simple,runswift",
        help="comma-separated, of: " + ", ".join(PAIRINGS),
    )
    parser.add_argument("--mode", choices=("polling", "hierarchical"), default="polling")
    parser.add_argument("--processes", action="store_true")
    parser.add_argument("--world", choices=("realistic", "benign"), default="realistic")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    chosen = [p.strip() for p in args.pairings.split(",") if p.strip()]
    unknown = [p for p in chosen if p not in PAIRINGS]
    if unknown or not chosen:
        parser.error(f"--pairings: expected some of {', '.join(PAIRINGS)}, got {args.pairings!r}")

    def runswift(team_number: int, attack: float, player: int) -> Controller:
        return RunswiftRobot(team_number, attack, player, mode=args.mode)

    factories: dict[str, Factory] = {
        "stand": standing_team,
        "simple": simple_team,
        "runswift": runswift,
    }
    rules = MatchRules(half_seconds=args.half_seconds)
    robots = 2 * rules.players_per_team
    report: dict[str, Any] = {
        "half_seconds": args.half_seconds,
        "world": args.world,
        "mode": args.mode,
        "order": "interleaved: every pairing plays seed 0, then every pairing seed 1, ...",
        "matches": {},
    }
    results: dict[str, list[dict[str, Any]]] = {p: [] for p in chosen}
    acts: dict[str, list[float]] = {p: [] for p in chosen}
    steps: dict[str, list[float]] = {p: [] for p in chosen}
    for seed in range(args.seeds):
        for name in chosen:
            result, act, step = timed_match(factories[name], rules, seed, args.world)
            results[name].append(result)
            acts[name] += act
            steps[name] += step
    for name in chosen:
        factors = [r["realtime_factor"] for r in results[name]]
        entry: dict[str, Any] = {
            "results": results[name],
            "median_realtime_factor": statistics.median(factors),
            "median_cpu_realtime_factor": statistics.median(
                r["cpu_realtime_factor"] for r in results[name]
            ),
            "controller_us_per_robot_tick": summary(acts[name]),
            "world_step_us_per_robot_tick": summary(steps[name], robots),
        }
        if "simple" in results:
            ratios = [
                r["realtime_factor"] / s["realtime_factor"]
                for r, s in zip(results[name], results["simple"], strict=True)
                if s["realtime_factor"] > 0
            ]
            entry["ratio_to_simple"] = statistics.median(ratios) if ratios else None
        report["matches"][PAIRINGS[name]] = entry
    if args.processes:
        alone, apart = io.StringIO(), io.StringIO()
        play_match(simple_team, simple_team, rules=rules, seed=0, record=alone, profile=args.world)
        outcome = play_match_processes(
            "simple", "simple", rules=rules, seed=0, record=apart, profile=args.world
        )
        report["processes"] = {
            "result": outcome.match.to_json(),
            "failures": len(outcome.failures),
            "log_identical_to_in_process": alone.getvalue() == apart.getvalue(),
            "packets_broadcast": outcome.packets_broadcast,
            "packets_received": outcome.packets_received,
        }
    if args.json:
        print(json.dumps(report))
        return 0
    for label, entry in report["matches"].items():
        cost, world = entry["controller_us_per_robot_tick"], entry["world_step_us_per_robot_tick"]
        ratio = entry.get("ratio_to_simple")
        print(
            f"{label}: real-time factor {entry['median_realtime_factor']:.1f}× "
            f"({entry['median_cpu_realtime_factor']:.1f}× per CPU second)"
            + (f" ({ratio:.2f} of simple v simple)" if ratio is not None else "")
            + f"; per robot tick: world step {world['median']:.1f} µs median, controller "
            f"{cost['median']:.1f} µs median / {cost['p99']:.1f} µs p99"
        )
        for r in entry["results"]:
            print(
                f"   score {r['score']}, falls {r['falls']}, get-ups {r['getups']}, "
                f"penalties {r['penalties']}, outs {r['outs']}, "
                f"{r['simulated_seconds']:.0f} s simulated in {r['wall_seconds']:.0f} s"
            )
    if "processes" in report:
        p = report["processes"]
        received = p["packets_received"].values()
        print(
            f"simple v simple, one process per robot: real-time factor "
            f"{p['result']['realtime_factor']:.1f}×, log identical to in-process: "
            f"{p['log_identical_to_in_process']}, failures {p['failures']}, "
            f"GameController packets over UDP {p['packets_broadcast']} sent, "
            f"{min(received, default=0)}–{max(received, default=0)} received per robot"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
