"""Dietterich's hierarchy on Gymnasium's Taxi-v4: it learns the exact optimum."""

import pytest

from taskhier.domains.taxi import build_taxi, taxi_problem
from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, decode, start_states, variant
from taskhier.domains.taxi.model import optimal_mean_return
from taskhier.learning import HierarchicalLearner, RunConfig, evaluate, train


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
