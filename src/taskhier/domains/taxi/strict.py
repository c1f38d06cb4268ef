"""Dietterich's taxi hierarchy executed strictly, exactly: its best return, and the return of
any policy of it (a learned one).

Strictly (hierarchical execution), a running Navigate(t) keeps control until the taxi is at
landmark t: rain that pushes it aside, or a fickle passenger who changes destination on the
way, cannot make Put choose again before it arrives. Root's choice is forced (Get while the
passenger is not in the taxi, Put while it is); Get and Put choose, each time their child
has ended, their Pickup or Putdown or a Navigate(t).

Both are computed on one Markov chain: the observation, the Navigate target that is running
(or none), and, for the fickle variants, whether the destination may still be redrawn. The
modules decide on observations only, and the redraw phase is hidden. But the phase has no
effect until the passenger first rides a step (`model._outcomes`), so until then the chance
that the redraw is still to come is the reset's `fickle_probability`, whatever has been
observed, and afterwards it is 0. Tracking that (the belief, not the phase) makes the chain
exact for policies on observations. The best strict execution is its optimum, provided that
optimum decides alike wherever it reaches one observation under both beliefs, which
`strict_optimum` checks (it holds for every variant). A DP that knew the phase (an upper
bound: 2.93 on rainy-fickle, against 1.32 for the best policy on observations) would let Put
aim for the redrawn destination before the passenger has named it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from taskhier.core.actions import Invoke, Primitive
from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, PICKUP, PUTDOWN, decode, sensors, variant
from taskhier.domains.taxi.model import N_OBSERVATIONS, TIME_LIMIT, TaxiModel, cached_model
from taskhier.learning.dp import TabularMDP, horizon_evaluation, value_iteration
from taskhier.learning.graph import Context
from taskhier.learning.problem import Problem

MOVES = (0, 1, 2, 3)
#: Chain states per observation and belief: no Navigate running, or Navigate(t), t = 0..3.
RUNNING = 1 + len(LANDMARKS)
#: A decision's choices: 0 is the module's Pickup or Putdown, t + 1 is Navigate(t).
PRIMITIVE = 0
#: Values within this of the best count as ties when decisions are compared.
TIE = 1e-9

#: Navigate's move for [target, observation].
Moves = NDArray[np.int64]


@dataclass(frozen=True)
class StrictChain:
    """A strict execution of the taxi hierarchy as a TabularMDP over (belief, observation,
    running target): state `(belief * 500 + obs) * RUNNING + running`, where belief 1 means
    the fickle redraw may still come; `start` is the reset's distribution."""

    mdp: TabularMDP
    start: NDArray[np.float64]
    beliefs: int

    def decision(self, belief: int, obs: int) -> int:
        """The chain state in which Get or Put decides at `obs` (nothing running)."""
        return (belief * N_OBSERVATIONS + obs) * RUNNING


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


def strict_chain(name: str, moves: Moves) -> StrictChain:
    """The chain of variant `name` when Navigate(t) moves as `moves[t, obs]` says."""
    model = cached_model(name)
    mdp = model.mdp
    chance = float(model.start[model.pending].sum())
    beliefs = 2 if model.fickle else 1
    width = mdp.prob.shape[2] * beliefs
    shape = (beliefs * N_OBSERVATIONS * RUNNING, RUNNING, width)
    prob, nxt = np.zeros(shape), np.zeros(shape, dtype=np.int64)
    reward, terminal = np.zeros(shape), np.ones(shape, dtype=np.bool_)
    valid = np.zeros(shape[:2], dtype=np.bool_)
    for belief in range(beliefs):
        phases = ((1.0 - chance, False), (chance, True)) if belief else ((1.0, False),)
        for obs in range(N_OBSERVATIONS):
            row, col, passenger, _ = decode(obs)
            for running in range(RUNNING):
                here = (belief * N_OBSERVATIONS + obs) * RUNNING + running
                for choice, target in _choices(running, (row, col)).items():
                    if target is None:
                        action = PUTDOWN if passenger == IN_TAXI else PICKUP
                    else:
                        action = int(moves[target, obs])
                    valid[here, choice] = True
                    outcomes = _outcomes(model, phases, obs, action, belief, target)
                    for k, (p, after, r, ends) in enumerate(outcomes):
                        prob[here, choice, k], nxt[here, choice, k] = p, after
                        reward[here, choice, k], terminal[here, choice, k] = r, ends
    start = np.zeros(shape[0])
    observed = model.start.reshape(-1, N_OBSERVATIONS).sum(axis=0)
    start[((beliefs - 1) * N_OBSERVATIONS + np.arange(N_OBSERVATIONS)) * RUNNING] = observed
    return StrictChain(TabularMDP(prob, nxt, reward, terminal, valid), start, beliefs)


