"""A one-dimensional corridor as a Gymnasium environment.

Cells 0 … length−1; the actions move left (0) or right (1), walls at both ends; −1 per step;
the episode ends on reaching the last cell. From cell c the optimal return is −(length−1−c).
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class CorridorEnv(gym.Env[np.int64, np.int64]):
    """Walk right to the end of the corridor."""

    def __init__(self, length: int = 6, max_steps: int = 100) -> None:
        if length < 2:
            raise ValueError(f"a corridor needs at least 2 cells, got {length}")
        self.length = length
        self.max_steps = max_steps
        self.observation_space = spaces.Discrete(length)
        self.action_space = spaces.Discrete(2)
        self.cell = 0
        self.steps = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        super().reset(seed=seed)
        start = (options or {}).get("start")
        if start is None:
            start = int(self.np_random.integers(0, self.length - 1))
        self.cell = int(start)
        self.steps = 0
        return np.int64(self.cell), {}

    def step(self, action: np.int64) -> tuple[np.int64, SupportsFloat, bool, bool, dict[str, Any]]:
        if action not in (0, 1):
            raise ValueError(f"corridor actions are 0 (left) and 1 (right), got {action!r}")
        self.cell = min(self.length - 1, max(0, self.cell + (1 if action == 1 else -1)))
        self.steps += 1
        terminated = self.cell == self.length - 1
        return np.int64(self.cell), -1.0, terminated, self.steps >= self.max_steps, {}
