"""The two-agent domain as a learning problem: Root → A ⊗ B with independent rewards.

Each agent learns from its own reward channel, so the value of the concurrent action is the
sum of the agents' values; `exact_value` gives the joint optimum to compare with.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym

from taskhier.core.actions import NULL, Concurrent, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.twoagent.env import COST, TwoCorridorsEnv
from taskhier.learning.policy import LearnedPolicy
from taskhier.learning.problem import Problem


def exact_value(length_a: int, length_b: int, a: int, b: int) -> float:
    """The exact optimal joint return from cells (a, b)."""
    return -COST["a"] * (length_a - 1 - a) - COST["b"] * (length_b - 1 - b)


def _agent(name: str, effector: str, length: int) -> Module:
    moves = (Primitive(effector, 0, name="left"), Primitive(effector, 2, name="right"), NULL)
    return Module(
        name,
        inputs=(effector,),
        actions=moves,
        policy=LearnedPolicy(),
        exits=(Exit(length - 1),),
    )


def twoagent_problem(length_a: int = 5, length_b: int = 4) -> Problem:
    """Root (hand-coded: one ⊗ under ALL) over two learned agents with their own rewards."""
    agent_a = _agent("A", "a", length_a)
    agent_b = _agent("B", "b", length_b)
    root = Module("Root", inputs=("a", "b"), actions=(Concurrent(agent_a, agent_b),))
    starts = [(a, b) for a in range(length_a - 1) for b in range(length_b - 1)]
    optimum = sum(exact_value(length_a, length_b, a, b) for a, b in starts) / len(starts)
    flat_moves = tuple(
        Concurrent(Primitive("a", ma), Primitive("b", mb)) for ma in range(3) for mb in range(3)
    )
    return Problem(
        name="twoagent",
        hierarchy=Hierarchy(root, sensors=("a", "b")),
        make_env=lambda: TwoCorridorsEnv(length_a, length_b),
        sensors=lambda obs: {"a": int(obs[0]), "b": int(obs[1])},
        encode=_encode,
        starts=starts,
        place=_place,
        reward_channels={"A": "a", "B": "b"},
        optimum=optimum,
        flat=Module("Flat", inputs=("a", "b"), actions=flat_moves, policy=LearnedPolicy()),
    )


def _encode(command: Mapping[str, Any]) -> list[int]:
    return [int(command.get("a", 1)), int(command.get("b", 1))]


def _place(env: gym.Env[Any, Any], start: tuple[int, int]) -> Any:
    env.unwrapped.cells = {"a": start[0], "b": start[1]}  # type: ignore[attr-defined]
    return start
