"""A learning problem: a task-hierarchy over a Gymnasium environment, and how they connect."""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import gymnasium as gym

from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module

Sensors = Mapping[str, Any]


class Abstraction(Protocol):
    """Which state variables a module's learned values depend on (MAXQ state abstraction).

    `completion_key` keys C(module, s, action) for one invocation (its params); `leaf_key`
    keys the expected reward V(action, s) of a primitive taken by `module`. Returning fewer
    variables stores fewer values; returning the whole state is no abstraction.
    """

    def completion_key(
        self, module: str, params: tuple[Any, ...], action: str, state: Any
    ) -> Hashable: ...

    def leaf_key(self, module: str, action: str, state: Any) -> Hashable: ...


class NoAbstraction:
    """Every value depends on the module's whole state and the invocation's params."""

    def completion_key(
        self, module: str, params: tuple[Any, ...], action: str, state: Any
    ) -> Hashable:
        return (state, params, action)

    def leaf_key(self, module: str, action: str, state: Any) -> Hashable:
        return (state, action)


@dataclass
class Problem:
    """Everything a learner needs: the hierarchy, the environment and their glue.

    - `make_env()` builds a fresh environment; `sensors(obs)` names the observation's
      variables; `encode(command)` turns the engine's joint command into an env action.
    - `starts` are the start states used for evaluation, put in place by `place(env, start)`
      after a reset (it returns the observation).
    - `pseudo_rewards` maps module names to R̃(state, goal) given when the module terminates
      (in the MAXQ internal values only), e.g. a penalty for ending anywhere but the goal.
    - `deterministic` means one greedy episode per start state evaluates a policy exactly.
    - `reward_channels` maps modules to their own reward, `info["rewards"][channel]`, for
      concurrent children with independent rewards (their values then add up).
    - `exact_return`, when the environment's model is known, gives the exact mean return
      (over the start distribution, within the time limit) of a stationary policy given as
      one env action per observation of `observations`; `evaluate` then evaluates a
      policy that decides from the sensors alone (polling, flat) exactly, stochastic or not.
    """

    name: str
    hierarchy: Hierarchy
    make_env: Callable[[], gym.Env[Any, Any]]
    sensors: Callable[[Any], dict[str, Any]]
    encode: Callable[[Mapping[str, Any]], Any]
    starts: Sequence[Any]
    place: Callable[[gym.Env[Any, Any], Any], Any]
    abstraction: Abstraction = field(default_factory=NoAbstraction)
    pseudo_rewards: Mapping[str, Callable[[Any, Exit | None], float]] = field(default_factory=dict)
    reward_channels: Mapping[str, str] = field(default_factory=dict)
    gamma: float = 1.0
    deterministic: bool = True
    optimum: float | None = None
    flat: Module | None = None
    observations: Sequence[Any] = ()
    exact_return: Callable[[Sequence[Any]], float] | None = None

    def with_abstraction(self, enabled: bool) -> Problem:
        """The same problem with state abstraction switched on (as given) or off."""
        if enabled:
            return self
        return Problem(**{**self.__dict__, "abstraction": NoAbstraction()})
