"""Time per decision of Algorithm 1 (the role module): interpreted vs compiled decision trees.

Contenders, each deciding the same 1,000 random role states per pass:

  hand-coded        Algorithm 1 written as a Python function on the NamedTuple (the floor)
  interpreted       DecisionTree.decide(dict), walking the checked condition ASTs
  compiled attrs    tree.compile("attrs") on the NamedTuple (what tree.as_policy() returns)
  compiled mapping  tree.compile("mapping") on the dict
  compiled positional  tree.compile("positional")(ball_dist, last_role, other_dist, role)
  learned compiled  a CART tree fitted to Algorithm 1's decisions, converted, compiled (attrs)
  sklearn predict   that same fitted estimator, one predict() call per decision on the
                    already encoded feature row (why the hot path uses the converted tree)

Before timing, the Algorithm 1 contenders must decide identically on every state, and the
converted tree must agree with sklearn's predictions. Then every contender is warmed up
and timed in batches of whole passes (`perf_counter_ns`, each batch sized to about
`--batch-ms`), interleaving the contenders batch by batch with the order rotated each round;
GC stays on and is run between batches. The report gives the median over batches.

Usage: python benchmarks/decision_tree.py [--quick] [--json] [--batches N] [--batch-ms MS]
"""

from __future__ import annotations

import argparse
import gc
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from typing import Any

import numpy as np
from sklearn.tree import DecisionTreeClassifier

from taskhier.policies import (
    from_sklearn,
    hand_coded_role,
    random_role_states,
    role_tree,
)
from taskhier.policies.features import expand_features, feature_matrix

STATES = 1_000
LEARN_FEATURES = ["role", "last_role", "ball_dist - other_dist"]

Pass = Callable[[], list[Any]]


@dataclass
class Contender:
    """One way of deciding: `run` makes one pass over the states and returns the decisions."""

    name: str
    run: Pass
    per_pass: int = STATES
    batches: list[float] | None = None

    def median_ns(self) -> float:
        assert self.batches
        return statistics.median(self.batches)


def build_contenders(seed: int) -> tuple[list[Contender], dict[str, Any]]:
    tree = role_tree()
    states = random_role_states(STATES, seed=seed)
    dicts = [s._asdict() for s in states]
    rows = [(s.ball_dist, s.last_role, s.other_dist, s.role) for s in states]
    assert tree.variables == ("ball_dist", "last_role", "other_dist", "role")
    attrs = tree.compile("attrs")
    mapping = tree.compile("mapping")
    positional = tree.compile("positional")
    decide = tree.decide

    training = random_role_states(4_000, seed=seed + 1)
    samples = [s._asdict() for s in training]
    features = expand_features(LEARN_FEATURES, samples, None)
    matrix = feature_matrix(features, samples)
    estimator = DecisionTreeClassifier(min_samples_leaf=5, random_state=0)
    estimator.fit(matrix, [hand_coded_role(s) for s in training])
    learned = from_sklearn(estimator, [f.text for f in features], rows=matrix)
    learned_policy = learned.as_policy()
    encoded = feature_matrix(features, dicts)
    sklearn_rows = [encoded[i : i + 1] for i in range(len(encoded))]
    predict = estimator.predict

    contenders = [
        Contender("hand-coded", lambda: [hand_coded_role(s) for s in states]),
        Contender("interpreted", lambda: [decide(d) for d in dicts]),
        Contender("compiled attrs", lambda: [attrs(s) for s in states]),
        Contender("compiled mapping", lambda: [mapping(d) for d in dicts]),
        Contender("compiled positional", lambda: [positional(*r) for r in rows]),
        Contender("learned compiled", lambda: [learned_policy(s) for s in states]),
        Contender(
            "sklearn predict",
            lambda: [str(predict(r)[0]) for r in sklearn_rows[:50]],
            per_pass=50,
        ),
    ]
    reference = contenders[0].run()
    for contender in contenders[1:5]:
        assert contender.run() == reference, f"{contender.name} disagrees with the hand-coded"
    learned_decisions = contenders[5].run()
    assert contenders[6].run() == learned_decisions[:50], "conversion disagrees with sklearn"
    agreement = float(np.mean([a == b for a, b in zip(learned_decisions, reference, strict=True)]))
    facts = {
        "learned_leaves": learned.n_leaves,
        "learned_depth": learned.depth,
        "learned_agreement": agreement,
    }
    return contenders, facts


def calibrate(contender: Contender, batch_ms: float) -> int:
    """How many passes make a batch of about `batch_ms`."""
    start = time.perf_counter_ns()
    passes = 0
    while time.perf_counter_ns() - start < 20e6:
        contender.run()
        passes += 1
    per_pass = (time.perf_counter_ns() - start) / passes
    return max(1, round(batch_ms * 1e6 / per_pass))


def measure(contenders: list[Contender], batches: int, batch_ms: float) -> None:
    sizes = [calibrate(c, batch_ms) for c in contenders]
    for c in contenders:
        c.batches = []
    for round_no in range(batches):
        shift = round_no % len(contenders)
        for index in [*range(shift, len(contenders)), *range(shift)]:
            contender, passes = contenders[index], sizes[index]
            gc.collect()
            run = contender.run
            start = time.perf_counter_ns()
            for _ in range(passes):
                run()
            elapsed = time.perf_counter_ns() - start
            assert contender.batches is not None
            contender.batches.append(elapsed / (passes * contender.per_pass))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a smoke run of a few seconds")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--batches", type=int, default=25)
    parser.add_argument("--batch-ms", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    batches, batch_ms = (5, 10.0) if args.quick else (args.batches, args.batch_ms)

    contenders, facts = build_contenders(args.seed)
    measure(contenders, batches, batch_ms)
    medians = {c.name: c.median_ns() for c in contenders}
    compiled = medians["compiled attrs"]
    result = {
        "benchmark": "decision_tree",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "scikit_learn": metadata.version("scikit-learn"),
        "batches": batches,
        "batch_ms": batch_ms,
        "ns_per_decision": {name: round(ns, 1) for name, ns in medians.items()},
        "interpreted_over_compiled": round(medians["interpreted"] / compiled, 2),
        "compiled_over_hand_coded": round(compiled / medians["hand-coded"], 2),
        "sklearn_over_learned_compiled": round(
            medians["sklearn predict"] / medians["learned compiled"], 1
        ),
        **facts,
    }
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        print()
        return
    print(f"Algorithm 1, {STATES} states per pass, median of {batches} batches of ~{batch_ms} ms")
    print(f"{'contender':<22}{'ns/decision':>12}{'× compiled attrs':>18}")
    for name, ns in medians.items():
        print(f"{name:<22}{ns:>12.1f}{ns / compiled:>18.2f}")
    print(
        f"interpreted / compiled = {result['interpreted_over_compiled']}×; "
        f"compiled / hand-coded = {result['compiled_over_hand_coded']}×; "
        f"sklearn predict / learned compiled = {result['sklearn_over_learned_compiled']}×"
    )
    print(
        f"learned tree: {facts['learned_leaves']} leaves, depth {facts['learned_depth']}, "
        f"agrees with Algorithm 1 on {facts['learned_agreement']:.1%} of the states"
    )


if __name__ == "__main__":
    main()
