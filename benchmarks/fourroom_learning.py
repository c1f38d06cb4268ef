"""Figure 3 of the learning issue: the four-room house learned with concurrent X ⊗ Y actions.

Contenders, each over seeds, on the default learning-rate schedule: MAXQ-Q on House → X ⊗ Y
under the ALL, ANY and CONTINUE schemes (CONTINUE as itself: when a child exits the House
decides again among the ⊗ actions that keep the other running), MAXQ-Q on a House without
concurrency (X or Y one at a time), and flat Q over the nine joint moves. Reported: primitive
steps to come within 0.5 of the exact optimum (joint moves, by value iteration) and to come
within 0.5 of, and stay within 0.1 of, each structure's own best (exact DP within the
hierarchy), final greedy return, stored values, and per scheme a table of learned House
values against exact hierarchical values.

Usage: python benchmarks/fourroom_learning.py [--seeds 10] [--steps 40000] [--json]
           [--contenders concurrent-all,...] [--workers 1] [--plot FILE.png]
       python benchmarks/fourroom_learning.py --replot REPORT.json --plot FILE.png
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path
from typing import Any

from taskhier.domains.fourroom.learning import (
    CELLS,
    fourroom_problem,
    hierarchy_mean_return,
    hierarchy_values,
    optimal_mean_return,
)
from taskhier.learning import HierarchicalLearner
from taskhier.learning.experiment import RunConfig, RunResult, Summary, build_learner, train
from taskhier.learning.graph import Context
from taskhier.parallel import run_seeds
from taskhier.viz.plots import add_plot_options, plot_curves, replot_if_asked

CONTENDERS = {
    "concurrent-all": ("concurrent", "all", "maxq"),
    "concurrent-any": ("concurrent", "any", "maxq"),
    "concurrent-continue": ("concurrent", "continue", "maxq"),
    "sequential": ("sequential", "all", "maxq"),
    "flat-joint": ("concurrent", "all", "flat"),
}


def one_run(job: tuple[str, int, int, int]) -> dict[str, Any]:
    label, seed, steps, every = job
    structure, scheme, method = CONTENDERS[label]
    variant = "sequential" if structure == "sequential" else f"{structure}-{scheme}"
    config = RunConfig(
        "fourroom", variant, method, steps=steps, eval_every=every, execution="strict"
    )
    problem = fourroom_problem(structure, scheme)
    result = train(config, problem, seed)
    values = None
    if method == "maxq" and structure == "concurrent":
        learner = _learned(config, problem, seed)
        values = {
            f"{x},{y}": learner.value(learner.root, Context(), {"x": x, "y": y}) for x, y in CELLS
        }
    return {
        "label": label,
        "seed": seed,
        "curve": result.curve,
        "stored": result.stored,
        "train_seconds": result.train_seconds,
        "steps": result.steps,
        "values": values,
    }


def _learned(config: RunConfig, problem: Any, seed: int) -> HierarchicalLearner:
    """Re-run the same seed to read the learner's values (train() keeps none)."""
    learner = build_learner(config, problem, seed)
    assert isinstance(learner, HierarchicalLearner)
    while learner.steps < config.steps:
        learner.run_episode()
    return learner


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--steps", type=int, default=40_000)
    parser.add_argument("--eval-every", type=int, default=2_000)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--contenders", default=",".join(CONTENDERS), help="comma-separated")
    parser.add_argument(
        "--ray", metavar="ADDRESS", help="local, auto, HOST:PORT or ray://HOST:PORT"
    )
    parser.add_argument("--json", action="store_true")
    add_plot_options(parser, "each contender's curve, less its own best")
    args = parser.parse_args(argv)
    if replot_if_asked(parser, args, plot):
        return 0
    optimum = optimal_mean_return()
    chosen = args.contenders.split(",")
    unknown = [c for c in chosen if c not in CONTENDERS]
    if unknown:
        parser.error(f"--contenders: unknown {', '.join(unknown)} (known: {', '.join(CONTENDERS)})")
    own = {label: hierarchy_mean_return(label) for label in CONTENDERS if label != "flat-joint"}
    own["flat-joint"] = optimum
    jobs = [
        (label, seed, args.steps, args.eval_every) for label in chosen for seed in range(args.seeds)
    ]
    done = run_seeds(
        one_run, jobs, workers=args.workers, ray=args.ray, progress=None if args.json else "runs"
    )
    report: dict[str, Any] = {
        "optimum": optimum,
        "steps": args.steps,
        "seeds": args.seeds,
        "contenders": {},
        "value_tables": {},
    }
    for label in chosen:
        runs = [
            RunResult(
                seed=d["seed"],
                curve=d["curve"],
                stored=d["stored"],
                train_seconds=d["train_seconds"],
                steps=d["steps"],
                done=True,
            )
            for d in done
            if d["label"] == label
        ]
        structure, scheme, method = CONTENDERS[label]
        variant = "sequential" if structure == "sequential" else f"{structure}-{scheme}"
        config = RunConfig("fourroom", variant, method, steps=args.steps)
        summary = Summary(config, runs, optimum).to_json()
        best = own.get(label)
        if best is not None:
            reached = [r.first_within(best, 0.5) for r in runs]
            summary["own_optimum"] = best
            summary["steps_to_within_0.5_of_own"] = (
                statistics.median([s for s in reached if s is not None])
                if any(s is not None for s in reached)
                else None
            )
            summary["seeds_within_0.5_of_own"] = sum(s is not None for s in reached)
            stays = [r.stays_within(best, 0.1) for r in runs]
            summary["steps_to_stay_within_0.1_of_own"] = (
                statistics.median([s for s in stays if s is not None])
                if any(s is not None for s in stays)
                else None
            )
            summary["seeds_staying_within_0.1_of_own"] = sum(s is not None for s in stays)
        report["contenders"][label] = summary
    for scheme in ("all", "any", "continue"):
        if f"concurrent-{scheme}" not in chosen:
            continue
        exact = hierarchy_values(scheme)
        learned = [d["values"] for d in done if d["label"] == f"concurrent-{scheme}"]
        errors = [abs(v[f"{x},{y}"] - exact[x, y]) for v in learned for (x, y) in CELLS]
        sample = [(3, 2), (8, 1), (7, 8), (1, 6), (2, 9)]
        report["value_tables"][scheme] = {
            "mean_abs_error": statistics.fmean(errors),
            "cells": {
                f"{x},{y}": {
                    "exact": exact[x, y],
                    "learned_mean": statistics.fmean(v[f"{x},{y}"] for v in learned),
                }
                for x, y in sample
            },
        }
    if args.plot:
        report["plot"] = str(plot(report, args.plot))
    if args.json:
        print(json.dumps(report))
        return 0
    print(
        f"four-room house, exact optimum {optimum:.2f} (joint moves), {args.seeds} seeds, "
        f"{args.steps} steps"
    )
    print(
        f"{'contender':20} {'final':>8} {'own best':>9} {'to 0.5 opt':>11} {'to 0.5 own':>11} "
        f"{'stays 0.1 own':>14} {'values':>7}"
    )
    for label, s in report["contenders"].items():
        own_best = s.get("own_optimum")
        print(
            f"{label:20} {s['final_return']:8.2f} {_f(own_best):>9} "
            f"{_f(s['steps_to_within_0.5']):>11} {_f(s.get('steps_to_within_0.5_of_own')):>11} "
            f"{_f(s.get('steps_to_stay_within_0.1_of_own')):>9} "
            f"({s.get('seeds_staying_within_0.1_of_own')}) {s['stored_values']:7.0f}"
        )
    for scheme, table in report["value_tables"].items():
        print(f"scheme {scheme}: mean |learned V(House) − exact| = {table['mean_abs_error']:.3f}")
        for cell, row in table["cells"].items():
            print(
                f"   cell {cell:5}  exact {row['exact']:7.2f}  learned {row['learned_mean']:7.2f}"
            )
    return 0


def plot(report: dict[str, Any], path: str) -> Path:
    """Each contender's greedy return less its own best (exact DP within its structure),
    mean over seeds with a 95 % band: 0 is where a structure cannot do better."""
    series = {}
    for label, summary in report["contenders"].items():
        best = summary.get("own_optimum", report["optimum"])
        series[label] = [
            [(int(s), float(v) - best) for s, v in curve] for curve in summary["curves"].values()
        ]
    return plot_curves(
        series,
        path,
        title="four-room house: greedy return less each structure's own best",
        ylim=(-1.0, 0.2),
        references={"own best": 0.0},
    )


def _f(value: float | None) -> str:
    return "—" if value is None else f"{value:.2f}" if abs(value) < 100 else f"{value:.0f}"


if __name__ == "__main__":
    raise SystemExit(main())
