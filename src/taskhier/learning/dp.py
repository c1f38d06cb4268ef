"""Exact dynamic programming for small finite episodic MDPs given as tables.

The solvers here give the ground truth that learning is measured against: the optimal values
of a domain small enough to enumerate (Taxi has 500 observations), and the value of any fixed
policy. A model lists, for every state and action, up to K outcomes, each with a probability,
a next state, a reward and whether that transition ends the episode. Unused outcome slots carry
probability 0, so actions with different numbers of outcomes share one array.

Both solvers sweep all states at once with numpy. Undiscounted problems (gamma = 1) are the
stochastic shortest path case: the values are finite when the episode can always be ended. So,
before sweeping, the solvers check that from every state some sequence of transitions of
positive probability reaches an episode end (for value iteration under some choice of actions,
for policy evaluation under the given policy) and refuse the problem otherwise. A problem that
passes the check can still diverge (a loop with a positive reward makes the optimum infinite),
which the sweep cap turns into an error instead of a hang.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

#: How far the outcome probabilities of a valid (state, action) may be from summing to 1.
PROBABILITY_TOLERANCE = 1e-9


class NotEpisodicError(ValueError):
    """Under gamma = 1, some state can never reach an episode end, so its return diverges."""


class ConvergenceError(RuntimeError):
    """The sweeps hit their cap before the values settled."""


@dataclass(frozen=True)
class TabularMDP:
    """A finite MDP with S states, A actions and at most K outcomes per (state, action).

    `prob[s, a, k]` is the probability of outcome k of action a in state s, which moves to
    `next_state[s, a, k]`, earns `reward[s, a, k]` and ends the episode if `terminal[s, a, k]`
    (the next state is then not bootstrapped from). `valid[s, a]`, if given, marks the actions
    allowed in each state; the others are ignored (and their probabilities need not sum to 1).
    The arrays are converted to float64 / int64 / bool and checked on construction.
    """

    prob: NDArray[np.float64]
    next_state: NDArray[np.int64]
    reward: NDArray[np.float64]
    terminal: NDArray[np.bool_]
    valid: NDArray[np.bool_] | None = None

    def __post_init__(self) -> None:
        prob = np.asarray(self.prob, dtype=np.float64)
        if prob.ndim != 3:
            raise ValueError(f"prob must have shape [S, A, K], got shape {prob.shape}")
        n_states, n_actions, _ = prob.shape
        next_state = np.asarray(self.next_state, dtype=np.int64)
        reward = np.asarray(self.reward, dtype=np.float64)
        terminal = np.asarray(self.terminal, dtype=np.bool_)
        for name, array in (("next_state", next_state), ("reward", reward), ("terminal", terminal)):
            if array.shape != prob.shape:
                raise ValueError(f"{name} has shape {array.shape}, prob has {prob.shape}")
        valid = (
            np.ones((n_states, n_actions), dtype=np.bool_)
            if self.valid is None
            else np.asarray(self.valid, dtype=np.bool_)
        )
        if valid.shape != (n_states, n_actions):
            raise ValueError(f"valid must have shape {(n_states, n_actions)}, got {valid.shape}")
        if not valid.any(axis=1).all():
            state = int(np.flatnonzero(~valid.any(axis=1))[0])
            raise ValueError(f"state {state} has no valid action")
        if (prob < 0).any():
            raise ValueError("probabilities must be non-negative")
        totals = prob.sum(axis=2)
        bad = valid & (np.abs(totals - 1.0) > PROBABILITY_TOLERANCE)
        if bad.any():
            s, a = (int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"outcome probabilities of state {s}, action {a} sum to {totals[s, a]}"
            )
        if ((next_state < 0) | (next_state >= n_states)).any():
            raise ValueError(f"next_state must lie in [0, {n_states})")
        object.__setattr__(self, "prob", prob)
        object.__setattr__(self, "next_state", next_state)
        object.__setattr__(self, "reward", reward)
        object.__setattr__(self, "terminal", terminal)
        object.__setattr__(self, "valid", valid)

    @property
    def n_states(self) -> int:
        return int(self.prob.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.prob.shape[1])

    @property
    def action_mask(self) -> NDArray[np.bool_]:
        """`valid`, which construction always fills in (all True when not given)."""
        assert self.valid is not None
        return self.valid


def value_iteration(
    mdp: TabularMDP,
    gamma: float = 1.0,
    tol: float = 1e-10,
    max_sweeps: int = 100_000,
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Optimal values V[S], action values Q[S, A] and the number of sweeps used.

    Starts from V = 0 and applies the Bellman optimality backup to all states per sweep until
    no value changes by more than `tol`. Q of an invalid action is -inf. With gamma = 1 every
    state must be able to reach an episode end (else `NotEpisodicError`); if the values have
    not settled after `max_sweeps` sweeps (e.g. a rewarding loop) `ConvergenceError` is raised.
    """
    _check_parameters(gamma, tol, max_sweeps)
    mask = mdp.action_mask
    if gamma == 1.0:
        _require_episodic(mdp, mask, "no choice of actions ends")
    expected_reward, weight = _backup_terms(mdp, gamma)
    values = np.zeros(mdp.n_states)
    for sweep in range(1, max_sweeps + 1):
        q = expected_reward + np.sum(weight * values[mdp.next_state], axis=2)
        q[~mask] = -np.inf
        updated = q.max(axis=1)
        change = float(np.max(np.abs(updated - values)))
        values = updated
        if change <= tol:
            return values, q, sweep
    raise ConvergenceError(
        f"value iteration did not converge in {max_sweeps} sweeps (last change {change:.3g})"
    )


