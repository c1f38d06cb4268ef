"""Taxi as a learning problem: Gymnasium's Taxi-v4 under Dietterich's hierarchy."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym

from taskhier.domains.taxi.env import sensors, start_states, variant
from taskhier.domains.taxi.hierarchy import TaxiAbstraction, build_flat_taxi, build_taxi
from taskhier.domains.taxi.model import N_OBSERVATIONS, policy_return
from taskhier.learning.problem import Problem


def _place(env: gym.Env[Any, Any], start: int) -> int:
    env.unwrapped.s = start  # type: ignore[attr-defined]
    return start


def _encode(command: Mapping[str, Any]) -> int:
    return int(command["taxi"])


def taxi_problem(name: str = "dry", abstraction: bool = True) -> Problem:
    """A fresh taxi problem (new modules and policies) for one variant of Taxi-v4; a
    greedy policy executed by polling is evaluated exactly on the variant's model."""
    chosen = variant(name)
    stochastic = chosen.is_rainy or chosen.fickle_passenger
    problem = Problem(
        name=f"taxi-{name}",
        hierarchy=build_taxi(),
        make_env=chosen.make,
        sensors=sensors,
        encode=_encode,
        starts=start_states(),
        place=_place,
        abstraction=TaxiAbstraction(),
        deterministic=not stochastic,
        flat=build_flat_taxi(),
        observations=range(N_OBSERVATIONS),
        exact_return=lambda actions: policy_return(name, actions),
    )
    return problem.with_abstraction(abstraction)
