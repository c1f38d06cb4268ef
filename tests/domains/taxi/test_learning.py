"""Dietterich's hierarchy on Gymnasium's Taxi-v4: it learns the exact optimum."""

from dataclasses import replace

import pytest

from taskhier.domains.taxi import build_taxi, taxi_problem
from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, decode, start_states, variant
from taskhier.domains.taxi.model import optimal_mean_return, optimal_policy, policy_return
from taskhier.learning import HierarchicalLearner, RunConfig, evaluate, train
from taskhier.learning.rates import Rate


def test_maxq_with_abstraction_reaches_the_dry_optimum() -> None:
    problem = taxi_problem("dry")
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=1)
    while learner.steps < 30_000:
        learner.run_episode()
    result = evaluate(problem, mode="polling")
    assert result.exact
    assert result.mean == pytest.approx(optimal_mean_return("dry"), abs=0.1)
    assert sum(learner.stored_values().values()) < 600, "abstraction keeps tables small"


def test_maxq_on_the_default_schedule_stays_at_the_dry_optimum_once_there() -> None:
    config = RunConfig("taxi", "dry", "maxq", steps=30_000, eval_every=3_000)
    run = train(config, taxi_problem("dry"), seed=2)
    optimum = optimal_mean_return("dry")
    since = run.stays_within(optimum, 0.1)
    assert since is not None and since <= 15_000, run.curve
    assert all(value == pytest.approx(optimum) for steps, value in run.curve if steps >= since)


def test_the_hierarchy_matches_dietterichs() -> None:
    h = build_taxi()
    assert set(h.modules) == {"Root", "Get", "Put", "Navigate"}
    assert [a.name for a in h.modules["Get"].actions][-1] == "pickup"
    assert len(h.modules["Put"].actions) == 5


def test_dietterich_rules_rewrite_putdown() -> None:
    env = variant("dietterich").make()
    taxi = env.unwrapped
    row, col = LANDMARKS[1]
    delivering = ((row * 5 + col) * 5 + IN_TAXI) * 4 + 1
    assert taxi.P[delivering][5] == [(1.0, ((row * 5 + col) * 5 + 1) * 4 + 1, 19, True)]
    wrong = ((row * 5 + col) * 5 + IN_TAXI) * 4 + 2
    assert taxi.P[wrong][5] == [(1.0, wrong, -10, False)]


def test_three_hundred_start_states() -> None:
    starts = start_states()
    assert len(starts) == 300
    assert all(decode(s)[2] != decode(s)[3] for s in starts)


@pytest.mark.parametrize("name", ["dry", "rainy-fickle"])
def test_a_polling_policy_is_evaluated_exactly_on_the_model(name: str) -> None:
    problem = taxi_problem(name)
    learner = HierarchicalLearner(problem, method="maxq", rate=Rate(1.0, "visits", 10), seed=3)
    while learner.steps < 20_000:
        learner.run_episode()
    exact = evaluate(problem, mode="polling")
    assert exact.exact and exact.episodes == 0
    sampled = evaluate(replace(problem, exact_return=None), mode="polling", repeats=4)
    if name == "dry":
        assert sampled.exact and sampled.mean == pytest.approx(exact.mean)
    else:
        error = 3 * sampled.stdev / sampled.episodes**0.5
        assert abs(sampled.mean - exact.mean) < error, (sampled.mean, exact.mean)


def test_the_optimal_policy_earns_the_optimum_within_the_time_limit() -> None:
    assert policy_return("dry", optimal_policy("dry").tolist()) == pytest.approx(
        optimal_mean_return("dry")
    )
    with pytest.raises(ValueError, match="a taxi policy gives 500 actions, got 3"):
        policy_return("dry", [0, 1, 2])


def test_dietterichs_fickle_taxi_is_rainy_fickle_with_his_rewards() -> None:
    fickle = variant("dietterich-fickle")
    assert fickle.is_rainy and fickle.fickle_passenger and fickle.dietterich_rules
    assert optimal_mean_return("dietterich-fickle") == pytest.approx(
        optimal_mean_return("rainy-fickle") - 1.0
    ), "the optimal policy never puts down illegally, and each delivery nets one less"


def test_the_only_move_into_y_stays_open_under_rain() -> None:
    """Under rain south from (3, 0), the only way into Y, stays put one time in five; that
    outcome may flag it a self-loop, and the first time it reaches Y (ending Navigate) must
    clear the flag, or no greedy taxi ever reaches Y again (issue 13)."""
    problem = taxi_problem("rainy")
    learner = HierarchicalLearner(problem, method="maxq", rate=Rate(1.0, "visits", 10), seed=0)
    while learner.steps < 20_000:
        learner.run_episode()
    into_y = ("Navigate", (3, 0, (("target", 2), ("goal", ("at_Y", None))), "south"))
    assert learner.loops.get(into_y) is False
    assert evaluate(problem, mode="polling").mean == pytest.approx(
        optimal_mean_return("rainy"), abs=0.3
    )


def test_maxq_learns_dietterichs_fickle_taxi() -> None:
    config = RunConfig("taxi", "dietterich-fickle", "maxq", steps=30_000, eval_every=30_000)
    run = train(config, taxi_problem("dietterich-fickle"), seed=1)
    assert run.curve[-1][1] == pytest.approx(optimal_mean_return("dietterich-fickle"), abs=0.3)
