"""Two agents, each in its own corridor, moving in the same steps.

Agent A walks a corridor of `length_a` cells at a cost of 1 per step, agent B one of
`length_b` cells at a cost of 2 per step (say, a heavier robot's energy). An agent that has
reached its end costs nothing more. The episode ends when both are at their ends. Each step
reports the total reward and, in `info["rewards"]`, each agent's own.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

COST = {"a": 1.0, "b": 2.0}


class TwoCorridorsEnv(gym.Env[np.ndarray, np.ndarray]):
    """Actions MultiDiscrete([3, 3]): per agent 0 left, 1 stay, 2 right."""

    def __init__(self, length_a: int = 5, length_b: int = 4, max_steps: int = 100) -> None:
        if min(length_a, length_b) < 2:
            raise ValueError("each corridor needs at least 2 cells")
        self.lengths = {"a": length_a, "b": length_b}
        self.max_steps = max_steps
        self.observation_space = spaces.MultiDiscrete([length_a, length_b])
        self.action_space = spaces.MultiDiscrete([3, 3])
        self.cells = {"a": 0, "b": 0}
        self.steps = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        start = (options or {}).get("start")
        if start is None:
            start = (
                int(self.np_random.integers(0, self.lengths["a"] - 1)),
                int(self.np_random.integers(0, self.lengths["b"] - 1)),
            )
        self.cells = {"a": int(start[0]), "b": int(start[1])}
        self.steps = 0
        return self._observation(), {}

    def done(self, agent: str) -> bool:
        return self.cells[agent] == self.lengths[agent] - 1

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        rewards = {}
        for agent, move in zip(("a", "b"), (int(v) for v in action), strict=True):
            if not 0 <= move <= 2:
                raise ValueError(f"moves are 0, 1 or 2, got {action!r}")
            if self.done(agent):
                rewards[agent] = 0.0
                continue
            cell = self.cells[agent] + move - 1
            self.cells[agent] = min(self.lengths[agent] - 1, max(0, cell))
            rewards[agent] = -COST[agent]
        self.steps += 1
        terminated = self.done("a") and self.done("b")
        info = {"rewards": rewards}
        truncated = self.steps >= self.max_steps
        return self._observation(), sum(rewards.values()), terminated, truncated, info

    def _observation(self) -> np.ndarray:
        return np.array([self.cells["a"], self.cells["b"]], dtype=np.int64)
