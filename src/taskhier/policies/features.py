"""Features for learning a tree: expressions over the samples' variables, evaluated to numbers.

A feature is any expression of the condition language, e.g. "ball_dist" or
"ball_dist - other_dist". A categorical variable (strings, None) is one-hot encoded as one
indicator expression per category, "last_role == 'striker'" or "role is None", so that the
learned conditions stay readable and the hot path reads the raw variable: no encoding step
is needed when the tree decides.
"""

from __future__ import annotations

import ast
import math
import numbers
from collections.abc import Hashable, Iterable, Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from taskhier.policies.expr import Expression

_CATEGORY_TYPES = (str, int, float, bool, type(None))


class Encoder(Protocol):
    """Turns one variable into the feature expressions that stand for it."""

    def features(self, variable: str) -> Sequence[str]: ...


class OneHot:
    """One indicator feature per category: `v == 'a'` for a value, `v is None` for None."""

    __slots__ = ("categories",)

    def __init__(self, categories: Iterable[Hashable]) -> None:
        self.categories = tuple(dict.fromkeys(categories))
        for category in self.categories:
            if type(category) not in _CATEGORY_TYPES:
                raise ValueError(
                    f"OneHot: category {category!r} is not a literal (str, int, float, bool, "
                    "None), so no condition can name it"
                )
        if not self.categories:
            raise ValueError("OneHot needs at least one category")

    def features(self, variable: str) -> tuple[str, ...]:
        """The indicator expressions for `variable`."""
        return tuple(
            f"{variable} is {c!r}" if c is None or isinstance(c, bool) else f"{variable} == {c!r}"
            for c in self.categories
        )

    def __repr__(self) -> str:
        return f"OneHot({list(self.categories)!r})"


def expand_features(
    features: Sequence[str],
    samples: Sequence[Mapping[str, Any]],
    encoders: Mapping[str, Encoder] | None,
) -> tuple[Expression, ...]:
    """The feature expressions: a variable with an encoder, or a plain variable whose sample
    values are not all numbers, becomes its encoder's indicators (categories sorted)."""
    encoders = encoders or {}
    unknown = sorted(set(encoders) - set(features))
    if unknown:
        raise ValueError(f"encoders for {unknown!r}, which are not among the features")
    expanded: list[Expression] = []
    for feature in features:
        expression = Expression(feature)
        encoder = encoders.get(feature)
        if encoder is None and isinstance(expression.node, ast.Name):
            values = _column(feature, samples)
            if not all(_is_number(v) for v in values):
                encoder = OneHot(sorted(set(values), key=_category_order))
        if encoder is None:
            expanded.append(expression)
        else:
            expanded.extend(Expression(text) for text in encoder.features(feature))
    return tuple(dict.fromkeys(expanded))


def feature_matrix(
    features: Sequence[Expression], samples: Sequence[Mapping[str, Any]]
) -> np.ndarray[Any, np.dtype[np.float64]]:
    """One row per sample, one float column per feature (True is 1.0); NaN is refused."""
    matrix = np.empty((len(samples), len(features)), dtype=np.float64)
    for row, sample in enumerate(samples):
        for column, feature in enumerate(features):
            value = feature.evaluate(sample, {})
            if not _is_number(value):
                raise ValueError(
                    f"feature {feature.text!r} is {value!r} in sample {row}, not a number; "
                    "give the variable an encoder (e.g. OneHot) or change the feature"
                )
            if math.isnan(value):
                raise ValueError(
                    f"feature {feature.text!r} is NaN in sample {row}: missing values cannot "
                    "be learned (a NaN fails every comparison of the converted tree)"
                )
            matrix[row, column] = value
    return matrix


def _column(variable: str, samples: Sequence[Mapping[str, Any]]) -> list[Any]:
    try:
        return [sample[variable] for sample in samples]
    except KeyError:
        raise ValueError(f"feature variable {variable!r} is missing from a sample") from None


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real)


def _category_order(value: Any) -> tuple[bool, str, str]:
    return (value is not None, type(value).__name__, repr(value))
