"""The four-room house learned with concurrent X ⊗ Y actions."""

import pytest

from taskhier.core.actions import Invoke
from taskhier.domains.fourroom.learning import (
    fourroom_problem,
    hierarchy_mean_return,
    hierarchy_values,
    optimal_mean_return,
    optimal_values,
)
from taskhier.domains.fourroom.run import run_episode
from taskhier.learning import HierarchicalLearner, evaluate
from taskhier.learning.experiment import RunConfig, build_learner
from taskhier.learning.graph import Context


def test_exact_values_match_the_hand_coded_route() -> None:
    values = optimal_values()
    assert values[2, 9] == -1.0 and values[9, 0] <= -9.0
    assert optimal_mean_return() == pytest.approx(sum(values.values()) / 100)
    within = hierarchy_values("all")
    for cell in [(9, 0), (0, 0), (9, 9), (0, 5)]:
        steps = run_episode(cell, scheme="all").steps
        assert within[cell] >= -steps, "the hierarchy's best is at least the hand-coded route"
        assert within[cell] <= values[cell], "and never beats joint moves"


def test_maxq_learns_which_concurrent_goal_to_choose() -> None:
    problem = fourroom_problem("concurrent", "all")
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=0)
    while learner.steps < 15_000:
        learner.run_episode()
    best = sum(hierarchy_values("all").values()) / 100
    result = evaluate(problem, mode="hierarchical")
    assert result.mean >= best - 0.5
    assert learner.stored_values()["C[House]"] <= 4 * 3 * 2, "keyed by room under ALL"


def test_each_hierarchy_has_its_own_best_below_the_joint_move_optimum() -> None:
    flat = optimal_mean_return()
    best = {v: hierarchy_mean_return(v) for v in ("concurrent-all", "concurrent-any", "sequential")}
    assert best["sequential"] < best["concurrent-all"] < flat
    assert best["concurrent-any"] <= flat
    assert best["concurrent-all"] == pytest.approx(sum(hierarchy_values("all").values()) / 100)
    with pytest.raises(ValueError, match="unknown fourroom variant 'diagonal'"):
        hierarchy_mean_return("diagonal")


def test_a_learned_sequential_house_never_beats_its_hierarchy_best() -> None:
    problem = fourroom_problem("sequential")
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=1)
    best = hierarchy_mean_return("sequential")
    for _ in range(4):
        for _ in range(50):
            learner.run_episode()
        assert evaluate(problem).mean <= best + 1e-9


def test_a_parent_values_a_child_by_what_the_child_will_do_not_its_best_shortcut() -> None:
    """Y(9) at y = 5 could end in one step by leaving its half, which its pseudo-reward
    forbids it: Y walks to 9 (4 steps and its exit), so that is what the House must count,
    not the −2 of the shortcut (which kept seed 2's sequential house 0.15 below its DP)."""
    problem = fourroom_problem("sequential")
    config = RunConfig("fourroom", "sequential", "maxq", steps=40_000, execution="strict")
    learner = build_learner(config, problem, seed=2)
    assert isinstance(learner, HierarchicalLearner)
    while learner.steps < config.steps:
        learner.run_episode()
    y_axis = learner.nodes["Y"]
    up_and_out = next(a for a in problem.hierarchy.root.actions if a.name == "Y(9|out, up@9)")
    assert isinstance(up_and_out, Invoke)
    seen = learner.value(y_axis, Context.of(up_and_out), {"x": 2, "y": 5})
    assert seen == pytest.approx(-5.0), "four steps up and the exit, not one step out"
    best = hierarchy_mean_return("sequential")
    assert evaluate(problem, mode="hierarchical").mean == pytest.approx(best, abs=0.05)


def test_a_move_out_through_a_doorway_is_not_learned_as_a_shortcut() -> None:
    """Y's state is its y alone, and 'up' at y = 4 leaves its half through the doorway at
    x = 7 (its goal 'out of the half' then holds, and its exit follows). Read from the
    untried exit as worth 0, that made 'up' Y(2)'s greedy move at every x, and at x = 5 it
    stays put: seed 5's strict house looped there to the time limit at 62 k steps."""
    problem = fourroom_problem("sequential")
    config = RunConfig("fourroom", "sequential", "maxq", steps=62_000, execution="strict")
    learner = build_learner(config, problem, seed=5)
    while learner.steps < config.steps:
        learner.run_episode()
    best = hierarchy_mean_return("sequential")
    assert evaluate(problem, mode="hierarchical").mean == pytest.approx(best)
