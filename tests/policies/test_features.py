"""Features for learning: expressions, and categorical variables as readable indicators."""

from typing import Any

import numpy as np
import pytest

from taskhier.policies import Expression, OneHot
from taskhier.policies.features import expand_features, feature_matrix

SAMPLES: list[dict[str, Any]] = [
    {"role": None, "last_role": "striker", "d": 1.5, "flag": True},
    {"role": "supporter", "last_role": "supporter", "d": -2, "flag": False},
]


def test_categorical_variables_become_indicator_conditions() -> None:
    features = expand_features(["role", "last_role", "d", "flag", "d * 2"], SAMPLES, None)
    assert [f.text for f in features] == [
        "role is None",
        "role == 'supporter'",
        "last_role == 'striker'",
        "last_role == 'supporter'",
        "d",
        "flag",
        "d * 2",
    ]
    matrix = feature_matrix(features, SAMPLES)
    assert matrix.dtype == np.float64
    assert matrix.tolist() == [[1, 0, 1, 0, 1.5, 1, 3.0], [0, 1, 0, 1, -2, 0, -4]]


def test_an_encoder_fixes_the_categories() -> None:
    encoders = {"role": OneHot(["striker", "supporter", None, "striker"])}
    features = expand_features(["role"], SAMPLES, encoders)
    assert features == (
        Expression("role == 'striker'"),
        Expression("role == 'supporter'"),
        Expression("role is None"),
    )
    assert repr(encoders["role"]) == "OneHot(['striker', 'supporter', None])"
    assert OneHot([True]).features("flag") == ("flag is True",)


def test_feature_errors_are_explained() -> None:
    with pytest.raises(ValueError, match="not among the features"):
        expand_features(["d"], SAMPLES, {"role": OneHot(["a"])})
    with pytest.raises(ValueError, match="'x' is missing from a sample"):
        expand_features(["x"], SAMPLES, None)
    with pytest.raises(ValueError, match="feature 'd \\* 0 \\* INF' is NaN in sample 0"):
        feature_matrix((Expression("d * 0 * INF"),), [{"d": 1.0, "INF": float("inf")}])
    with pytest.raises(ValueError, match="feature 'last_role' is 'striker' in sample 0"):
        feature_matrix((Expression("last_role"),), SAMPLES)
    with pytest.raises(ValueError, match="is not a literal"):
        OneHot([("a", 1)])
    with pytest.raises(ValueError, match="at least one category"):
        OneHot([])
