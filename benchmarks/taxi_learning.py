"""Figures 1 and 5 of the learning issue: Taxi-v4 (dry), MAXQ-Q against flat Q.

Figure 1: learning curves over seeds (greedy mean return over the 300 start states, exact
because the dry taxi is deterministic), the primitive steps each method needs to come within
0.5 and 0.1 of the exact optimum (7.93) first, and to stay within 0.1 for the rest of
training, and the number of stored values, for MAXQ-Q with and without state abstraction,
SMDP-Q and flat Q on the default schedule (α·k/(k+n−1) per entry visit, α = 1, k = 10), and
MAXQ-Q and flat Q on the old constant α = 0.5. `--variant dietterich` runs the same on
Dietterich's rewards.

Figure 5: training throughput (primitive steps per second, evaluation excluded) of flat Q and
MAXQ-Q against the raw environment (Taxi-v4's env.step in a loop with random actions, the
ceiling any learner's rate is measured against) and against each algorithm written by hand
without the engine (`flat_q_by_hand.py`, `maxq_by_hand.py`, checked to learn the same first:
the floors a learner on the engine can approach), median of 5 runs, the runs of the five
interleaved, with each rate as a fraction of the raw one. `--clock cpu` times them by the
process's CPU time instead of the wall clock (steadier on a shared machine).

Usage: python benchmarks/taxi_learning.py [--seeds 10] [--quick] [--json] [--plot FILE.png]
           [--variant dry] [--contenders maxq,flat,...] [--workers 1]
       python benchmarks/taxi_learning.py --throughput [--runs 5] [--clock cpu]   # figure 5
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, replace
from typing import Any

import flat_q_by_hand
import maxq_by_hand
import numpy as np

from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.model import optimal_mean_return
from taskhier.learning.experiment import RunConfig, RunResult, Summary, build_learner, train
from taskhier.viz.plots import plot_curves

CONSTANT = "constant"
CONTENDERS: dict[str, RunConfig] = {
    "maxq": RunConfig("taxi", "dry", "maxq", abstraction=True, steps=60_000),
    "flat": RunConfig("taxi", "dry", "flat", steps=120_000),
    "maxq-constant": RunConfig("taxi", "dry", "maxq", steps=60_000, alpha=0.5, schedule=CONSTANT),
    "flat-constant": RunConfig("taxi", "dry", "flat", steps=120_000, alpha=0.5, schedule=CONSTANT),
    "maxq-no-abstraction": RunConfig("taxi", "dry", "maxq", abstraction=False, steps=60_000),
    "smdp": RunConfig("taxi", "dry", "smdp", steps=60_000, execution="strict"),
}


def one_run(job: tuple[str, RunConfig, int]) -> tuple[str, dict[str, Any]]:
    """Train one (contender, seed); return its result as plain data (for worker processes)."""
    label, config, seed = job
    result = train(config, taxi_problem(config.variant, config.abstraction), seed)
    return label, {
        "seed": result.seed,
        "curve": result.curve,
        "stored": result.stored,
        "train_seconds": result.train_seconds,
        "steps": result.steps,
    }


CLOCKS: dict[str, Callable[[], float]] = {"wall": time.perf_counter, "cpu": time.process_time}


def raw_rate(steps: int, clock: str = "wall") -> float:
    """Steps per second of Taxi-v4 alone: env.step with random actions, resetting at the end
    of each episode, as the learners' environment is made."""
    env = taxi_problem("dry").make_env()
    actions = np.random.default_rng(0).integers(6, size=steps).tolist()
    env.reset(seed=0)
    step, reset = env.step, env.reset
    now = CLOCKS[clock]
    started = now()
    for action in actions:
        _, _, terminated, truncated, _ = step(action)
        if terminated or truncated:
            reset()
    return steps / (now() - started)


