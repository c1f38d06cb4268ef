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
from taskhier.learning.exploration import EpsilonGreedy, Exploration, greedy_index
from taskhier.learning.graph import ActionRef, Context, compile_graph, is_learned
from taskhier.learning.problem import Problem
from taskhier.learning.rates import Rate
from taskhier.learning.runner import Deciding, build_engine
from taskhier.learning.tables import LOOPING, RowTable, ValueTable, known, stays_a_loop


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
        self.engine = build_engine(hierarchy, {problem.flat: Deciding(self.decide)})
        self.env = problem.make_env()
        self.env_seed = seed
        self.steps = 0
        self.episodes = 0
        self._last: tuple[list[float], list[int], int] | None = None
        self._before: Any = None
        self.loops: dict[tuple[Any, int], bool] = {}
        self.looping: set[Any] = set()
        self._reward = 0.0
        self._flushing = False
        policy = problem.flat.policy
        if is_learned(problem.flat):
            policy.bind(self, self.node)  # type: ignore[union-attr]

    def decide(self, inst: Instance) -> Any:
        """Learn from the last step, then pick the next action in the instance's state."""
        state = inst.state
        values, visits = self.table.row(state)
        last = self._last
        if last is not None:
            self._note_loop(last[2], state)
        ranked = self._ranked(state, values)
        if last is not None:
            self._update(last, self._reward + self.gamma * known(max(ranked)))
        if self._flushing:
            return self.actions[greedy_index(ranked)].action
        index = self.exploration.pick("flat", ranked, self.rng)
        self._last = (values, visits, index)
        self._before = state
        return self.actions[index].action

    def _ranked(self, state: Any, values: list[float]) -> list[float]:
        """The state's values with its known self-loops ranked last (`tables.LOOPING`)."""
        if state not in self.looping:
            return values
        loops = self.loops
        return [LOOPING if loops.get((state, i)) else v for i, v in enumerate(values)]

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
        if now:
            self.looping.add(before)
        elif before in self.looping and not any(
            loops.get((before, i)) for i in range(len(self.actions))
        ):
            self.looping.discard(before)

    def _update(self, last: tuple[list[float], list[int], int], target: float) -> None:
        values, visits, index = last
        self.table.learn(values, visits, index, target)
        self._last = None

    def set_loops(self, loops: dict[Any, bool]) -> None:
        """Put back the known self-loops of a checkpoint."""
        self.loops = dict(loops)
        self.looping = {state for (state, _), flag in loops.items() if flag}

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
        encode, tick, step = problem.encode, engine.tick, env.step
        total, start = 0.0, self.steps
        while True:
            obs, reward, terminated, truncated, _ = step(encode(tick(sensors)))
            self.steps += 1
            self._reward = float(reward)
            total += self._reward
            sensors = problem.sensors(obs)
            if (
                terminated
                or truncated
                or (max_steps is not None and self.steps - start >= max_steps)
            ):
                break
        if self._last is not None:
            if terminated:
                self._update(self._last, self._reward + self.gamma * 0.0)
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
