"""Learning trees with CART: exact conversion, distilling Algorithm 1 and a hand-coded module,
and a hot path that never needs scikit-learn."""

from __future__ import annotations

import json
import random
import subprocess
import sys
from collections.abc import Hashable
from typing import Any

import numpy as np
import pytest
from sklearn.tree import DecisionTreeClassifier

from taskhier import Engine, Hierarchy, Invoke, Module, Primitive
from taskhier.policies import (
    Leaf,
    RoleState,
    distil,
    from_sklearn,
    hand_coded_role,
    random_role_states,
)
from taskhier.policies.features import expand_features, feature_matrix

ROLE_FEATURES = ["role", "last_role", "ball_dist - other_dist"]


def random_samples(count: int, seed: int) -> tuple[list[dict[str, Any]], list[str]]:
    rng = random.Random(seed)
    samples = [
        {"x": rng.uniform(-3, 3), "n": rng.randrange(5), "r": rng.choice(["a", "b", None])}
        for _ in range(count)
    ]
    return samples, [rng.choice(["left", "right", "stop"]) for _ in samples]


@pytest.mark.parametrize("readable", [False, True])
def test_a_fully_grown_tree_converts_exactly_on_its_training_set(readable: bool) -> None:
    samples, labels = random_samples(400, seed=5)
    features = expand_features(["x", "n", "r", "x * n"], samples, None)
    matrix = feature_matrix(features, samples)
    estimator = DecisionTreeClassifier(random_state=0).fit(matrix, labels)
    tree = from_sklearn(estimator, [f.text for f in features], rows=matrix if readable else None)
    predicted = estimator.predict(matrix).tolist()
    assert predicted == labels
    assert [tree.decide(s) for s in samples] == labels
    compiled = tree.compile("mapping")
    assert [compiled(s) for s in samples] == labels
    assert all(type(leaf.action) is str for leaf in tree.leaves)
    assert tree.n_leaves <= estimator.get_n_leaves()
    assert "r == 'a'" in str(tree) or "r is None" in str(tree)
    assert "np." not in tree.source("mapping")


def test_class_labels_map_the_estimator_classes() -> None:
    estimator = DecisionTreeClassifier().fit([[0.0], [1.0]], [7, 9])
    tree = from_sklearn(estimator, ["x"], class_labels=["low", "high"])
    assert tree.root.condition.text == "x <= 0.5"  # type: ignore[union-attr]
    assert tree.leaves == (Leaf("low"), Leaf("high"))
    assert [leaf.action for leaf in from_sklearn(estimator, ["x"]).leaves] == [7, 9]


def test_from_sklearn_refuses_what_it_cannot_convert() -> None:
    with pytest.raises(ValueError, match="fitted DecisionTreeClassifier"):
        from_sklearn(DecisionTreeClassifier(), ["x"])
    estimator = DecisionTreeClassifier().fit([[0.0, 1.0], [1.0, 0.0]], ["a", "b"])
    with pytest.raises(ValueError, match="1 feature names for an estimator fitted on 2"):
        from_sklearn(estimator, ["x"])
    with pytest.raises(ValueError, match="1 class labels for 2 classes"):
        from_sklearn(estimator, ["x", "y"], class_labels=["a"])
    both = DecisionTreeClassifier().fit([[0.0], [1.0]], [[0, 1], [1, 0]])
    with pytest.raises(ValueError, match="single-output"):
        from_sklearn(both, ["x"])


def test_distil_reproduces_algorithm_1_on_held_out_states() -> None:
    states = random_role_states(4000, seed=1)
    result = distil(
        [s._asdict() for s in states],
        [hand_coded_role(s) for s in states],
        features=ROLE_FEATURES,
        min_samples_leaf=5,
    )
    assert result.agreement >= 0.98
    assert (result.n_train, result.n_test) == (3000, 1000)
    assert result.n_leaves == result.tree.n_leaves <= 8 and result.depth <= 4
    assert result.features[:2] == ("role is None", "role == 'striker'")
    assert set(result.tree.variables) == {"ball_dist", "other_dist", "last_role", "role"}
    assert "held-out agreement" in str(result)


