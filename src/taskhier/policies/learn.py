"""Learning a decision tree: fit scikit-learn's CART, then convert it into the library's tree.

The converted `DecisionTree` is plain data over the samples' own variables, so deciding
with it (interpreted or compiled) never touches scikit-learn; sklearn is imported only when
`distil` fits. Features are expressions (see `taskhier.policies.features`): numeric ones
split as "feature <= threshold"; an indicator (a comparison such as "role is None") splits
as the indicator itself. Categorical variables must be one-hot (indicators) or
integer-coded, since CART only splits numbers.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from taskhier.policies.expr import Expression
from taskhier.policies.features import Encoder, expand_features, feature_matrix
from taskhier.policies.nodes import Branch, Leaf, Node
from taskhier.policies.tree import DecisionTree

if TYPE_CHECKING:
    from sklearn.tree import DecisionTreeClassifier

Matrix = np.ndarray[Any, np.dtype[np.float64]]


@dataclass(frozen=True)
class Distillation:
    """The outcome of `distil`: the converted tree and how often it agrees with the actions
    it learned from, on the held-out samples and on the training samples."""

    tree: DecisionTree
    agreement: float
    train_agreement: float
    n_train: int
    n_test: int
    features: tuple[str, ...]

    @property
    def n_leaves(self) -> int:
        """The number of leaves of the learned tree."""
        return self.tree.n_leaves

    @property
    def depth(self) -> int:
        """The depth of the learned tree."""
        return self.tree.depth

    def __str__(self) -> str:
        return (
            f"held-out agreement {self.agreement:.4f} on {self.n_test} samples "
            f"(training {self.train_agreement:.4f} on {self.n_train}); "
            f"{self.n_leaves} leaves, depth {self.depth}"
        )


def from_sklearn(
    estimator: DecisionTreeClassifier,
    feature_names: Sequence[str],
    *,
    class_labels: Sequence[Hashable] | None = None,
    rows: Matrix | None = None,
) -> DecisionTree:
    """Convert a fitted single-output `DecisionTreeClassifier` into a `DecisionTree`.

    `feature_names` are the expressions the estimator's columns hold (a variable name or
    e.g. "ball_dist - other_dist"). Each leaf takes the majority class, mapped through
    `class_labels` (aligned with `estimator.classes_`; by default the classes as Python
    values). A split whose two sides decide alike is dropped. With `rows` (the training
    matrix), each threshold becomes the shortest decimal near it that splits those rows the
    same way, for readable rules.
    """
    try:
        structure = estimator.tree_
        classes = list(estimator.classes_)
    except AttributeError:
        raise ValueError("from_sklearn needs a fitted DecisionTreeClassifier") from None
    if getattr(estimator, "n_outputs_", 1) != 1:
        raise ValueError("from_sklearn converts single-output classifiers only")
    features = [Expression(name) for name in feature_names]
    if len(features) != estimator.n_features_in_:
        raise ValueError(
            f"{len(features)} feature names for an estimator fitted on "
            f"{estimator.n_features_in_} features"
        )
    labels = [_python(c) for c in classes] if class_labels is None else list(class_labels)
    if len(labels) != len(classes):
        raise ValueError(f"{len(labels)} class labels for {len(classes)} classes")
    leaves = [Leaf(label) for label in labels]
    left, right = structure.children_left, structure.children_right
    column, threshold, value = structure.feature, structure.threshold, structure.value

    def convert(node: int, reaching: Matrix | None) -> Node:
        if left[node] == right[node]:
            return leaves[int(np.argmax(value[node][0]))]
        index = int(column[node])
        feature = features[index]
        cut = float(threshold[node])
        low_rows: Matrix | None = None
        high_rows: Matrix | None = None
        if reaching is not None:
            split = reaching[:, index] <= cut
            low_rows, high_rows = reaching[split], reaching[~split]
            cut = _short_threshold(cut, low_rows[:, index], high_rows[:, index])
        low = convert(int(left[node]), low_rows)
        high = convert(int(right[node]), high_rows)
        if low == high:
            return low
        if feature.is_boolean and 0.0 <= cut < 1.0:
            return Branch(feature, high, low)
        condition = ast.Compare(feature.node, [ast.LtE()], [ast.Constant(cut)])
        return Branch(Expression.of(condition), low, high)

    return DecisionTree(convert(0, rows))


def distil(
    samples: Sequence[Mapping[str, Any]],
    actions: Sequence[Hashable],
    *,
    features: Sequence[str],
    max_depth: int | None = None,
    min_samples_leaf: int = 1,
    test_fraction: float = 0.25,
    seed: int = 0,
    encoders: Mapping[str, Encoder] | None = None,
) -> Distillation:
    """Learn a tree that makes the decisions `actions` took in `samples` (e.g. a tabular
    policy, or logged decisions of a hand-coded module).

    The samples are shuffled with `seed` and split; CART is fitted on the training part and
    converted; `agreement` is the fraction of held-out samples on which the converted tree
    (interpreted on the raw samples, not sklearn) chooses the logged action.
    """
    from sklearn.tree import DecisionTreeClassifier

    if len(samples) != len(actions):
        raise ValueError(f"{len(samples)} samples but {len(actions)} actions")
    if not 0.0 < test_fraction < 1.0:
        raise ValueError(f"test_fraction must be in (0, 1), got {test_fraction}")
    n_test = round(len(samples) * test_fraction)
    if n_test < 1 or n_test >= len(samples):
        raise ValueError(f"{len(samples)} samples leave no training or no held-out sample")
    columns = expand_features(features, samples, encoders)
    matrix = feature_matrix(columns, samples)
    labels = list(dict.fromkeys(actions))
    codes = {label: index for index, label in enumerate(labels)}
    targets = np.array([codes[a] for a in actions])
    order = np.random.default_rng(seed).permutation(len(samples))
    test, train = order[:n_test], order[n_test:]
    estimator = DecisionTreeClassifier(
        max_depth=max_depth, min_samples_leaf=min_samples_leaf, random_state=seed
    )
    estimator.fit(matrix[train], targets[train])
    tree = from_sklearn(
        estimator,
        [c.text for c in columns],
        class_labels=[labels[int(c)] for c in estimator.classes_],
        rows=matrix[train],
    )
    return Distillation(
        tree=tree,
        agreement=_agreement(tree, samples, actions, test),
        train_agreement=_agreement(tree, samples, actions, train),
        n_train=len(train),
        n_test=len(test),
        features=tuple(c.text for c in columns),
    )


def _agreement(
    tree: DecisionTree,
    samples: Sequence[Mapping[str, Any]],
    actions: Sequence[Hashable],
    indices: np.ndarray[Any, np.dtype[np.int64]],
) -> float:
    same = sum(1 for i in indices.tolist() if tree.decide(samples[i]) == actions[i])
    return same / len(indices)


def _short_threshold(cut: float, below: Matrix, above: Matrix) -> float:
    """The shortest decimal in the middle half of the gap between the values that go left
    and those that go right (`cut` itself when a side is empty): same split, readable."""
    if below.size == 0 or above.size == 0:
        return cut
    low, high = float(below.max()), float(above.min())
    start, end = (low + cut) / 2, (cut + high) / 2
    for digits in range(-(_exponent(cut) + 1), 17):
        candidate = round(cut, digits)
        if start <= candidate < end:
            return candidate
    return cut


def _exponent(value: float) -> int:
    return 0 if value == 0 else max(0, math.floor(math.log10(abs(value))))


def _python(value: Any) -> Any:
    """A numpy scalar as the Python value it holds, so leaves hold plain labels."""
    return value.item() if isinstance(value, np.generic) else value