def _choices(running: int, at: tuple[int, int]) -> dict[int, int | None]:
    """A running Navigate's one choice, or a decision's: the primitive or a Navigate(t) to
    a landmark the taxi is not at."""
    if running:
        return {0: running - 1}
    return {PRIMITIVE: None} | {t + 1: t for t, goal in enumerate(LANDMARKS) if goal != at}


def _outcomes(
    model: TaxiModel,
    phases: tuple[tuple[float, bool], ...],
    obs: int,
    action: int,
    belief: int,
    target: int | None,
) -> list[tuple[float, int, float, bool]]:
    """The chain's outcomes of `action` at `obs`, mixed over the phases the belief allows."""
    mdp = model.mdp
    row, col, passenger, _ = decode(obs)
    result = []
    for weight, pending in phases:
        s = model.state(obs, pending)
        for k in np.flatnonzero(mdp.prob[s, action]):
            after = int(model.observation[mdp.next_state[s, action, k]])
            at = decode(after)[:2]
            rode = passenger == IN_TAXI and at != (row, col)
            still = 1 if belief and not rode else 0
            going = 0 if target is None or at == LANDMARKS[target] else target + 1
            state = (still * N_OBSERVATIONS + after) * RUNNING + going
            p = weight * float(mdp.prob[s, action, k])
            result.append(
                (p, state, float(mdp.reward[s, action, k]), bool(mdp.terminal[s, action, k]))
            )
    return result


