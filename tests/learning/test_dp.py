"""Exact value iteration and policy evaluation on MDPs whose values are known in closed form."""

import numpy as np
import pytest

from taskhier.learning.dp import (
    ConvergenceError,
    NotEpisodicError,
    TabularMDP,
    horizon_evaluation,
    policy_evaluation,
    value_iteration,
)

FORWARD, STAY = 0, 1


def chain(n: int = 3) -> TabularMDP:
    """States 0..n-1 in a row; FORWARD moves one state right (ending the episode off the last
    state), STAY stays. Every step costs 1, so V(s) = -(n - s)."""
    prob = np.ones((n, 2, 1))
    next_state = np.zeros((n, 2, 1), dtype=np.int64)
    terminal = np.zeros((n, 2, 1), dtype=bool)
    for s in range(n):
        next_state[s, FORWARD, 0] = min(s + 1, n - 1)
        terminal[s, FORWARD, 0] = s == n - 1
        next_state[s, STAY, 0] = s
    return TabularMDP(prob, next_state, -np.ones((n, 2, 1)), terminal)


def coin(p: float, q: float) -> TabularMDP:
    """Two states; action 0 ends the episode with probability p from state 0 (q from state 1),
    otherwise goes to the other state, at cost 1. Action 1 ends it surely but costs 10."""
    prob = np.array([[[p, 1 - p], [1.0, 0.0]], [[q, 1 - q], [1.0, 0.0]]])
    next_state = np.array([[[0, 1], [0, 0]], [[1, 0], [1, 1]]])
    reward = np.array([[[-1.0, -1.0], [-10.0, 0.0]], [[-1.0, -1.0], [-10.0, 0.0]]])
    terminal = np.array([[[True, False], [True, True]], [[True, False], [True, True]]])
    return TabularMDP(prob, next_state, reward, terminal)


def random_mdp(
    seed: int, n_states: int = 30, n_actions: int = 4, n_outcomes: int = 3
) -> TabularMDP:
    rng = np.random.default_rng(seed)
    prob = rng.dirichlet(np.ones(n_outcomes), size=(n_states, n_actions))
    next_state = rng.integers(0, n_states, size=(n_states, n_actions, n_outcomes))
    reward = -rng.uniform(0.1, 2.0, size=(n_states, n_actions, n_outcomes))
    terminal = rng.random((n_states, n_actions, n_outcomes)) < 0.05
    return TabularMDP(prob, next_state, reward, terminal)


def test_deterministic_chain_value_is_minus_the_distance() -> None:
    values, q, sweeps = value_iteration(chain())
    np.testing.assert_allclose(values, [-3.0, -2.0, -1.0])
    np.testing.assert_allclose(q[:, STAY], values - 1.0)
    assert (np.argmax(q, axis=1) == FORWARD).all()
    assert sweeps == 4, "three sweeps to propagate the distances, one to see nothing change"


def test_retrying_until_success_with_probability_p_costs_one_over_p() -> None:
    p = 0.25
    values, q, _ = value_iteration(coin(p, p))
    np.testing.assert_allclose(values, [-1 / p, -1 / p], atol=1e-8)
    assert (np.argmax(q, axis=1) == 0).all()


def test_two_state_stochastic_values_match_the_linear_equations() -> None:
    # V0 = -1 + (1 - p) V1 and V1 = -1 + (1 - q) V0.
    p, q = 0.3, 0.6
    v0 = -(2 - p) / (1 - (1 - p) * (1 - q))
    v1 = -1 + (1 - q) * v0
    values, _, _ = value_iteration(coin(p, q))
    np.testing.assert_allclose(values, [v0, v1], atol=1e-8)


def test_an_expensive_sure_exit_wins_when_retrying_is_worse() -> None:
    values, q, _ = value_iteration(coin(0.05, 0.05))
    np.testing.assert_allclose(values, [-10.0, -10.0])
    assert (np.argmax(q, axis=1) == 1).all()


def test_discounting_shrinks_the_cost_of_the_distance() -> None:
    gamma = 0.9
    values, _, _ = value_iteration(chain(), gamma=gamma)
    distance = np.array([3, 2, 1])
    np.testing.assert_allclose(values, -(1 - gamma**distance) / (1 - gamma))


def test_discounting_gives_a_never_ending_loop_a_finite_value() -> None:
    gamma = 0.5
    values = policy_evaluation(chain(), np.full(3, STAY), gamma=gamma)
    np.testing.assert_allclose(values, -1 / (1 - gamma), atol=1e-9)


