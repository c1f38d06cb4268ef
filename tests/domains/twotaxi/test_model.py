"""Two taxis with independent rewards: exact joint values are the sum of the parts."""

import pytest

from taskhier.domains.taxi.model import optimal_mean_return
from taskhier.domains.twotaxi import solve_two_taxis


def test_joint_value_iteration_equals_the_sum_of_single_taxi_optima() -> None:
    solution = solve_two_taxis("dry")
    assert solution.joint.shape == (501, 501)
    assert solution.max_abs_gap == pytest.approx(0.0, abs=1e-9)
    assert solution.mean_start_return == pytest.approx(2 * optimal_mean_return("dry"))


def test_stochastic_variants_are_refused() -> None:
    with pytest.raises(ValueError, match="deterministic"):
        solve_two_taxis("rainy")
