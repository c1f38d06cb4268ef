"""Figures 1 and 5 of the learning issue: Taxi-v4 (dry), MAXQ-Q against flat Q.

Figure 1: learning curves over seeds (greedy mean return over the 300 start states, exact
because the dry taxi is deterministic), the primitive steps each method needs to come within
0.5 and 0.1 of the exact optimum (7.93), and the number of stored values, for MAXQ-Q with
and without state abstraction, SMDP-Q and flat Q.

Figure 5: training throughput (primitive steps per second, evaluation excluded) of flat Q and
MAXQ-Q, median of 5 runs, the runs of the two methods interleaved.

Usage: python benchmarks/taxi_learning.py [--seeds 10] [--quick] [--json] [--plot FILE.png]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, replace
from typing import Any

from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.model import optimal_mean_return
from taskhier.learning.experiment import RunConfig, RunResult, Summary, build_learner, train
from taskhier.viz.plots import plot_curves

CONTENDERS: dict[str, RunConfig] = {
    "maxq": RunConfig("taxi", "dry", "maxq", abstraction=True, steps=60_000, alpha=0.5),
    "maxq-no-abstraction": RunConfig(
        "taxi", "dry", "maxq", abstraction=False, steps=60_000, alpha=0.5
    ),
    "smdp": RunConfig("taxi", "dry", "smdp", steps=60_000, alpha=0.5, execution="strict"),
    "flat": RunConfig("taxi", "dry", "flat", steps=120_000, alpha=0.5),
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


def throughput(method: str, steps: int) -> float:
    """Primitive steps per second of training alone (no evaluation)."""
    config = RunConfig("taxi", "dry", method, steps=steps, alpha=0.5)
    learner = build_learner(config, taxi_problem("dry"), seed=0)
    started = time.perf_counter()
    while learner.steps < steps:
        learner.run_episode()
    return learner.steps / (time.perf_counter() - started)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--quick", action="store_true", help="3 seeds, short runs")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", help="write the learning curves to this PNG")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    seeds = 3 if args.quick else args.seeds
    contenders = CONTENDERS
    if args.quick:
        contenders = {k: replace(c, steps=c.steps // 4) for k, c in CONTENDERS.items()}
    optimum = optimal_mean_return("dry")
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
    rates: dict[str, list[float]] = {"flat": [], "maxq": []}
    for _ in range(5):
        for method in rates:
            rates[method].append(throughput(method, 5_000 if args.quick else 20_000))
    figure5 = {
        m: {"median_steps_per_second": statistics.median(r), "runs": r} for m, r in rates.items()
    }
    flat_half = figure1["flat"]["steps_to_within_0.5"]
    maxq_half = figure1["maxq"]["steps_to_within_0.5"]
    report = {
        "machine": {"python": sys.version.split()[0], "platform": platform.platform()},
        "optimum": optimum,
        "seeds": seeds,
        "wall_seconds": wall,
        "figure1": figure1,
        "figure5": figure5,
        "maxq_over_flat_steps_to_0.5": (maxq_half / flat_half) if maxq_half and flat_half else None,
        "configs": {k: asdict(c) for k, c in contenders.items()},
    }
    if args.plot:
        series = {label: [r.curve for r in runs[label]] for label in contenders}
        plot_curves(
            series, args.plot, title="Taxi-v4 (dry): greedy return", optimum=optimum, ylim=(-60, 10)
        )
        report["plot"] = args.plot
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"Taxi-v4 dry, exact optimum {optimum:.2f}, {seeds} seeds, {wall:.0f} s wall")
    print(f"{'contender':22} {'final':>8} {'±95%':>6} {'to 0.5':>8} {'to 0.1':>8} {'values':>7}")
    for label, s in figure1.items():
        ci = s["final_return_ci95"] or 0.0
        print(
            f"{label:22} {s['final_return']:8.3f} {ci:6.3f} {_n(s['steps_to_within_0.5'])} "
            f"{_n(s['steps_to_within_0.1'])} {s['stored_values']:7.0f}"
        )
    print(f"maxq / flat steps to within 0.5: {report['maxq_over_flat_steps_to_0.5']}")
    for method, r in figure5.items():
        print(f"throughput {method}: {r['median_steps_per_second']:.0f} steps/s (median of 5)")
    return 0


def _n(value: float | None) -> str:
    return f"{value:8.0f}" if value is not None else f"{'—':>8}"


if __name__ == "__main__":
    raise SystemExit(main())
