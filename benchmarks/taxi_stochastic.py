"""Figure 2 of the learning issue: Taxi-v4 with `is_rainy` and `fickle_passenger`.

MAXQ-Q (with abstraction, on the default schedule: α·k/(k+n−1) per entry visit) learns on
the rainy, fickle taxi. Its greedy policy executed by polling (hierarchically greedy) is
evaluated exactly on the variant's model every --eval-every steps, so its curve shows
whether it stays within 0.1 of the best observation policy. The same values executed
strictly (hierarchical) are evaluated exactly too, at every evaluation
(`taxi.strict.strict_policy_return`), against the best strict execution on observations
(`strict_optimum`); at the end both executions are also run as episodes from every start
state, a Monte-Carlo check of the exact figures. The exact optimum of the variant knows the
hidden fickle phase, so it is an upper bound for any policy on observations; the
rainy-optimal policy, evaluated exactly on the fickle model, is an observation policy and
so a lower bound for the best one.

Usage: python benchmarks/taxi_stochastic.py [--seeds 10] [--steps 300000] [--json]
           [--plot FILE.png]; --replot REPORT.json --plot FILE.png draws a saved --json report
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path
from typing import Any

import numpy as np

from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.model import optimal_mean_return, optimal_policy, taxi_mdp
from taskhier.domains.taxi.strict import strict_optimum, strict_policy_return
from taskhier.learning import RunConfig, evaluate, policy_evaluation, train
from taskhier.learning.experiment import RunResult
from taskhier.parallel import run_seeds
from taskhier.viz.plots import add_plot_options, plot_curves, replot_if_asked

VARIANT = "rainy-fickle"


def one_seed(job: tuple[int, int, int, int]) -> dict[str, Any]:
    seed, steps, repeats, every = job
    problem = taxi_problem(VARIANT)
    config = RunConfig("taxi", VARIANT, "maxq", steps=steps, eval_every=every)
    strict: list[tuple[int, float]] = []

    def evaluate_strictly(result: RunResult, _state: dict[str, Any]) -> None:
        strict.append((result.curve[-1][0], strict_policy_return(VARIANT, problem)))

    trained = train(config, problem, seed, on_checkpoint=evaluate_strictly)
    out: dict[str, Any] = {"seed": seed, "curve": trained.curve, "strict_curve": strict}
    for mode in ("hierarchical", "polling"):
        run = evaluate(problem, mode=mode, repeats=repeats, seed=50_000 + seed * 10_000)
        out[mode] = {"mean": run.mean, "stdev": run.stdev, "episodes": run.episodes}
    out["hierarchical"]["exact"] = strict[-1][1]
    return out


def observation_policy_value(name: str, policy: np.ndarray) -> float:
    """Exact mean return of an observation policy on a variant's model (phase included)."""
    model = taxi_mdp(name)
    actions = policy[model.observation]
    values = policy_evaluation(model.mdp, actions)
    return float(np.dot(model.start, values))


def plot(report: dict[str, Any], path: str) -> Path:
    """The polling and strict curves of a report (both exact), with the two bounds."""
    runs = report["runs"]
    series = {
        "polling, exact": [[(int(a), float(b)) for a, b in r["curve"]] for r in runs],
        "strict, exact": [[(int(a), float(b)) for a, b in r["strict_curve"]] for r in runs],
    }
    return plot_curves(
        series,
        path,
        title=f"Taxi-v4 ({VARIANT}), MAXQ-Q: greedy return of the same values",
        ylim=(-2, 5),
        references={
            "rainy-optimal policy (a lower bound of the best)": report[
                "rainy_optimal_policy_lower_bound"
            ],
            "best strict execution on observations": report["strict_hierarchy_optimum"],
        },
    )


