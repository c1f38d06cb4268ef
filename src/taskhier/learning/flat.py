"""Flat Q-learning over the primitive actions and the whole state: the baseline.

The flat module runs in an engine of its own like any hierarchy: its policy learns from the
last step (Q(s, a) towards r + γ max Q(s', ·)) each time it decides, then explores.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from taskhier.core.hierarchy import Hierarchy
from taskhier.execution.instance import Instance
from taskhier.learning.exploration import (
    EpsilonGreedy,
    Exploration,
    epsilon_greedy_index,
    greedy_index,
)
from taskhier.learning.graph import ActionRef, Context, compile_graph, is_learned
from taskhier.learning.problem import Problem
from taskhier.learning.rates import TABLED, Rate
from taskhier.learning.runner import Deciding, build_engine
from taskhier.learning.tables import (
    LOOPING,
    UNTRIED_LIMIT,
    RowTable,
    ValueTable,
    stays_a_loop,
)


class FlatQLearner:
    """One table Q(s, a) over the problem's flat module (all sensors, all primitives);
    `alpha` is the learning rate, or `rate` its schedule per entry visit."""

    method = "flat"

    def __init__(
        self,
        problem: Problem,
        *,
        alpha: float = 0.25,
        exploration: Exploration | None = None,
        seed: int = 0,
        rate: Rate | None = None,
    ) -> None:
        if problem.flat is None:
            raise ValueError(f"problem {problem.name!r} has no flat module for flat Q-learning")
        self.rate = rate = rate or Rate(alpha)
        self.problem = problem
        self.alpha = rate.alpha
        self.gamma = problem.gamma
        self.exploration: Exploration = exploration or EpsilonGreedy(0.1)
        self.rng = np.random.default_rng(seed)
        hierarchy = Hierarchy(problem.flat, sensors=problem.hierarchy.sensors)
        self.nodes = compile_graph(hierarchy, is_learned)
        self.node = self.nodes[problem.flat.name]
        self.actions = [a for a in self.node.actions if a.primitive]
        if len(self.actions) != len(self.node.actions):
            raise ValueError(
                f"flat module {problem.flat.name!r} may only take primitive or joint primitive "
                "actions"
            )
        self.table = RowTable("Q[flat]", [a.name for a in self.actions], rate=rate)
        self.commands = [a.action for a in self.actions]
        self.engine = build_engine(hierarchy, {problem.flat: Deciding(self.decide)})
        self.env = problem.make_env()
        self.env_seed = seed
        self.steps = 0
        self.episodes = 0
        self._last: tuple[list[float], list[int], int, Any] | None = None
        self._before: Any = None
        self.loops: dict[tuple[Any, int], bool] = {}
        self.masked: dict[Any, list[float]] = {}
        self._reward = 0.0
        self._flushing = False
        policy = problem.flat.policy
        if is_learned(problem.flat):
            policy.bind(self, self.node)  # type: ignore[union-attr]

    def decide(self, inst: Instance) -> Any:
        """Learn from the last step, then pick the next action in the instance's state.

        The update (`RowTable.learn`) and ε-greedy's pick (`EpsilonGreedy.pick`) are
        written out here, on the path of every step: the same arithmetic and the same
        draws in the same order."""
        state = inst.state
        table = self.table
        found = table.rows.get(state)
        values, visits = table.row(state) if found is None else found
        last = self._last
        masked = self.masked
        if last is None:
            ranked = masked.get(state, values)
        else:
            was_values, was_visits, i, before = last
            if self.loops.get((before, i)) is not False:
                self._note_loop(i, state)
            ranked = masked.get(state, values)
            top = max(ranked)
            target = self._reward + self.gamma * (0.0 if top <= UNTRIED_LIMIT else top)
            n = was_visits[i] = was_visits[i] + 1
            if n == 1:
                table.written += 1
                was_values[i] = target
            else:
                rate = table.rates[n] if n < TABLED else table.rate(n)
                was_values[i] += rate * (target - was_values[i])
            self._last = None
        exploration = self.exploration
        if self._flushing:
            index = greedy_index(ranked)
        elif type(exploration) is EpsilonGreedy:
            index = epsilon_greedy_index(ranked, exploration.epsilon, self.rng)
            self._last = (values, visits, index, state)
        else:
            index = exploration.pick("flat", ranked, self.rng)
            self._last = (values, visits, index, state)
        if last is not None:  # `_unmask`, inline on the hot path
            stale = masked.get(last[3])
            if stale is not None and not self.loops.get((last[3], last[2])):
                stale[last[2]] = last[0][last[2]]
        self._before = state
        return self.commands[index]

    def _ranked(self, state: Any, values: list[float]) -> list[float]:
        """The state's values with its known self-loops ranked last (`tables.LOOPING`)."""
        return self.masked.get(state, values)

    def _mask(self, state: Any) -> None:
        """Keep the state's ranked values (its values with its known self-loops as
        `tables.LOOPING`) while it has a known self-loop, so that deciding reads them
        without building them."""
        loops = self.loops
        values = self.table.peek(state)
        if any(loops.get((state, i)) for i in range(len(values))):
            self.masked[state] = [
                LOOPING if loops.get((state, i)) else v for i, v in enumerate(values)
            ]
        else:
            self.masked.pop(state, None)

    def _unmask(self, last: tuple[list[float], list[int], int, Any]) -> None:
        """Carry the last update into its state's ranked values (after the choice made with
        them, which saw the values before it, as a copy made before it would)."""
        ranked = self.masked.get(last[3])
        if ranked is not None and not self.loops.get((last[3], last[2])):
            ranked[last[2]] = last[0][last[2]]

    def _note_loop(self, index: int, state: Any) -> None:
        """Keep whether the last action is a known self-loop in its state (each time it was
        taken there, the state stayed the same at a cost), as the hierarchical learners do."""
        before = self._before
        key = (before, index)
        loops = self.loops
        was = loops.get(key)
        if was is False:
            return
        now = stays_a_loop(was, state == before and self._reward < 0)
        if now == was:
            return
        loops[key] = now
        if now or was:
            self._mask(before)

    def _update(self, last: tuple[list[float], list[int], int, Any], target: float) -> None:
        values, visits, index, _ = last
        self.table.learn(values, visits, index, target)
        self._last = None

    def set_loops(self, loops: dict[Any, bool]) -> None:
        """Put back the known self-loops of a checkpoint."""
        self.loops = dict(loops)
        self.masked = {}
        for state in {state for (state, _), flag in loops.items() if flag}:
            self._mask(state)

    def greedy(
        self, node: Any, ctx: Context, sensors: Mapping[str, Any], running: tuple[Any, ...] = ()
    ) -> ActionRef:
        """The greedy primitive in these sensors (for `LearnedPolicy`)."""
        state = self.node.state_of(sensors)
        return self.actions[greedy_index(self._ranked(state, self.table.peek(state)))]

    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]:
        """One learning episode; returns (return, primitive steps)."""
        problem, env, engine = self.problem, self.env, self.engine
        seed = self.env_seed if self.episodes == 0 else None
        obs, _ = env.reset(seed=seed)
        engine.reset()
        self._last = None
        sensors = problem.sensors(obs)
        encode, tick, step, sense = problem.encode, engine.tick, env.step, problem.sensors
        total, start = 0.0, self.steps
        while True:
            obs, reward, terminated, truncated, _ = step(encode(tick(sensors)))
            self.steps += 1
            self._reward = reward = float(reward)
            total += reward
            sensors = sense(obs)
            if (
                terminated
                or truncated
                or (max_steps is not None and self.steps - start >= max_steps)
            ):
                break
        if self._last is not None:
            if terminated:
                last = self._last
                self._update(last, self._reward + self.gamma * 0.0)
                self._unmask(last)
            else:
                self._flushing = True
                try:
                    tick(sensors)
                finally:
                    self._flushing = False
        self.episodes += 1
        return total, self.steps - start

    def stored_values(self) -> dict[str, int]:
        return {self.table.name: len(self.table)}

    def tables(self) -> list[ValueTable]:
        return [self.table]
