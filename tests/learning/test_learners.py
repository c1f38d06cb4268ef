"""Learners on tiny domains whose answers are known exactly (3-state chain, 2-room corridor)."""

from collections.abc import Callable
from typing import Any

import pytest

from taskhier import Engine, ExecutionError, Exit, Invoke, Module
from taskhier.domains.corridor import corridor_problem, optimal_return
from taskhier.domains.fourroom.learning import fourroom_problem, hierarchy_mean_return
from taskhier.domains.taxi import taxi_problem
from taskhier.domains.twoagent import exact_value, twoagent_problem
from taskhier.learning import (
    Boltzmann,
    EpsilonGreedy,
    FlatQLearner,
    HierarchicalLearner,
    LearnedPolicy,
    RunConfig,
    evaluate,
)
from taskhier.learning import train as train_seed
from taskhier.learning.checkpoint import digest, learner_state
from taskhier.learning.graph import Call, Context
from taskhier.learning.problem import Problem
from taskhier.learning.rates import Rate
from taskhier.learning.runner import Slot
from taskhier.learning.tables import LOOPING


def train(learner: HierarchicalLearner | FlatQLearner, episodes: int) -> None:
    for _ in range(episodes):
        learner.run_episode()


def test_flat_q_learns_the_exact_values_of_a_three_state_chain() -> None:
    problem = corridor_problem(length=3, door=None)
    learner = FlatQLearner(problem, alpha=0.5, exploration=EpsilonGreedy(0.5), seed=0)
    train(learner, 400)
    q = learner.table.values
    assert q[(0, "right")] == pytest.approx(-2.0, abs=1e-3)
    assert q[(1, "right")] == pytest.approx(-1.0, abs=1e-3)
    assert q[(0, "left")] == pytest.approx(-3.0, abs=1e-3), "bumping the wall costs a step"
    assert evaluate(problem, flat=True).mean == pytest.approx(-1.5)


@pytest.mark.parametrize("method", ["maxq", "smdp"])
def test_hierarchical_learners_solve_the_two_room_corridor(method: str) -> None:
    problem = corridor_problem(length=6, door=3)
    learner = HierarchicalLearner(problem, method=method, alpha=0.5, seed=1)
    train(learner, 300)
    for mode in ("polling", "hierarchical"):
        result = evaluate(problem, mode=mode)
        assert result.exact and result.mean == pytest.approx(problem.optimum), mode


def test_maxq_decomposed_values_equal_the_exact_values() -> None:
    problem = corridor_problem(length=6, door=3)
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=2)
    train(learner, 400)
    for cell in range(5):
        value = learner.value(learner.root, Context(), {"cell": cell})
        assert value == pytest.approx(optimal_return(6, cell), abs=1e-2), cell
    walk = learner.nodes["Walk"]
    to_door = walk_context(learner, "door")
    assert learner.value(walk, to_door, {"cell": 0}) == pytest.approx(-3.0, abs=1e-2)


def walk_context(learner: HierarchicalLearner, target: str) -> Context:
    for ref in learner.root.actions:
        if ("target", target) in ref.context.params:
            return ref.context
    raise AssertionError(target)


def test_abstraction_and_method_change_the_number_of_stored_values() -> None:
    problem = corridor_problem(length=6, door=3)
    maxq = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=0)
    train(maxq, 50)
    flat = FlatQLearner(corridor_problem(length=6, door=3), alpha=0.5, seed=0)
    train(flat, 50)
    assert sum(flat.stored_values().values()) == 10, "5 non-terminal cells × 2 actions"
    assert set(maxq.stored_values()) == {"C[Root]", "C[Walk]", "V[Walk]"}


def test_hand_coded_and_learned_modules_mix_in_one_hierarchy() -> None:
    problem = corridor_problem(length=6, door=3)
    walk = problem.hierarchy.modules["Walk"]
    straight = Invoke(walk, walk_goal(problem), target="end")
    root = Module("Root", inputs=("cell",), actions=(straight,), doc="always walk to the end")
    mixed = corridor_problem(length=6, door=3, root=root)
    assert not isinstance(mixed.hierarchy.root.policy, LearnedPolicy)
    learner = HierarchicalLearner(mixed, method="maxq", alpha=0.5, seed=3)
    train(learner, 300)
    assert evaluate(mixed).mean == pytest.approx(mixed.optimum)
    assert learner.value(learner.root, Context(), {"cell": 1}) == pytest.approx(-4.0, abs=1e-2)


def walk_goal(problem: object) -> Exit:
    return Exit(lambda c: c == 5)


def test_boltzmann_cools_each_module_when_its_subtask_ends() -> None:
    schedule = Boltzmann(initial=10.0, decay=0.5, minimum=1.0)
    problem = corridor_problem(length=6, door=3)
    learner = HierarchicalLearner(problem, method="maxq", exploration=schedule, seed=0)
    train(learner, 3)
    assert schedule.temperature("Walk") < schedule.temperature("Root") <= 10.0
    assert schedule.temperature("Walk") >= 1.0
    for _ in range(20):
        schedule.subtask_ended("Root")
    assert schedule.temperature("Root") == 1.0


def test_bad_settings_are_rejected() -> None:
    problem = corridor_problem()
    with pytest.raises(ValueError, match="method must be one of"):
        HierarchicalLearner(problem, method="sarsa")
    with pytest.raises(ValueError, match="alpha"):
        HierarchicalLearner(problem, alpha=0.0)
    with pytest.raises(ValueError, match="epsilon"):
        EpsilonGreedy(1.5)


def test_an_unbound_learned_policy_explains_itself() -> None:
    problem = corridor_problem(length=3, door=None)
    engine = Engine(problem.hierarchy)
    with pytest.raises(ExecutionError, match="no learner has been bound"):
        engine.tick({"cell": 0})


