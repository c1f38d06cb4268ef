"""The taxi hierarchy executed strictly, exactly: its best return on observations, and the
return of a learned policy, against episodes run in the engine."""

import pytest

from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.model import optimal_mean_return
from taskhier.domains.taxi.strict import strict_optimum, strict_policy_return
from taskhier.learning import HierarchicalLearner, evaluate


def test_the_best_strict_execution_is_the_optimum_unless_the_passenger_is_fickle() -> None:
    for name in ("dry", "rainy", "dietterich"):
        assert strict_optimum(name) == pytest.approx(optimal_mean_return(name), abs=1e-6), name
    assert 0 < strict_optimum("rainy-fickle") < optimal_mean_return("rainy-fickle") - 1.0


def test_modules_that_cannot_see_the_fickle_phase_cannot_aim_for_the_new_destination() -> None:
    """A DP that knew the hidden phase would reach 2.93 on rainy-fickle (Put heads for the
    redrawn destination before it is drawn); on observations the best is 1.32."""
    assert strict_optimum("rainy-fickle") == pytest.approx(1.3218, abs=1e-3)
    assert strict_optimum("dietterich-fickle") == pytest.approx(
        strict_optimum("rainy-fickle") - 1.0, abs=1e-6
    ), "his rewards cost each delivery one more, and the best policy never puts down illegally"


def test_a_learned_taxi_executed_strictly_returns_what_its_episodes_return() -> None:
    problem = taxi_problem("rainy-fickle")
    learner = HierarchicalLearner(problem, method="maxq", seed=3)
    while learner.steps < 20_000:
        learner.run_episode()
    exact = strict_policy_return("rainy-fickle", problem)
    assert exact <= strict_optimum("rainy-fickle") + 1e-9
    run = evaluate(problem, mode="hierarchical", repeats=10, seed=7)
    error = run.stdev / run.episodes**0.5
    assert abs(run.mean - exact) < 4 * error, (run.mean, exact, error)


def test_a_converged_dry_taxi_executed_strictly_is_exactly_optimal() -> None:
    problem = taxi_problem("dry")
    learner = HierarchicalLearner(problem, method="maxq", seed=1)
    while learner.steps < 30_000:
        learner.run_episode()
    returns = [strict_policy_return("dry", problem), evaluate(problem, mode="hierarchical").mean]
    assert returns == pytest.approx([optimal_mean_return("dry")] * 2)


def test_an_untrained_taxi_is_refused() -> None:
    with pytest.raises(ValueError, match="no learner bound"):
        strict_policy_return("dry", taxi_problem("dry"))