def throughput(method: str, steps: int, clock: str = "wall") -> float:
    """Primitive steps per second of training alone (no evaluation)."""
    if method == "raw":
        return raw_rate(steps, clock)
    if method == "hand":
        return flat_q_by_hand.rate_by_hand(steps, CLOCKS[clock])
    if method == "maxq-hand":
        return maxq_by_hand.rate_by_hand(steps, CLOCKS[clock])
    config = RunConfig("taxi", "dry", method, steps=steps, alpha=0.5)
    learner = build_learner(config, taxi_problem("dry"), seed=0)
    now = CLOCKS[clock]
    started = now()
    while learner.steps < steps:
        learner.run_episode()
    return learner.steps / (now() - started)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--quick", action="store_true", help="3 seeds, short runs")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", help="write the learning curves to this PNG")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--variant", default="dry", help="taxi variant (default: dry)")
    parser.add_argument(
        "--contenders",
        default=",".join(CONTENDERS),
        help="comma-separated, of: " + ", ".join(CONTENDERS),
    )
    parser.add_argument("--throughput", action="store_true", help="figure 5 only")
    parser.add_argument("--runs", type=int, default=5, help="throughput runs per contender")
    parser.add_argument(
        "--clock",
        choices=tuple(CLOCKS),
        default="wall",
        help="time throughput by the wall clock (default) or the process's CPU time",
    )
    args = parser.parse_args(argv)
    if args.throughput:
        figure5 = throughput_figure(args.runs, 5_000 if args.quick else 20_000, args.clock)
        if args.json:
            print(json.dumps({"figure5": figure5, "machine": _machine()}))
        else:
            _print_throughput(figure5, args.runs)
        return 0
    seeds = 3 if args.quick else args.seeds
    chosen = args.contenders.split(",")
    unknown = [c for c in chosen if c not in CONTENDERS]
    if unknown:
        parser.error(f"--contenders: unknown {', '.join(unknown)} (known: {', '.join(CONTENDERS)})")
    contenders = {k: replace(CONTENDERS[k], variant=args.variant) for k in chosen}
    if args.quick:
        contenders = {k: replace(c, steps=c.steps // 4) for k, c in contenders.items()}
    optimum = optimal_mean_return(args.variant)
    jobs = [(label, config, seed) for label, config in contenders.items() for seed in range(seeds)]
    runs: dict[str, list[RunResult]] = {label: [] for label in contenders}
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for label, data in pool.map(one_run, jobs):
            runs[label].append(RunResult(done=True, **data))
    wall = time.perf_counter() - started
    figure1 = {
        label: Summary(contenders[label], runs[label], optimum).to_json() for label in contenders
    }
    figure5 = throughput_figure(args.runs, 5_000 if args.quick else 20_000, args.clock)
    report: dict[str, Any] = {}
    for maxq, flat in (("maxq", "flat"), ("maxq-constant", "flat-constant")):
        if maxq in figure1 and flat in figure1:
            for key in ("steps_to_within_0.5", "steps_to_within_0.1", "steps_to_stay_within_0.1"):
                mine, theirs = figure1[maxq][key], figure1[flat][key]
                ratio = theirs / mine if mine and theirs else None
                report[f"{flat}_over_{maxq}_{key}"] = ratio
    report |= {
        "machine": _machine(),
        "optimum": optimum,
        "seeds": seeds,
        "wall_seconds": wall,
        "figure1": figure1,
        "figure5": figure5,
        "configs": {k: asdict(c) for k, c in contenders.items()},
    }
    if args.plot:
        series = {label: [r.curve for r in runs[label]] for label in contenders}
        plot_curves(
            series,
            args.plot,
            title=f"Taxi-v4 ({args.variant}): greedy return",
            optimum=optimum,
            ylim=(-60, 10),
        )
        report["plot"] = args.plot
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"Taxi-v4 {args.variant}, exact optimum {optimum:.2f}, {seeds} seeds, {wall:.0f} s wall")
    print(
        f"{'contender':22} {'final':>8} {'±95%':>6} {'to 0.5':>8} {'to 0.1':>8} {'stays':>8} "
        f"{'seeds':>5} {'values':>7}"
    )
    for label, s in figure1.items():
        ci = s["final_return_ci95"] or 0.0
        print(
            f"{label:22} {s['final_return']:8.3f} {ci:6.3f} {_n(s['steps_to_within_0.5'])} "
            f"{_n(s['steps_to_within_0.1'])} {_n(s['steps_to_stay_within_0.1'])} "
            f"{s['seeds_staying_within_0.1']:5d} {s['stored_values']:7.0f}"
        )
    for key, ratio in report.items():
        if key.endswith(("0.5", "0.1")) and "_over_" in key:
            print(f"{key}: {ratio}")
    _print_throughput(figure5, args.runs)
    return 0


def throughput_figure(runs: int, steps: int, clock: str = "wall") -> dict[str, Any]:
    """Figure 5: the raw environment, flat Q and MAXQ-Q by hand, flat Q and MAXQ-Q on the
    engine, their runs interleaved (after checking that each hand-written loop takes its
    learner's actions, and that MAXQ-Q by hand learns the library's tables bit for bit)."""
    if not flat_q_by_hand.same_decisions(steps):
        raise SystemExit("flat Q by hand no longer takes the flat learner's actions: fix it first")
    if not (maxq_by_hand.same_decisions(steps) and maxq_by_hand.same_values(steps)):
        raise SystemExit("MAXQ-Q by hand no longer learns what the library learns: fix it first")
    rates: dict[str, list[float]] = {"raw": [], "hand": [], "flat": [], "maxq-hand": [], "maxq": []}
    for _ in range(runs):
        for method in rates:
            rates[method].append(throughput(method, steps, clock))
    raw = statistics.median(rates["raw"])
    figure: dict[str, Any] = {
        m: {
            "median_steps_per_second": statistics.median(r),
            "of_raw": statistics.median(r) / raw,
            "runs": r,
        }
        for m, r in rates.items()
    }
    figure["clock"] = clock
    return figure


def _print_throughput(figure5: dict[str, Any], runs: int) -> None:
    for method in ("raw", "hand", "flat", "maxq-hand", "maxq"):
        r = figure5[method]
        print(
            f"throughput {method}: {r['median_steps_per_second']:.0f} steps/s "
            f"(median of {runs}, {figure5['clock']} clock), {r['of_raw']:.2f} of raw env.step"
        )


def _machine() -> dict[str, str]:
    return {"python": sys.version.split()[0], "platform": platform.platform()}


def _n(value: float | None) -> str:
    return f"{value:8.0f}" if value is not None else f"{'—':>8}"


if __name__ == "__main__":
    raise SystemExit(main())
