"""Figure 4 of the learning issue: two agents, independent rewards, one ⊗.

Both explore with Boltzmann cooled per ended subtask. MAXQ-Q learns each agent's value from
its own reward channel; the value of the concurrent
action is then the sum of the parts. SMDP-Q learns the concurrent action's value at the Root
directly from the total reward. Both are compared with the exact joint optimum at every
start state, over seeds.

Usage: python benchmarks/concurrent_values.py [--seeds 10] [--steps 20000] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics

from taskhier.domains.twoagent import exact_value, twoagent_problem
from taskhier.learning import Boltzmann, HierarchicalLearner, evaluate
from taskhier.learning.graph import Context

LENGTHS = (5, 4)


def cooling() -> Boltzmann:
    """Boltzmann exploration that cools per ended subtask: the SMDP Root's value is learned
    from its children's actual behaviour, which must become greedy for it to be exact."""
    return Boltzmann(initial=5.0, decay=0.995, minimum=0.01)


def run(seed: int, steps: int) -> dict[str, float]:
    """Relative errors of one seed: sum of MAXQ parts vs exact, SMDP joint vs sum of parts."""
    maxq_problem, smdp_problem = twoagent_problem(*LENGTHS), twoagent_problem(*LENGTHS)
    maxq = HierarchicalLearner(
        maxq_problem, method="maxq", alpha=0.5, seed=seed, exploration=cooling()
    )
    smdp = HierarchicalLearner(
        smdp_problem, method="smdp", alpha=0.5, seed=seed, exploration=cooling()
    )
    for learner in (maxq, smdp):
        while learner.steps < steps:
            learner.run_episode()
    concurrent = maxq.root.actions[0]
    worst_parts = worst_joint = worst_exact = 0.0
    for a, b in maxq_problem.starts:
        sensors = {"a": a, "b": b}
        parts = sum(maxq.value(child, ctx, sensors) for child, ctx in concurrent.parts)
        joint = smdp.action_value(smdp.root, Context(), smdp.root.actions[0], sensors, True)
        exact = exact_value(*LENGTHS, a, b)
        worst_parts = max(worst_parts, abs(parts - exact) / abs(exact))
        worst_joint = max(worst_joint, abs(joint - parts) / abs(parts))
        worst_exact = max(worst_exact, abs(joint - exact) / abs(exact))
    return {
        "parts_vs_exact": worst_parts,
        "joint_vs_parts": worst_joint,
        "joint_vs_exact": worst_exact,
        "maxq_greedy_return": evaluate(maxq_problem).mean,
        "smdp_greedy_return": evaluate(smdp_problem).mean,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    runs = [run(seed, args.steps) for seed in range(args.seeds)]
    report = {
        "lengths": LENGTHS,
        "steps": args.steps,
        "seeds": args.seeds,
        "optimum": twoagent_problem(*LENGTHS).optimum,
        "runs": runs,
        "median": {k: statistics.median(r[k] for r in runs) for k in runs[0]},
        "worst": {k: max(r[k] for r in runs) for k in runs[0] if "vs" in k},
    }
    if args.json:
        print(json.dumps(report))
        return 0
    print(
        f"two agents, corridors {LENGTHS}, {args.steps} steps, {args.seeds} seeds; "
        f"exact optimum {report['optimum']:.3f}"
    )
    for key, value in report["median"].items():
        worst = report["worst"].get(key)
        extra = f" (worst seed {worst:.4%})" if worst is not None else ""
        shown = f"{value:.4%}" if "vs" in key else f"{value:.3f}"
        print(f"  median {key:20} {shown}{extra}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