def optimal_moves(name: str) -> Moves:
    """The recursively optimal Navigate of `navigate_policies`, as [target, observation]."""
    grid = navigate_policies(name)
    rows, cols = np.divmod(np.arange(N_OBSERVATIONS) // 20, 5)
    return grid[:, rows, cols]


@cache
def strict_optimum(name: str) -> float:
    """The exact mean return, over the start distribution, of the best strict execution of
    the taxi hierarchy on variant `name` by modules that see observations (undiscounted, no
    time limit; Navigate recursively optimal)."""
    chain = strict_chain(name, optimal_moves(name))
    values, q, _ = value_iteration(chain.mdp)
    policy = q.argmax(axis=1)
    visits = _visits(chain, policy)
    if chain.beliefs == 2:
        for obs in range(N_OBSERVATIONS):
            fresh, spent = chain.decision(1, obs), chain.decision(0, obs)
            if visits[fresh] > 0 and visits[spent] > 0 and not _agree(q[fresh], q[spent]):
                raise ArithmeticError(
                    f"taxi {name!r}: the best strict execution decides by the hidden phase at "
                    f"observation {obs}; its value {chain.start @ values:.4f} is only a bound"
                )
    return float(chain.start @ values)


def _agree(first: NDArray[np.float64], second: NDArray[np.float64]) -> bool:
    """Whether one choice is among the best of both decision states."""
    best_first = first >= first.max() - TIE
    best_second = second >= second.max() - TIE
    return bool((best_first & best_second).any())


def _visits(
    chain: StrictChain, policy: NDArray[np.int64], horizon: int | None = None
) -> NDArray[np.float64]:
    """The expected visits of each chain state under `policy` from the start, within
    `horizon` steps if given (a choice not valid in a state ends the mass that reaches it)."""
    mdp = chain.mdp
    states = np.arange(mdp.n_states)
    onward = mdp.prob[states, policy] * ~mdp.terminal[states, policy]
    following = mdp.next_state[states, policy]
    mass, visits = chain.start.copy(), np.zeros(mdp.n_states)
    steps = 0
    while mass.sum() > 1e-13 and (horizon is None or steps < horizon):
        steps += 1
        visits += mass
        mass = np.bincount(
            following.ravel(), (mass[:, None] * onward).ravel(), minlength=mdp.n_states
        ).astype(np.float64)
    return visits


def strict_policy_return(name: str, problem: Problem, horizon: int = TIME_LIMIT) -> float:
    """The exact mean return of `problem`'s greedy policies on variant `name` executed
    strictly, as an episode cut at `horizon` steps earns it (what `evaluate(mode=
    "hierarchical")` estimates by running episodes)."""
    choose = _greedy(problem)
    root, get, put = (problem.hierarchy.root, *_children(problem.hierarchy.root))
    navigate_calls = [call for call in get.actions if isinstance(call, Invoke)]
    navigate = navigate_calls[0].module
    moves = np.zeros((len(LANDMARKS), N_OBSERVATIONS), dtype=np.int64)
    decisions = np.zeros(N_OBSERVATIONS, dtype=np.int64)
    for obs in range(N_OBSERVATIONS):
        seen = sensors(obs)
        carrying = seen["passenger"] == IN_TAXI
        task = choose(root, None, seen)
        expected = put if carrying else get
        if not isinstance(task, Invoke) or task.module is not expected:
            raise ValueError(
                f"taxi {name!r}: Root chooses {task} at observation {obs}, not "
                f"{expected.name}: its strict execution is not the forced Get-then-Put"
            )
        decisions[obs] = _choice(choose(expected, None, seen))
        for call in navigate_calls:
            move = choose(navigate, call, seen)
            assert isinstance(move, Primitive)
            moves[int(call.params["target"]), obs] = int(move.value)
    chain = strict_chain(name, moves)
    policy = np.zeros(chain.mdp.n_states, dtype=np.int64)
    for belief in range(chain.beliefs):
        policy[(belief * N_OBSERVATIONS + np.arange(N_OBSERVATIONS)) * RUNNING] = decisions
    # A Navigate(t) chosen at t would end at once and be chosen again: refused where reached.
    stuck = ~chain.mdp.action_mask[np.arange(chain.mdp.n_states), policy]
    reached = _visits(chain, policy, horizon) > 0
    if (stuck & reached).any():
        obs = int(np.flatnonzero(stuck & reached)[0] // RUNNING % N_OBSERVATIONS)
        raise ValueError(f"taxi {name!r}: Navigate to where the taxi is, at observation {obs}")
    policy[stuck] = PRIMITIVE
    return float(chain.start @ horizon_evaluation(chain.mdp, policy, horizon))


def _children(root: Any) -> tuple[Any, Any]:
    get, put = (action.module for action in root.actions)
    return get, put


def _choice(action: Any) -> int:
    if isinstance(action, Invoke):
        return int(action.params["target"]) + 1
    return PRIMITIVE


def _greedy(problem: Problem) -> Callable[[Any, Invoke | None, dict[str, int]], Any]:
    """Ask a module's learned policy what it chooses (nothing running below it)."""

    def choose(module: Any, call: Invoke | None, seen: dict[str, int]) -> Any:
        policy = module.policy
        if policy.learner is None:
            raise ValueError(f"module {module.name!r} has no learner bound: train it first")
        return policy.learner.greedy(policy.node, Context.of(call), seen, ()).action

    return choose
