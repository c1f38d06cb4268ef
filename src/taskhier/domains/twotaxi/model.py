"""The two-taxi concurrent domain, solved exactly.

Two dry Taxi-v4 taxis act at the same time on disjoint state variables; each earns its own
reward, and a taxi that has delivered its passenger waits (reward 0) until the other is done.
The joint MDP has 501 × 501 states (each taxi's 500 observations plus "delivered") and
6 × 6 joint actions, built from Gymnasium's own transition table and solved by value
iteration. With independent rewards the decomposition says V(s1, s2) = V1(s1) + V2(s2).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import NDArray

from taskhier.domains.taxi.env import start_states
from taskhier.domains.taxi.model import optimal_solution, taxi_mdp
from taskhier.learning.dp import TabularMDP, value_iteration

DELIVERED = 500


@dataclass(frozen=True)
class JointSolution:
    """Exact joint values, the single-taxi values, and how far apart their sum is."""

    joint: NDArray[np.float64]
    single: NDArray[np.float64]
    sweeps: int
    max_abs_gap: float
    mean_start_return: float


def _one_taxi(variant: str) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.bool_]]:
    """Deterministic next state and reward per (state, action), with a delivered state."""
    mdp = taxi_mdp(variant).mdp
    if (mdp.prob[:, :, 0] != 1.0).any():
        raise ValueError(f"the two-taxi solver needs deterministic moves; {variant!r} is not")
    nxt = np.vstack([mdp.next_state[:, :, 0], np.full((1, 6), DELIVERED)])
    reward = np.vstack([mdp.reward[:, :, 0], np.zeros((1, 6))])
    ends = np.vstack([mdp.terminal[:, :, 0], np.ones((1, 6), dtype=np.bool_)])
    nxt = np.where(ends, DELIVERED, nxt)
    return nxt.astype(np.int64), reward, ends


@cache
def solve_two_taxis(variant: str = "dry") -> JointSolution:
    """Value iteration on the joint MDP; compare with the sum of the single-taxi optima."""
    nxt, reward, _ = _one_taxi(variant)
    n = nxt.shape[0]
    joint_next = (nxt[:, None, :, None] * n + nxt[None, :, None, :]).reshape(n * n, 36, 1)
    joint_reward = (reward[:, None, :, None] + reward[None, :, None, :]).reshape(n * n, 36, 1)
    both_done = DELIVERED * n + DELIVERED
    terminal = joint_next == both_done
    mdp = TabularMDP(np.ones_like(joint_reward), joint_next, joint_reward, terminal)
    values, _, sweeps = value_iteration(mdp)
    values[both_done] = 0.0
    single = np.append(optimal_solution(variant).values, 0.0)
    summed = single[:, None] + single[None, :]
    joint = values.reshape(n, n)
    starts = np.array(start_states())
    mean = float(joint[np.ix_(starts, starts)].mean())
    return JointSolution(joint, single, sweeps, float(np.abs(joint - summed).max()), mean)