@pytest.mark.parametrize(("gamma", "seed"), [(1.0, 0), (1.0, 1), (0.9, 2)])
def test_policy_evaluation_of_the_greedy_policy_gives_the_optimal_values(
    gamma: float, seed: int
) -> None:
    mdp = random_mdp(seed)
    values, q, _ = value_iteration(mdp, gamma=gamma)
    greedy = np.argmax(q, axis=1)
    np.testing.assert_allclose(policy_evaluation(mdp, greedy, gamma=gamma), values, atol=1e-8)
    # Exactly: V = (I - gamma P_pi)^-1 r_pi for the greedy policy.
    states = np.arange(mdp.n_states)
    transition = np.zeros((mdp.n_states, mdp.n_states))
    weight = mdp.prob[states, greedy] * ~mdp.terminal[states, greedy]
    np.add.at(transition, (states[:, None], mdp.next_state[states, greedy]), weight)
    reward = np.sum(mdp.prob[states, greedy] * mdp.reward[states, greedy], axis=1)
    exact = np.linalg.solve(np.eye(mdp.n_states) - gamma * transition, reward)
    np.testing.assert_allclose(values, exact, atol=1e-7)
    # And no single-state deviation improves on it (Bellman optimality).
    assert (q <= values[:, None] + 1e-8).all()


def test_a_worse_policy_evaluates_lower() -> None:
    mdp = coin(0.3, 0.6)
    values, _, _ = value_iteration(mdp)
    sure_exit = policy_evaluation(mdp, np.array([1, 1]))
    np.testing.assert_allclose(sure_exit, [-10.0, -10.0])
    assert (sure_exit < values).all()


def test_an_improper_policy_is_refused_under_no_discounting() -> None:
    with pytest.raises(NotEpisodicError, match=r"never ends the episode from 1 state.*first: 0"):
        policy_evaluation(chain(), np.array([STAY, FORWARD, FORWARD]))
    with pytest.raises(NotEpisodicError, match="from 3 state"):
        policy_evaluation(chain(), np.array([FORWARD, FORWARD, STAY]))


def test_a_state_that_can_never_end_is_refused_by_value_iteration() -> None:
    mdp = chain()
    terminal = np.zeros_like(mdp.terminal)
    stuck = TabularMDP(mdp.prob, mdp.next_state, mdp.reward, terminal)
    with pytest.raises(NotEpisodicError, match="from 3 state"):
        value_iteration(stuck)


def test_a_rewarding_loop_hits_the_sweep_cap() -> None:
    mdp = chain()
    reward = np.where(mdp.next_state == np.arange(3)[:, None, None], 1.0, -1.0)
    greedy_forever = TabularMDP(mdp.prob, mdp.next_state, reward, mdp.terminal)
    with pytest.raises(ConvergenceError, match="did not converge in 500 sweeps"):
        value_iteration(greedy_forever, max_sweeps=500)


def test_invalid_actions_are_never_chosen() -> None:
    mdp = coin(0.05, 0.05)
    valid = np.array([[True, False], [True, True]])
    restricted = TabularMDP(mdp.prob, mdp.next_state, mdp.reward, mdp.terminal, valid)
    values, q, _ = value_iteration(restricted)
    assert q[0, 1] == -np.inf
    assert values[0] < -10.0 and values[1] == pytest.approx(-10.0)
    with pytest.raises(ValueError, match="invalid action 1 in state 0"):
        policy_evaluation(restricted, np.array([1, 1]))


def test_malformed_models_are_rejected() -> None:
    mdp = chain()
    with pytest.raises(ValueError, match="sum to"):
        TabularMDP(mdp.prob * 0.5, mdp.next_state, mdp.reward, mdp.terminal)
    with pytest.raises(ValueError, match="next_state must lie"):
        TabularMDP(mdp.prob, mdp.next_state + 5, mdp.reward, mdp.terminal)
    with pytest.raises(ValueError, match="no valid action"):
        TabularMDP(mdp.prob, mdp.next_state, mdp.reward, mdp.terminal, np.zeros((3, 2), bool))
    with pytest.raises(ValueError, match="gamma"):
        value_iteration(mdp, gamma=0.0)


def test_a_horizon_evaluates_even_a_policy_that_never_ends() -> None:
    mdp = chain(3)
    stay = np.full(3, STAY)
    assert horizon_evaluation(mdp, stay, 7).tolist() == [-7.0, -7.0, -7.0]
    forward = np.full(3, FORWARD)
    assert horizon_evaluation(mdp, forward, 2).tolist() == [-2.0, -2.0, -1.0]
    assert horizon_evaluation(mdp, forward, 50).tolist() == policy_evaluation(mdp, forward).tolist()
    with pytest.raises(ValueError, match="horizon must be at least 1"):
        horizon_evaluation(mdp, forward, 0)