def policy_evaluation(
    mdp: TabularMDP,
    policy: NDArray[np.integer],
    gamma: float = 1.0,
    tol: float = 1e-10,
    max_sweeps: int = 100_000,
) -> NDArray[np.float64]:
    """The expected return V[S] of the deterministic policy (one action per state).

    Iterates V <- r_pi + gamma P_pi V from V = 0 over all states at once until no value changes
    by more than `tol`. With gamma = 1 the policy must be proper, i.e. able to end the episode
    from every state; an improper one is refused with `NotEpisodicError` up front, since its
    return from the looping states is not defined (it diverges as soon as the loop costs
    anything). `ConvergenceError` is raised if `max_sweeps` sweeps do not suffice.
    """
    _check_parameters(gamma, tol, max_sweeps)
    actions = np.asarray(policy)
    if actions.shape != (mdp.n_states,) or not np.issubdtype(actions.dtype, np.integer):
        raise ValueError(f"policy must be {mdp.n_states} integer actions, got {actions.shape}")
    if ((actions < 0) | (actions >= mdp.n_actions)).any():
        raise ValueError(f"policy actions must lie in [0, {mdp.n_actions})")
    states = np.arange(mdp.n_states)
    if not mdp.action_mask[states, actions].all():
        state = int(np.flatnonzero(~mdp.action_mask[states, actions])[0])
        raise ValueError(f"policy takes invalid action {actions[state]} in state {state}")
    if gamma == 1.0:
        chosen = np.zeros_like(mdp.action_mask)
        chosen[states, actions] = True
        _require_episodic(mdp, chosen, "the policy never ends")
    expected_reward, weight = _backup_terms(mdp, gamma)
    reward_pi = expected_reward[states, actions]
    weight_pi = weight[states, actions]
    next_pi = mdp.next_state[states, actions]
    values = np.zeros(mdp.n_states)
    for _ in range(max_sweeps):
        updated: NDArray[np.float64] = reward_pi + np.sum(weight_pi * values[next_pi], axis=1)
        change = float(np.max(np.abs(updated - values)))
        values = updated
        if change <= tol:
            return values
    raise ConvergenceError(
        f"policy evaluation did not converge in {max_sweeps} sweeps (last change {change:.3g})"
    )


def _check_parameters(gamma: float, tol: float, max_sweeps: int) -> None:
    if not 0.0 < gamma <= 1.0:
        raise ValueError(f"gamma must lie in (0, 1], got {gamma}")
    if not tol > 0.0:
        raise ValueError(f"tol must be positive, got {tol}")
    if max_sweeps < 1:
        raise ValueError(f"max_sweeps must be at least 1, got {max_sweeps}")


def _backup_terms(mdp: TabularMDP, gamma: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Expected immediate reward [S, A] and the bootstrap weight gamma * prob * (not terminal)."""
    expected_reward = np.sum(mdp.prob * mdp.reward, axis=2)
    weight = gamma * mdp.prob * ~mdp.terminal
    return expected_reward, weight


def _require_episodic(mdp: TabularMDP, allowed: NDArray[np.bool_], failing: str) -> None:
    """Raise unless every state can reach an episode end using only the `allowed` actions.

    Backward reachability over transitions of positive probability: a state can end the
    episode if an allowed action has a terminating outcome or an outcome leading to a state
    that can. At most S rounds, each vectorised over all states.
    """
    possible = (mdp.prob > 0) & allowed[:, :, None]
    can_end = np.asarray((possible & mdp.terminal).any(axis=(1, 2)))
    while True:
        grown = can_end | np.asarray((possible & can_end[mdp.next_state]).any(axis=(1, 2)))
        if (grown == can_end).all():
            break
        can_end = grown
    if not can_end.all():
        stuck = np.flatnonzero(~can_end)
        raise NotEpisodicError(
            f"with gamma = 1, {failing} the episode from {stuck.size} state(s) "
            f"(first: {int(stuck[0])}), so their return diverges or is undefined"
        )


def horizon_evaluation(
    mdp: TabularMDP, policy: NDArray[np.integer], horizon: int, gamma: float = 1.0
) -> NDArray[np.float64]:
    """The expected return V[S] of a deterministic policy over at most `horizon` steps.

    This is what an episode cut by a time limit earns, so it is defined for every policy,
    one that never ends the episode included (a greedy policy caught in a loop earns the
    loop's cost until the limit): `horizon` backups from V = 0.
    """
    if horizon < 1:
        raise ValueError(f"horizon must be at least 1, got {horizon}")
    _check_parameters(gamma, 1.0, 1)
    actions = np.asarray(policy)
    if actions.shape != (mdp.n_states,) or not np.issubdtype(actions.dtype, np.integer):
        raise ValueError(f"policy must be {mdp.n_states} integer actions, got {actions.shape}")
    states = np.arange(mdp.n_states)
    expected_reward, weight = _backup_terms(mdp, gamma)
    reward_pi = expected_reward[states, actions]
    weight_pi = weight[states, actions]
    next_pi = mdp.next_state[states, actions]
    values = np.zeros(mdp.n_states)
    for _ in range(horizon):
        values = reward_pi + np.sum(weight_pi * values[next_pi], axis=1)
    return values