def test_a_move_into_a_wall_is_a_known_self_loop_and_never_greedy() -> None:
    problem = corridor_problem(length=3, door=None)
    flat = FlatQLearner(problem, alpha=0.5, exploration=EpsilonGreedy(0.5), seed=0)
    train(flat, 200)
    left = [a.name for a in flat.actions].index("left")
    assert flat.loops[(0, left)] is True and flat.loops[(1, left)] is False
    assert flat.greedy(None, Context(), {"cell": 0}).name == "right"
    for state, ranked in flat.masked.items():
        values = flat.table.peek(state)
        loops = [flat.loops.get((state, i)) for i in range(len(values))]
        expected = [LOOPING if f else v for f, v in zip(loops, values, strict=True)]
        assert any(loops) and ranked == expected, "ranked values kept in step"
    maxq = HierarchicalLearner(corridor_problem(length=6, door=3), alpha=0.5, seed=2)
    train(maxq, 200)
    walls = {key for (module, key), flag in maxq.loops.items() if flag}
    assert walls and all(key[0] == 0 and key[-1] == "left" for key in walls), walls


def test_continue_is_learned_as_itself_and_reaches_its_own_exact_best() -> None:
    """Under CONTINUE the House decides again when a child exits, the other child keeps
    running (so the House keeps its ⊗), and the exited one is invoked again. (Seed 1 is
    within 0.1 by 8 k steps; seed 0, the slowest of ten, only from 44 k: BENCHMARKS.md.)"""
    curves = {}
    for scheme in ("any", "continue"):
        config = RunConfig(
            "fourroom",
            f"concurrent-{scheme}",
            "maxq",
            steps=16_000,
            eval_every=4_000,
            execution="strict",
        )
        curves[scheme] = train_seed(config, fourroom_problem("concurrent", scheme), seed=1).curve
    best = hierarchy_mean_return("concurrent-continue")
    assert curves["continue"] != curves["any"], "CONTINUE is not ANY"
    assert all(value <= best + 1e-9 for _, value in curves["continue"])
    assert curves["continue"][-1][1] >= best - 0.1, curves["continue"]


def test_a_concurrent_action_over_abstract_children_learns_the_exact_joint_values() -> None:
    """Each agent of the ⊗ acts through a learned walk of its own, which learns from its
    agent's reward channel: the ⊗ value is still the exact joint optimum."""
    problem = twoagent_problem(4, 3, abstract=True)
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=0)
    train(learner, 800)
    concurrent = learner.root.actions[0]
    for a, b in problem.starts:
        joint = learner.action_value(learner.root, Context(), concurrent, {"a": a, "b": b}, True)
        assert joint == pytest.approx(exact_value(4, 3, a, b), abs=1e-6), (a, b)
    assert evaluate(problem).mean == pytest.approx(problem.optimum)
    assert {"C[WalkA]", "C[WalkB]", "V[WalkA]"} <= set(learner.stored_values())


@pytest.mark.parametrize(
    "make",
    [
        lambda: taxi_problem("dry"),
        lambda: taxi_problem("rainy-fickle"),
        lambda: fourroom_problem("concurrent", "all"),
        lambda: fourroom_problem("concurrent", "continue"),
        lambda: fourroom_problem("sequential"),
    ],
    ids=["taxi-dry", "taxi-rainy-fickle", "fourroom-all", "fourroom-continue", "sequential"],
)
def test_the_inline_leaf_step_and_patched_values_learn_what_the_generic_path_does(
    make: Callable[[], Problem],
) -> None:
    """`_decide_leaf` and `_repatch` only save work: a learner without them (every decision
    through `settle`, kept values recomputed after every update) learns the same, bit for
    bit (returns, tables, visits, self-loops, generators)."""
    fast, slow = (HierarchicalLearner(make(), rate=Rate(1.0, "visits", 10), seed=3) for _ in "ab")
    taken = {"leaf": 0, "patch": 0}
    leaf, patch = fast._decide_leaf, fast._repatch

    def counted_leaf(slot: Slot, state: Any) -> Any:
        taken["leaf"] += 1
        return leaf(slot, state)

    def counted_patch(call: Call, updated: set[Any], state: Any) -> None:
        taken["patch"] += 1
        patch(call, updated, state)

    def recompute(call: Call, updated: set[Any], state: Any) -> None:
        call.values_version = -1

    fast._decide_leaf = counted_leaf  # type: ignore[method-assign]
    fast._repatch = counted_patch  # type: ignore[method-assign]
    slow._repatch = recompute  # type: ignore[method-assign]
    for node in slow.nodes.values():
        node.store.quick = False
    returns = [[learner.run_episode() for _ in range(150)] for learner in (fast, slow)]
    assert returns[0] == returns[1]
    assert digest(learner_state(fast)) == digest(learner_state(slow))
    assert taken["patch"] > 0
    if fast.problem.name.startswith("taxi"):
        assert taken["leaf"] > 0


class _Picking(EpsilonGreedy):
    """ε-greedy through its own `pick`, as flat Q takes any exploration but ε-greedy."""


@pytest.mark.parametrize("variant", ["dry", "rainy-fickle"])
def test_flat_q_inline_epsilon_greedy_learns_what_its_pick_does(variant: str) -> None:
    inline, picking = (
        FlatQLearner(taxi_problem(variant), rate=Rate(1.0, "visits", 10), exploration=e, seed=2)
        for e in (EpsilonGreedy(0.1), _Picking(0.1))
    )
    returns = [[learner.run_episode() for _ in range(150)] for learner in (inline, picking)]
    assert returns[0] == returns[1]
    assert digest(learner_state(inline)) == digest(learner_state(picking))