def test_distil_checks_its_arguments() -> None:
    samples = [{"x": 1.0}, {"x": 2.0}]
    with pytest.raises(ValueError, match="2 samples but 1 actions"):
        distil(samples, ["a"], features=["x"])
    with pytest.raises(ValueError, match="test_fraction must be in"):
        distil(samples, ["a", "b"], features=["x"], test_fraction=1.0)
    with pytest.raises(ValueError, match="no training or no held-out sample"):
        distil(samples, ["a", "b"], features=["x"], test_fraction=0.1)


def role_hierarchy(policy: Any) -> tuple[Hierarchy, dict[Hashable, Invoke]]:
    """The role module choosing between two children, with the given policy."""
    calls: dict[Hashable, Invoke] = {
        "striker": Invoke(Module("Striker", actions=(Primitive("walk", "ball"),))),
        "supporter": Invoke(Module("Supporter", actions=(Primitive("walk", "cover"),))),
    }
    inputs = RoleState._fields
    role = Module(
        "Role",
        inputs=inputs,
        observe=RoleState,
        actions=tuple(calls.values()),
        policy=policy(calls),
    )
    return Hierarchy(role, sensors=inputs), calls


def test_a_learned_tree_replaces_a_hand_coded_module() -> None:
    """Log the decisions of a hand-coded module run by the engine, distil them, and run the
    learned tree in its place: same commands on states it has not seen."""
    hierarchy, _ = role_hierarchy(lambda calls: lambda s: calls[hand_coded_role(s)])
    engine = Engine(hierarchy, trace=True)
    samples: list[dict[str, Any]] = []
    logged: list[str] = []
    for state in random_role_states(3000, seed=7):
        engine.tick(state._asdict())
        node = engine.record().node("Role")
        assert node is not None and node.action is not None
        samples.append(node.state._asdict())
        logged.append(node.action)
    result = distil(samples, logged, features=ROLE_FEATURES, min_samples_leaf=5, seed=2)
    assert set(logged) == {"Striker", "Supporter"}
    assert result.agreement >= 0.98

    learned = result.tree.bind({"Striker": "striker", "Supporter": "supporter"})
    original = Engine(role_hierarchy(lambda calls: lambda s: calls[hand_coded_role(s)])[0])
    replaced = Engine(role_hierarchy(lambda calls: learned.bind(calls).as_policy())[0])
    fresh = random_role_states(1000, seed=99)
    same = sum(original.tick(s._asdict()) == replaced.tick(s._asdict()) for s in fresh)
    assert same / len(fresh) >= 0.98


def test_the_hot_path_never_needs_sklearn() -> None:
    states = random_role_states(2000, seed=4)
    result = distil(
        [s._asdict() for s in states], [hand_coded_role(s) for s in states], features=ROLE_FEATURES
    )
    policy = result.tree.as_policy()
    assert all(type(c.cell_contents) is str for c in policy.__closure__ or ())
    probe = [s._asdict() for s in random_role_states(50, seed=8)]
    expected = [result.tree.decide(s) for s in probe]
    script = f"""
import json, sys
sys.modules["sklearn"] = None  # any import of scikit-learn now fails
from taskhier.policies import DecisionTree, RoleState
tree = DecisionTree.parse({str(result.tree)!r})
policy = tree.as_policy()
probe = json.loads({json.dumps(probe)!r})
print(json.dumps([policy(RoleState(**s)) for s in probe]))
assert not [m for m in sys.modules if m.startswith("sklearn.")]
"""
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    )
    assert json.loads(done.stdout) == expected


def test_numbers_in_the_learned_tree_are_plain_floats() -> None:
    estimator = DecisionTreeClassifier().fit(np.array([[0.25], [0.75]]), ["a", "b"])
    tree = from_sklearn(estimator, ["x"], rows=np.array([[0.25], [0.75]]))
    assert str(tree) == "if x <= 0.5: a\nelse: b"
