"""The two-agent domain as a learning problem: Root → A ⊗ B with independent rewards.

Each agent learns from its own reward channel, so the value of the concurrent action is the
sum of the agents' values; `exact_value` gives the joint optimum to compare with.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from taskhier.core.actions import NULL, Concurrent, Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.twoagent.env import COST, TwoCorridorsEnv
from taskhier.learning.dp import TabularMDP, value_iteration
from taskhier.learning.policy import LearnedPolicy
from taskhier.learning.problem import Problem


def exact_value(length_a: int, length_b: int, a: int, b: int) -> float:
    """The exact optimal joint return from cells (a, b), in closed form."""
    return -COST["a"] * (length_a - 1 - a) - COST["b"] * (length_b - 1 - b)


def joint_values(length_a: int = 5, length_b: int = 4) -> dict[tuple[int, int], float]:
    """Optimal joint values by value iteration over the joint MDP, whose transitions are
    read off the environment itself (every cell pair, every one of the nine joint moves)."""
    env = TwoCorridorsEnv(length_a, length_b)
    cells = [(a, b) for a in range(length_a) for b in range(length_b)]
    index = {cell: i for i, cell in enumerate(cells)}
    shape = (len(cells), 9, 1)
    prob, nxt = np.ones(shape), np.zeros(shape, dtype=np.int64)
    reward, terminal = np.zeros(shape), np.zeros(shape, dtype=np.bool_)
    for cell, i in index.items():
        for move in range(9):
            env.reset(options={"start": cell})
            if env.done("a") and env.done("b"):
                nxt[i, move, 0], terminal[i, move, 0] = i, True
                continue
            obs, r, done, _, _ = env.step(np.array(divmod(move, 3)))
            nxt[i, move, 0] = index[int(obs[0]), int(obs[1])]
            reward[i, move, 0], terminal[i, move, 0] = float(r), done
    values, _, _ = value_iteration(TabularMDP(prob, nxt, reward, terminal))
    return {cell: float(values[i]) for cell, i in index.items()}


def _agent(name: str, effector: str, length: int) -> Module:
    moves = (Primitive(effector, 0, name="left"), Primitive(effector, 2, name="right"), NULL)
    return Module(
        name,
        inputs=(effector,),
        actions=moves,
        policy=LearnedPolicy(),
        exits=(Exit(length - 1),),
    )


def _abstract_agent(name: str, effector: str, length: int) -> Module:
    """An agent that does not move itself: it invokes a walk to the middle of its corridor or
    to its end, and the walk (learned too) moves."""
    moves = (Primitive(effector, 0, name="left"), Primitive(effector, 2, name="right"), NULL)
    walk = Module(f"Walk{name}", inputs=(effector,), actions=moves, policy=LearnedPolicy())
    middle = length // 2
    to_middle = Invoke(walk, Exit(lambda cell: cell >= middle), target="middle")
    to_end = Invoke(walk, Exit(lambda cell: cell == length - 1), target="end")
    return Module(
        name,
        inputs=(effector,),
        actions=(to_middle, to_end),
        policy=LearnedPolicy(),
        exits=(Exit(length - 1),),
    )


def twoagent_problem(length_a: int = 5, length_b: int = 4, abstract: bool = False) -> Problem:
    """Root (hand-coded: one ⊗ under ALL) over two learned agents with their own rewards;
    with `abstract`, each agent acts through a learned walk of its own (a ⊗ over abstract
    children), which learns from its agent's reward."""
    make = _abstract_agent if abstract else _agent
    agent_a = make("A", "a", length_a)
    agent_b = make("B", "b", length_b)
    root = Module("Root", inputs=("a", "b"), actions=(Concurrent(agent_a, agent_b),))
    starts = [(a, b) for a in range(length_a - 1) for b in range(length_b - 1)]
    values = joint_values(length_a, length_b)
    optimum = sum(values[cell] for cell in starts) / len(starts)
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
