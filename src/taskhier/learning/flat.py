"""Flat Q-learning over the primitive actions and the whole state: the baseline."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from taskhier.learning.exploration import EpsilonGreedy, Exploration, greedy_index
from taskhier.learning.graph import Context, compile_graph, is_learned
from taskhier.learning.problem import Problem
from taskhier.learning.tables import ValueTable


class FlatQLearner:
    """One table Q(s, a) over the problem's flat module (all sensors, all primitives)."""

    method = "flat"

    def __init__(
        self,
        problem: Problem,
        *,
        alpha: float = 0.25,
        exploration: Exploration | None = None,
        seed: int = 0,
    ) -> None:
        if problem.flat is None:
            raise ValueError(f"problem {problem.name!r} has no flat module for flat Q-learning")
        if not 0 < alpha <= 1:
            raise ValueError(f"alpha must be in (0, 1], got {alpha}")
        self.problem = problem
        self.alpha = alpha
        self.gamma = problem.gamma
        self.exploration: Exploration = exploration or EpsilonGreedy(0.1)
        self.rng = np.random.default_rng(seed)
        from taskhier.core.hierarchy import Hierarchy

        hierarchy = Hierarchy(problem.flat, sensors=problem.hierarchy.sensors)
        self.nodes = compile_graph(hierarchy, is_learned)
        self.node = self.nodes[problem.flat.name]
        self.actions = [a for a in self.node.actions if a.primitive]
        if len(self.actions) != len(self.node.actions):
            raise ValueError(
                f"flat module {problem.flat.name!r} may only take primitive or joint primitive "
                "actions"
            )
        self.table = ValueTable("Q[flat]")
        self.env = problem.make_env()
        self.env_seed = seed
        self.steps = 0
        self.episodes = 0
        policy = problem.flat.policy
        if is_learned(problem.flat):
            policy.bind(self, self.node)  # type: ignore[union-attr]

    def _values(self, state: Any) -> list[float]:
        return [self.table.get((state, a.name)) for a in self.actions]

    def greedy(self, node: Any, ctx: Context, sensors: Mapping[str, Any]) -> Any:
        values = self._values(self.node.state_of(sensors))
        return self.actions[greedy_index(values)]

    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]:
        """One learning episode; returns (return, primitive steps)."""
        seed = self.env_seed if self.episodes == 0 else None
        obs, _ = self.env.reset(seed=seed)
        state = self.node.state_of(self.problem.sensors(obs))
        total, start, done = 0.0, self.steps, False
        while not done:
            index = self.exploration.pick("flat", self._values(state), self.rng)
            action = self.actions[index]
            obs, reward, terminated, truncated, _ = self.env.step(
                self.problem.encode(action.command(state))
            )
            self.steps += 1
            after = self.node.state_of(self.problem.sensors(obs))
            future = 0.0 if terminated else max(self._values(after))
            self.table.update((state, action.name), float(reward) + self.gamma * future, self.alpha)
            total += float(reward)
            state = after
            done = bool(terminated or truncated)
            if max_steps is not None and self.steps - start >= max_steps:
                break
        self.episodes += 1
        return total, self.steps - start

    def stored_values(self) -> dict[str, int]:
        return {self.table.name: len(self.table)}

    def tables(self) -> list[ValueTable]:
        return [self.table]
