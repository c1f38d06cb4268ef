"""Experiments: curves over seeds, steps to near-optimality, summaries."""

import pytest

from taskhier.domains.corridor import corridor_problem
from taskhier.learning import RunConfig, Summary, train
from taskhier.learning.experiment import RunResult
from taskhier.learning.rates import Rate


def test_curves_are_recorded_at_shared_steps_and_summarised() -> None:
    config = RunConfig(
        domain="corridor", variant="6", method="maxq", steps=600, eval_every=200, alpha=0.5
    )
    runs = [train(config, corridor_problem(6, 3), seed) for seed in range(3)]
    for run in runs:
        assert [s for s, _ in run.curve] == [0, 200, 400, 600]
        assert run.done and run.steps >= 600 and run.steps_per_second > 0
    summary = Summary(config, runs, optimum=-3.0).to_json()
    assert summary["final_return"] == pytest.approx(-3.0)
    assert summary["steps_to_within_0.1"] is not None
    assert summary["seeds_within_0.1"] == 3
    assert summary["stored_values"] > 0


def test_first_within_finds_the_first_near_optimal_evaluation() -> None:
    run = RunResult(seed=0, curve=[(0, -10.0), (100, -3.4), (200, -3.05), (300, -3.0)])
    assert run.first_within(-3.0, 0.5) == 100
    assert run.first_within(-3.0, 0.1) == 200
    assert run.first_within(-3.0, 0.0) == 300
    assert run.first_within(0.0, 0.1) is None


def test_configurations_are_validated() -> None:
    with pytest.raises(ValueError, match="method"):
        RunConfig(domain="taxi", variant="dry", method="td")
    with pytest.raises(ValueError, match="execution"):
        RunConfig(domain="taxi", variant="dry", method="maxq", execution="lazy")


def test_stays_within_counts_from_the_last_fall_out_of_the_band() -> None:
    curve = [(0, -10.0), (100, -3.0), (200, -4.0), (300, -3.05), (400, -3.0)]
    run = RunResult(seed=0, curve=curve)
    assert run.first_within(-3.0, 0.1) == 100
    assert run.stays_within(-3.0, 0.1) == 300, "it fell out at 200"
    assert run.stays_within(-3.0, 2.0) == 100
    assert RunResult(seed=0, curve=[*curve, (500, -5.0)]).stays_within(-3.0, 0.1) is None


def test_a_summary_reports_staying_beside_first_reaching() -> None:
    config = RunConfig(domain="corridor", variant="6", method="maxq", steps=200, eval_every=100)
    runs = [
        RunResult(seed=0, curve=[(0, -9.0), (100, -3.0), (200, -3.0)]),
        RunResult(seed=1, curve=[(0, -3.0), (100, -9.0), (200, -3.0)]),
        RunResult(seed=2, curve=[(0, -3.0), (100, -3.0), (200, -9.0)]),
    ]
    data = Summary(config, runs, optimum=-3.0).to_json()
    assert data["steps_to_within_0.1"] == 0.0 and data["seeds_within_0.1"] == 3
    assert data["steps_to_stay_within_0.1"] == 150.0 and data["seeds_staying_within_0.1"] == 2


def test_the_default_schedule_decays_with_visits() -> None:
    config = RunConfig(domain="taxi", variant="dry", method="maxq")
    assert config.make_rate() == Rate(1.0, "visits", visits=10.0)
    with pytest.raises(ValueError, match="minimum rate"):
        RunConfig(domain="taxi", variant="dry", method="maxq", alpha=0.1, alpha_min=0.2)
