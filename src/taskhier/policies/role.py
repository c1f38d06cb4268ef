"""Algorithm 1 of the paper: the soccer role module's policy, as a decision tree and, for
comparison, hand-coded. Used by the examples, the tests and the benchmark.

A player without a role becomes striker. A striker hands over when it is more than T1
farther from the ball than the other player; a supporter takes over when it is less than T2
farther. With 0 < T2 < T1 the band in between keeps the current role (hysteresis), and
since T2 > 0 both players may be strikers for a while: the policy favours aggressive play.
"""

from __future__ import annotations

import random
from typing import NamedTuple

from taskhier.policies.tree import DecisionTree

ROLES = ("striker", "supporter")

T1 = 0.5
T2 = 0.2
ROLE_CONSTANTS = {"T1": T1, "T2": T2}
"""The hysteresis thresholds, in metres."""

ALGORITHM_1 = """\
if role is None: striker  [no-role]
elif last_role == 'striker':
    if ball_dist > other_dist + T1: supporter  [striker-yields]
    else: striker  [striker-keeps]
else:
    if ball_dist < other_dist + T2: striker  [supporter-takes-over]
    else: supporter  [supporter-keeps]
"""
"""The role module's policy in the text form; leaves name the module state they stand for."""


class RoleState(NamedTuple):
    """The role module's variables: its role (None before it has one), the role it chose
    last, its own and the other player's distance to the ball (metres)."""

    role: str | None
    last_role: str
    ball_dist: float
    other_dist: float


def role_tree(constants: dict[str, float] | None = None) -> DecisionTree:
    """Algorithm 1 as a tree whose leaf actions are the labels 'striker' and 'supporter'."""
    return DecisionTree.parse(ALGORITHM_1, constants or ROLE_CONSTANTS)


def hand_coded_role(state: RoleState) -> str:
    """Algorithm 1 written directly in Python, with the default thresholds."""
    if state.role is None:
        return "striker"
    if state.last_role == "striker":
        if state.ball_dist > state.other_dist + T1:
            return "supporter"
        return "striker"
    if state.ball_dist < state.other_dist + T2:
        return "striker"
    return "supporter"


def random_role_states(count: int, seed: int = 0, *, field: float = 6.0) -> list[RoleState]:
    """States with a random role (or None), last role, and distances uniform in [0, field)."""
    rng = random.Random(seed)
    return [
        RoleState(
            rng.choice((None, *ROLES)),
            rng.choice(ROLES),
            rng.uniform(0.0, field),
            rng.uniform(0.0, field),
        )
        for _ in range(count)
    ]
