"""Exploration: ε-greedy, and Boltzmann with a per-module temperature that cools when the
module's subtask ends (Dietterich's schedule)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from taskhier.learning.tables import LOOPING_LIMIT, UNTRIED_LIMIT


class Exploration(Protocol):
    """Chooses an index among candidate values; told when a module's subtask ends."""

    def pick(self, module: str, values: Sequence[float], rng: np.random.Generator) -> int: ...

    def subtask_ended(self, module: str) -> None: ...

    def state(self) -> dict[str, Any]: ...

    def restore(self, state: dict[str, Any]) -> None: ...


def greedy_index(values: Sequence[float]) -> int:
    """Index of the largest value; ties go to the first (deterministic). An action never
    tried reads as `tables.UNTRIED`, so it is the greedy one only when none was tried.
    (`max` keeps the first of equal values and `index` finds the first equal one: the same
    index as a scan, for the numbers tables hold, without a Python loop.)"""
    if isinstance(values, list):
        return values.index(max(values))
    best = 0
    for i in range(1, len(values)):
        if values[i] > values[best]:
            best = i
    return best


def untried_index(values: Sequence[float]) -> int | None:
    """The first action never tried, which exploration takes before weighing values (a known
    self-loop, `tables.LOOPING`, is not one)."""
    for i, value in enumerate(values):
        if LOOPING_LIMIT < value <= UNTRIED_LIMIT:
            return i
    return None


def epsilon_greedy_index(values: list[float], epsilon: float, rng: np.random.Generator) -> int:
    """ε-greedy's choice: with probability ε a uniformly random index, otherwise the first
    action not yet tried, or else the greedy one (the learners' hot paths call it directly)."""
    if rng.random() < epsilon:
        return int(rng.integers(len(values)))
    untried = untried_index(values) if min(values) <= UNTRIED_LIMIT else None
    return values.index(max(values)) if untried is None else untried


class EpsilonGreedy:
    """With probability ε a uniformly random choice, otherwise an action not yet tried in
    this state, or else the greedy one."""

    def __init__(self, epsilon: float = 0.1) -> None:
        if not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
        self.epsilon = epsilon

    def pick(self, module: str, values: Sequence[float], rng: np.random.Generator) -> int:
        chosen = values if isinstance(values, list) else list(values)
        return epsilon_greedy_index(chosen, self.epsilon, rng)

    def subtask_ended(self, module: str) -> None:
        """ε-greedy keeps no per-module schedule."""

    def state(self) -> dict[str, Any]:
        return {"kind": "epsilon", "epsilon": self.epsilon}

    def restore(self, state: dict[str, Any]) -> None:
        self.epsilon = float(state["epsilon"])


class Boltzmann:
    """Softmax over values at a temperature per module; each time a module's subtask ends its
    temperature is multiplied by `decay`, down to `minimum` (then it is nearly greedy).
    An action not yet tried in the state is taken first."""

    def __init__(self, initial: float = 50.0, decay: float = 0.99, minimum: float = 0.05) -> None:
        if initial <= 0 or minimum <= 0 or not 0 < decay <= 1:
            raise ValueError("Boltzmann needs initial > 0, minimum > 0 and 0 < decay <= 1")
        self.initial = initial
        self.decay = decay
        self.minimum = minimum
        self.temperatures: dict[str, float] = {}

    def temperature(self, module: str) -> float:
        return self.temperatures.get(module, self.initial)

    def pick(self, module: str, values: Sequence[float], rng: np.random.Generator) -> int:
        untried = untried_index(values)
        if untried is not None:
            return untried
        t = self.temperature(module)
        top = max(values)
        weights = [math.exp((v - top) / t) for v in values]
        total = sum(weights)
        r = rng.random() * total
        for i, w in enumerate(weights):
            r -= w
            if r <= 0:
                return i
        return len(values) - 1

    def subtask_ended(self, module: str) -> None:
        self.temperatures[module] = max(self.minimum, self.temperature(module) * self.decay)

    def state(self) -> dict[str, Any]:
        return {"kind": "boltzmann", "temperatures": dict(self.temperatures)}

    def restore(self, state: dict[str, Any]) -> None:
        self.temperatures = {str(k): float(v) for k, v in state["temperatures"].items()}
