"""The best that Dietterich's taxi hierarchy can do when it is executed strictly, exactly.

Strictly (hierarchical execution), a running Navigate(t) keeps control until the taxi is at
landmark t: rain that pushes it aside, or a fickle passenger who changes destination on the
way, cannot make Put choose again before it arrives. So the best strict policy is not the
optimum of the variant; it is found by dynamic programming over the hierarchy's own policy
space. Navigate(t) is recursively optimal: the fewest expected steps to t under the
variant's moves, whatever the passenger does. Over the MDP states of `model.taxi_mdp` (the
fickle phase included), augmented with the Navigate target that is running (or none), value
iteration then chooses at each decision of Get and Put: its Pickup or Putdown, or a
Navigate(t) to a landmark the taxi is not at. Root's choice is forced (Get while the
passenger is not in the taxi, Put while it is).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, PICKUP, PUTDOWN, decode, variant
from taskhier.domains.taxi.model import cached_model
from taskhier.learning.dp import TabularMDP, value_iteration

MOVES = (0, 1, 2, 3)
#: Augmented states per MDP state: no Navigate running, or Navigate(t) for t = 0..3.
RUNNING = 1 + len(LANDMARKS)


def navigate_policies(name: str) -> NDArray[np.int64]:
    """[target, row, col]: a move of Navigate(target) with the fewest expected steps to it."""
    taxi: Any = variant(name).make().unwrapped
    policy = np.zeros((len(LANDMARKS), 5, 5), dtype=np.int64)
    for target, goal in enumerate(LANDMARKS):
        steps = np.zeros((5, 5))
        for _ in range(1_000):
            best = np.zeros((5, 5))
            for row in range(5):
                for col in range(5):
                    if (row, col) == goal:
                        continue
                    obs = ((row * 5 + col) * 5 + 0) * 4 + 1
                    costs = [
                        1 + sum(p * steps[decode(s)[:2]] for p, s, _, _ in taxi.P[obs][a])
                        for a in MOVES
                    ]
                    policy[target, row, col] = MOVES[int(np.argmin(costs))]
                    best[row, col] = min(costs)
            if np.allclose(best, steps, atol=1e-12):
                break
            steps = best
    return policy


@cache
def strict_optimum(name: str) -> float:
    """The exact mean return, over the start distribution, of the best strict execution of
    the taxi hierarchy on variant `name` (undiscounted, no time limit)."""
    model = cached_model(name)
    mdp = model.mdp
    navigate = navigate_policies(name)
    n = mdp.n_states
    width = mdp.prob.shape[2]
    shape = (n * RUNNING, RUNNING, width)
    prob, nxt = np.zeros(shape), np.zeros(shape, dtype=np.int64)
    reward, terminal = np.zeros(shape), np.ones(shape, dtype=np.bool_)
    valid = np.zeros(shape[:2], dtype=np.bool_)
    for s in range(n):
        row, col, passenger, _ = decode(int(model.observation[s]))
        for running in range(RUNNING):
            here = s * RUNNING + running
            choices: dict[int, int | None]
            if running:
                choices = {0: running - 1}
            else:
                choices = {0: None}
                choices |= {t + 1: t for t, goal in enumerate(LANDMARKS) if goal != (row, col)}
            for choice, target in choices.items():
                if target is None:
                    action = PUTDOWN if passenger == IN_TAXI else PICKUP
                else:
                    action = int(navigate[target, row, col])
                valid[here, choice] = True
                prob[here, choice] = mdp.prob[s, action]
                reward[here, choice] = mdp.reward[s, action]
                terminal[here, choice] = mdp.terminal[s, action]
                for k in range(width):
                    after = int(mdp.next_state[s, action, k])
                    going = 0
                    if target is not None:
                        there = decode(int(model.observation[after]))[:2] == LANDMARKS[target]
                        going = 0 if there else target + 1
                    nxt[here, choice, k] = after * RUNNING + going
    values, _, _ = value_iteration(TabularMDP(prob, nxt, reward, terminal, valid))
    return float(model.start @ values[::RUNNING])