def _spread(values: list[float]) -> dict[str, float | None]:
    """Mean and 95 % half-width over seeds."""
    ci = 1.96 * statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else None
    return {"mean": statistics.fmean(values), "ci95": ci}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--repeats", type=int, default=5, help="episodes per start state")
    parser.add_argument("--eval-every", type=int, default=10_000, help="steps between evaluations")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument(
        "--ray", metavar="ADDRESS", help="local, auto, HOST:PORT or ray://HOST:PORT"
    )
    parser.add_argument("--json", action="store_true")
    add_plot_options(parser, "both exact curves, with 95 % bands")
    args = parser.parse_args(argv)
    if replot_if_asked(parser, args, plot):
        return 0
    upper = optimal_mean_return(VARIANT)
    lower = observation_policy_value(VARIANT, optimal_policy("rainy"))
    jobs = [(seed, args.steps, args.repeats, args.eval_every) for seed in range(args.seeds)]
    runs = run_seeds(
        one_seed, jobs, workers=args.workers, ray=args.ray, progress=None if args.json else "seeds"
    )
    report: dict[str, Any] = {
        "variant": VARIANT,
        "steps": args.steps,
        "seeds": args.seeds,
        "episodes_per_evaluation": runs[0]["hierarchical"]["episodes"],
        "optimum_with_phase_upper_bound": upper,
        "rainy_optimal_policy_lower_bound": lower,
        "strict_hierarchy_optimum": strict_optimum(VARIANT),
        "runs": runs,
    }
    for mode in ("hierarchical", "polling"):
        means = [r[mode]["mean"] for r in runs]
        report[mode] = {"monte_carlo_mean": statistics.fmean(means), **_spread(means)}
    curves = [RunResult(r["seed"], [(int(a), float(b)) for a, b in r["curve"]]) for r in runs]
    stays = [c.stays_within(lower, 0.1) for c in curves]
    report["polling_curve"] = {
        "exact": True,
        "steps_to_stay_within_0.1_of_lower_bound": stays,
        "seeds_staying_within_0.1": sum(s is not None for s in stays),
        "final": [c.curve[-1][1] for c in curves],
        "worst_after_half": min(v for c in curves for s, v in c.curve if s >= args.steps // 2),
    }
    best_strict = strict_optimum(VARIANT)
    strict_curves = [
        RunResult(r["seed"], [(int(a), float(b)) for a, b in r["strict_curve"]]) for r in runs
    ]
    strict_stays = [c.stays_within(best_strict, 0.1) for c in strict_curves]
    report["strict_curve"] = {
        "exact": True,
        "final": [c.curve[-1][1] for c in strict_curves],
        **_spread([c.curve[-1][1] for c in strict_curves]),
        "steps_to_stay_within_0.1_of_strict_optimum": strict_stays,
        "seeds_staying_within_0.1": sum(s is not None for s in strict_stays),
    }
    diffs = [r["polling"]["mean"] - r["hierarchical"]["exact"] for r in runs]
    report["polling_minus_strict"] = {
        "mean": statistics.fmean(diffs),
        "seeds_polling_better": sum(d > 0 for d in diffs),
    }
    if args.plot:
        report["plot"] = str(plot(report, args.plot))
    if args.json:
        print(json.dumps(report))
        return 0
    print(
        f"Taxi-v4 {VARIANT}: {args.seeds} seeds × {args.steps} steps of MAXQ-Q; "
        f"{report['episodes_per_evaluation']} episodes per evaluation"
    )
    print(f"  exact optimum (knows the fickle phase, upper bound): {upper:.3f}")
    print(f"  rainy-optimal observation policy (lower bound):      {lower:.3f}")
    print(f"  best strict execution on observations (exact):      {best_strict:.3f}")
    p, q = report["polling_curve"], report["strict_curve"]
    print(f"  learned values, polling, exact: {statistics.fmean(p['final']):.3f}")
    print(
        f"  learned values, strict, exact:  {q['mean']:.3f} ± {q['ci95'] or 0:.3f}; stays within "
        f"0.1 of {best_strict:.3f} on {q['seeds_staying_within_0.1']} of {args.seeds} seeds"
    )
    for mode in ("hierarchical", "polling"):
        m = report[mode]
        print(f"  Monte-Carlo check, {mode:12}: {m['monte_carlo_mean']:.3f} ± {m['ci95'] or 0:.3f}")
    print(
        f"  polling, exact: stays within 0.1 of {lower:.3f} on {p['seeds_staying_within_0.1']} "
        f"of {args.seeds} seeds, from {p['steps_to_stay_within_0.1_of_lower_bound']}; worst "
        f"evaluation in the second half {p['worst_after_half']:.3f}"
    )
    d = report["polling_minus_strict"]
    print(
        f"  polling − strict: {d['mean']:+.3f} (polling better on {d['seeds_polling_better']} "
        f"of {args.seeds} seeds)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
