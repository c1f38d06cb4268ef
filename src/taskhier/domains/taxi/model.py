"""The exact model of each Taxi-v4 variant, and its exact optimum, as targets for learning.

The model is read off Gymnasium's own environment: its transition table `P` (after the
Dietterich rewrite for that variant, which `TaxiVariant.make` applies), its start distribution
`initial_state_distrib` and its `fickle_probability`. Nothing about the dynamics is retyped.

The fickle passenger is not in `P`: `TaxiEnv.reset` sets a hidden flag with probability
`fickle_probability`, and the first `step` whose starting state has the passenger in the taxi
and which changes the taxi's position redraws the destination uniformly among the three other
landmarks (applied to the resulting state) and clears the flag. So for the fickle variants an
MDP state is an observation together with that hidden phase, `pending` (the redraw may still
happen); for the other variants the MDP states are the 500 observations themselves.

All returns are undiscounted (gamma = 1). Gymnasium's 200-step TimeLimit is ignored: it is not
part of the state, and the optimal policy ends its episodes long before it: an optimal dry
episode takes at most 18 steps, and under rain the chance that it has not finished after 200
steps is about 1e-37, so truncation changes the optimal values by nothing (dry) or a negligible
amount (rainy).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, decode, encode, start_states, variant
from taskhier.learning.dp import TabularMDP, horizon_evaluation, value_iteration

N_OBSERVATIONS = 500
N_ACTIONS = 6
#: Gymnasium's TimeLimit of Taxi-v4.
TIME_LIMIT = 200
#: Optimal actions are those whose Q is within this of the best.
TIE_TOLERANCE = 1e-9

#: One outcome of a (state, action): probability, next MDP state, reward, episode ends.
Outcome = tuple[float, int, float, bool]


@dataclass(frozen=True)
class TaxiModel:
    """A Taxi variant as a TabularMDP, with the meaning of its states.

    MDP state i is Gymnasium observation `observation[i]` in fickle phase `pending[i]`;
    `start[i]` is the probability that `reset` begins there. State numbering: observation
    + 500 × pending, so for the non-fickle variants MDP state = observation.
    """

    name: str
    mdp: TabularMDP
    observation: NDArray[np.int64]
    pending: NDArray[np.bool_]
    start: NDArray[np.float64]

    @property
    def fickle(self) -> bool:
        """Whether the states carry the hidden fickle phase."""
        return bool(self.pending.any())

    def state(self, observation: int, pending: bool = False) -> int:
        """The MDP state of an observation in a phase (pending only for fickle variants)."""
        if not 0 <= observation < N_OBSERVATIONS:
            raise ValueError(f"observation must lie in [0, {N_OBSERVATIONS}), got {observation}")
        if pending and not self.fickle:
            raise ValueError(f"variant {self.name!r} has no fickle phase")
        return observation + N_OBSERVATIONS * int(pending)


@dataclass(frozen=True)
class TaxiSolution:
    """The optimal values of a variant: V[S] and Q[S, A] over the model's MDP states."""

    model: TaxiModel
    values: NDArray[np.float64]
    q: NDArray[np.float64]
    sweeps: int


def taxi_mdp(name: str) -> TaxiModel:
    """The exact model of variant `name`, built from its Gymnasium environment."""
    env = variant(name).make()
    taxi: Any = env.unwrapped
    fickle = bool(taxi.fickle_passenger)
    phases = (False, True) if fickle else (False,)
    outcomes = [
        [_outcomes(taxi.P[obs][action], obs, pending) for action in range(N_ACTIONS)]
        for pending in phases
        for obs in range(N_OBSERVATIONS)
    ]
    initial = np.array(taxi.initial_state_distrib, dtype=np.float64)
    chance = float(taxi.fickle_probability)
    env.close()
    n_states = len(outcomes)
    width = max(len(cell) for row in outcomes for cell in row)
    prob = np.zeros((n_states, N_ACTIONS, width))
    next_state = np.zeros((n_states, N_ACTIONS, width), dtype=np.int64)
    reward = np.zeros((n_states, N_ACTIONS, width))
    terminal = np.ones((n_states, N_ACTIONS, width), dtype=np.bool_)
    for s, row in enumerate(outcomes):
        for a, cell in enumerate(row):
            for k, (p, s2, r, t) in enumerate(cell):
                prob[s, a, k], next_state[s, a, k], reward[s, a, k], terminal[s, a, k] = p, s2, r, t
    start = np.concatenate([(1.0 - chance) * initial, chance * initial]) if fickle else initial
    states = np.arange(n_states)
    mdp = TabularMDP(prob, next_state, reward, terminal)
    model = TaxiModel(
        name=name,
        mdp=mdp,
        observation=states % N_OBSERVATIONS,
        pending=states >= N_OBSERVATIONS,
        start=start,
    )
    for array in (mdp.prob, mdp.next_state, mdp.reward, mdp.terminal, mdp.action_mask):
        array.flags.writeable = False
    for array in (model.observation, model.pending, model.start):
        array.flags.writeable = False
    return model


