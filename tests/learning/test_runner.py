"""Learners run their hierarchy in an engine of their own, and learn at its moments."""

from __future__ import annotations

from taskhier.core.actions import Primitive
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.fourroom.learning import fourroom_problem
from taskhier.domains.taxi import taxi_problem
from taskhier.execution.engine import Mode
from taskhier.execution.instance import Instance
from taskhier.learning import FlatQLearner, HierarchicalLearner, LearnedPolicy
from taskhier.learning.exploration import greedy_index
from taskhier.learning.graph import ActionRef, Call
from taskhier.learning.problem import Problem
from taskhier.learning.rates import Rate
from taskhier.learning.runner import Deciding, build_engine
from taskhier.learning.tables import UNTRIED, RowTable, known


def test_the_learner_engine_is_strict_and_the_modules_keep_their_policies() -> None:
    problem = taxi_problem("dry")
    before = {name: m.policy for name, m in problem.hierarchy.modules.items()}
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=0)
    assert learner.engine.mode is Mode.HIERARCHICAL
    for name, module in problem.hierarchy.modules.items():
        assert module.policy is before[name]
        assert isinstance(module.policy, LearnedPolicy)
    paths = {slot.inst.path for slot in learner.slots}
    assert paths == {"Root", "Root/Get", "Root/Put", "Root/Get/Navigate", "Root/Put/Navigate"}


def test_an_engine_built_with_deciding_policies_asks_them_and_not_the_module() -> None:
    move = Primitive("m", 1, name="move")
    own = Module("Go", inputs=("x",), actions=(move,), policy=lambda state: move)
    asked: list[str] = []

    def decide(inst: Instance) -> Primitive:
        asked.append(inst.path)
        return move

    engine = build_engine(Hierarchy(own, sensors=("x",)), {own: Deciding(decide)})
    assert engine.tick({"x": 0}) == {"m": 1}
    assert engine.tick({"x": 1}) == {"m": 1}
    assert asked == ["Go", "Go"]
    assert not isinstance(own.policy, Deciding)


def test_training_leaves_no_invocation_open_and_counts_every_step() -> None:
    problem = fourroom_problem("concurrent", "any")
    learner = HierarchicalLearner(problem, method="maxq", alpha=0.5, seed=3)
    total_steps = 0
    for _ in range(20):
        _, steps = learner.run_episode()
        total_steps += steps
        assert learner.open == [] and learner.owners == []
    assert total_steps == learner.steps > 0


def test_same_seed_same_tables_for_every_learner() -> None:
    def tables(make: object) -> list[dict[object, float]]:
        learner = make()  # type: ignore[operator]
        while learner.steps < 1500:
            learner.run_episode()
        return [dict(t.values) for t in learner.tables()]

    def maxq() -> HierarchicalLearner:
        return HierarchicalLearner(taxi_problem("dry"), method="maxq", alpha=0.5, seed=4)

    def flat() -> FlatQLearner:
        return FlatQLearner(taxi_problem("dry"), alpha=0.5, seed=4)

    assert tables(maxq) == tables(maxq)
    assert tables(flat) == tables(flat)


class Uncached(HierarchicalLearner):
    """The same learner computing every value afresh: the reference for the caches."""

    def _internal_values(self, call: Call, refs: list[ActionRef], state: object) -> list[float]:
        return [self._qvalue(call, r, state, True) for r in refs]

    def _value(self, call: Call) -> float:
        state = self._state(call.node)
        options = self._options(call, state)
        chosen = greedy_index([self._qvalue(call, r, state, True) for r in options])
        return known(self._qvalue(call, options[chosen], state, False))

    def _patch(self, call: Call, key: object, leaf: object) -> None:
        pass


def test_cached_values_give_the_tables_of_values_computed_afresh() -> None:
    def train(kind: type[HierarchicalLearner], problem: Problem) -> list[dict[object, float]]:
        learner = kind(problem, method="maxq", alpha=0.5, seed=6)
        while learner.steps < 2500:
            learner.run_episode()
        return [dict(t.values) for t in learner.tables()]

    assert train(HierarchicalLearner, taxi_problem("dry")) == train(Uncached, taxi_problem("dry"))
    made = fourroom_problem("concurrent", "all")
    assert train(HierarchicalLearner, made) == train(
        Uncached, fourroom_problem("concurrent", "all")
    )


def test_a_row_table_reads_and_writes_as_a_value_table() -> None:
    table = RowTable("Q", ["a", "b"], rate=Rate(0.5))
    assert table.update((1, "a"), 2.0) is True, "the first update sets the entry"
    assert table.update((1, "a"), 0.0) is True
    assert table.update((1, "a"), 1.0) is False
    assert table.get((1, "a")) == 1.0 and table.get((1, "b")) == UNTRIED and len(table) == 1
    copy = RowTable("Q", ["a", "b"])
    copy.load(table)
    assert copy.values == {(1, "a"): 1.0} and copy.visits == {(1, "a"): 3} and len(copy) == 1
    assert table.to_json()["entries"] == [[[1, "a"], 1.0, 3]]
