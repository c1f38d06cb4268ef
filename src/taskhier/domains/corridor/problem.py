"""The corridor as a learning problem: flat, or two rooms under a learned Root.

Root chooses between Walk(to the door) and Walk(to the end); Walk chooses left or right.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym

from taskhier.core.actions import Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.corridor.env import CorridorEnv
from taskhier.learning.policy import LearnedPolicy
from taskhier.learning.problem import Problem

LEFT = Primitive("walk", 0, name="left")
RIGHT = Primitive("walk", 1, name="right")


def optimal_return(length: int, start: int) -> float:
    """The exact optimal return from a start cell."""
    return -float(length - 1 - start)


def corridor_problem(length: int = 6, door: int | None = 3, root: Module | None = None) -> Problem:
    """A corridor problem; `door=None` gives a single level (Root over left/right).

    `root` replaces the learned Root (e.g. a hand-coded one) when given.
    """
    if door is None:
        top = Module("Root", inputs=("cell",), actions=(LEFT, RIGHT), policy=LearnedPolicy())
    else:
        walk = Module("Walk", inputs=("cell",), actions=(LEFT, RIGHT), policy=LearnedPolicy())
        to_door = Invoke(walk, Exit(lambda c: c >= door), target="door")
        to_end = Invoke(walk, Exit(lambda c: c == length - 1), target="end")
        top = root or Module(
            "Root",
            inputs=("cell",),
            observe=lambda c: int(c >= door),
            actions=(to_door, to_end),
            policy=LearnedPolicy(),
        )
    flat = Module("Flat", inputs=("cell",), actions=(LEFT, RIGHT), policy=LearnedPolicy())
    starts = list(range(length - 1))
    return Problem(
        name=f"corridor-{length}",
        hierarchy=Hierarchy(top, sensors=("cell",)),
        make_env=lambda: CorridorEnv(length),
        sensors=lambda obs: {"cell": int(obs)},
        encode=_encode,
        starts=starts,
        place=_place,
        optimum=sum(optimal_return(length, s) for s in starts) / len(starts),
        flat=flat,
    )


def _encode(command: Mapping[str, Any]) -> int:
    return int(command["walk"])


def _place(env: gym.Env[Any, Any], start: int) -> int:
    env.unwrapped.cell = start  # type: ignore[attr-defined]
    return start