def _outcomes(transitions: list[Outcome], obs: int, pending: bool) -> list[Outcome]:
    """The outcomes of one entry of `P` from (obs, pending), with the fickle redraw applied.

    Mirrors `TaxiEnv.step`: if the redraw is pending, the passenger is in the taxi in `obs`
    and an outcome moves the taxi, that outcome splits evenly over the three destinations
    other than the current one and lands in the spent phase; otherwise the phase carries over.
    """
    row, col, passenger, dest = decode(obs)
    result: list[Outcome] = []
    for p, successor, r, terminated in transitions:
        new_row, new_col, new_passenger, _ = decode(successor)
        if pending and passenger == IN_TAXI and (new_row, new_col) != (row, col):
            others = [d for d in range(len(LANDMARKS)) if d != dest]
            result.extend(
                (p / len(others), encode(new_row, new_col, new_passenger, d), r, terminated)
                for d in others
            )
        else:
            result.append((p, successor + N_OBSERVATIONS * int(pending), r, terminated))
    return result


@cache
def cached_model(name: str) -> TaxiModel:
    """`taxi_mdp(name)`, built once per name."""
    return taxi_mdp(name)


def policy_return(name: str, actions: Sequence[int], horizon: int = TIME_LIMIT) -> float:
    """The exact expected return, over the start distribution and within the time limit,
    of a stationary policy on observations (`actions[obs]`), hidden fickle phase included."""
    model = cached_model(name)
    if len(actions) != N_OBSERVATIONS:
        raise ValueError(f"a taxi policy gives {N_OBSERVATIONS} actions, got {len(actions)}")
    chosen = np.asarray(actions, dtype=np.int64)[model.observation]
    return float(model.start @ horizon_evaluation(model.mdp, chosen, horizon))


@cache
def optimal_solution(name: str) -> TaxiSolution:
    """Value iteration on the model of variant `name` (undiscounted; computed once per name).

    For the fickle variants the phase is hidden from an agent that sees only observations, so
    these optimal values, which know the phase, are an upper bound on what any policy on
    observations can achieve (such a policy is one of the policies of this MDP).
    """
    model = taxi_mdp(name)
    values, q, sweeps = value_iteration(model.mdp)
    values.flags.writeable = False
    q.flags.writeable = False
    return TaxiSolution(model=model, values=values, q=q, sweeps=sweeps)


def optimal_mean_return(name: str) -> float:
    """The exact optimal expected return over Gymnasium's start distribution (gamma = 1).

    The 300 start states are uniform; for the fickle variants each is split between the
    phases as `reset` does (pending with `fickle_probability`). The 200-step TimeLimit is
    ignored; the optimal policy practically never nears it (see the module docstring). For
    fickle variants this is an upper bound for agents that see only observations (see
    `optimal_solution`).
    """
    solution = optimal_solution(name)
    return float(solution.model.start @ solution.values)


def optimal_start_values(name: str) -> dict[int, float]:
    """The optimal expected return from each of the 300 start observations.

    For the fickle variants, the mixture over the phases that `reset` draws with that
    observation (an upper bound for observation-only agents, as for `optimal_mean_return`).
    """
    solution = optimal_solution(name)
    model = solution.model
    result = {}
    for obs in start_states():
        weights = np.where(model.observation == obs, model.start, 0.0)
        result[obs] = float(weights @ solution.values / weights.sum())
    return result


def optimal_policy(name: str) -> NDArray[np.int64]:
    """A greedy optimal action per observation [500] (the lowest-numbered among ties).

    Only for non-fickle variants, where the observation is the whole state.
    """
    solution = _observable_solution(name)
    policy: NDArray[np.int64] = np.argmax(solution.q, axis=1).astype(np.int64)
    policy.flags.writeable = False
    return policy


def optimal_actions(name: str, observation: int) -> tuple[int, ...]:
    """Every optimal action in an observation (Q within `TIE_TOLERANCE` of the best).

    Only for non-fickle variants, where the observation is the whole state.
    """
    solution = _observable_solution(name)
    q = solution.q[solution.model.state(observation)]
    return tuple(int(a) for a in np.flatnonzero(q >= q.max() - TIE_TOLERANCE))


def _observable_solution(name: str) -> TaxiSolution:
    solution = optimal_solution(name)
    if solution.model.fickle:
        raise ValueError(
            f"variant {name!r} has a hidden fickle phase, so the optimal action is not a "
            "function of the observation; use optimal_solution(name).q with model.state()"
        )
    return solution
