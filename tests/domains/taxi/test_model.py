"""The exact Taxi models against Gymnasium's own environment, and their optimal returns."""

from collections import Counter, defaultdict
from typing import Any

import numpy as np
import pytest

from taskhier.domains.taxi.env import (
    EAST,
    IN_TAXI,
    NORTH,
    PICKUP,
    SOUTH,
    VARIANTS,
    WEST,
    decode,
    encode,
    start_states,
    variant,
)
from taskhier.domains.taxi.model import (
    N_OBSERVATIONS,
    TaxiModel,
    optimal_actions,
    optimal_mean_return,
    optimal_policy,
    optimal_solution,
    optimal_start_values,
    taxi_mdp,
)
from taskhier.learning.dp import policy_evaluation

FICKLE = [name for name, v in VARIANTS.items() if v.fickle_passenger]
PLAIN = [name for name, v in VARIANTS.items() if not v.fickle_passenger]


def outcomes(model: TaxiModel, state: int, action: int) -> list[tuple[float, int, float, bool]]:
    """The model's outcomes of (state, action) with positive probability, as in Gymnasium's P."""
    mdp = model.mdp
    return sorted(
        (float(p), int(s2), float(r), bool(t))
        for p, s2, r, t in zip(
            mdp.prob[state, action],
            mdp.next_state[state, action],
            mdp.reward[state, action],
            mdp.terminal[state, action],
            strict=True,
        )
        if p > 0
    )


def gym_outcomes(taxi: Any, obs: int, action: int) -> list[tuple[float, int, float, bool]]:
    return sorted((float(p), int(s2), float(r), bool(t)) for p, s2, r, t in taxi.P[obs][action])


def test_the_dry_optimum_is_the_reference_value() -> None:
    assert optimal_mean_return("dry") == pytest.approx(7.93, abs=0.005)


@pytest.mark.parametrize("name", PLAIN)
def test_the_model_is_gymnasiums_table_for_every_state_and_action(name: str) -> None:
    model = taxi_mdp(name)
    taxi = variant(name).make().unwrapped
    assert model.mdp.n_states == N_OBSERVATIONS and not model.fickle
    for obs in range(N_OBSERVATIONS):
        for action in range(6):
            assert outcomes(model, obs, action) == gym_outcomes(taxi, obs, action), (obs, action)


@pytest.mark.parametrize("name", FICKLE)
def test_outside_the_redraw_the_fickle_model_is_gymnasiums_table(name: str) -> None:
    model = taxi_mdp(name)
    taxi = variant(name).make().unwrapped
    for obs in range(N_OBSERVATIONS):
        for action in range(6):
            expected = gym_outcomes(taxi, obs, action)
            assert outcomes(model, model.state(obs), action) == expected
            if decode(obs)[2] != IN_TAXI:
                shifted = sorted((p, s2 + N_OBSERVATIONS, r, t) for p, s2, r, t in expected)
                assert outcomes(model, model.state(obs, pending=True), action) == shifted


def test_the_start_distribution_is_resets() -> None:
    starts = start_states()
    dry = taxi_mdp("dry").start
    assert np.flatnonzero(dry).tolist() == sorted(starts)
    np.testing.assert_allclose(dry[starts], 1 / 300)
    fickle = taxi_mdp("rainy-fickle")
    assert fickle.start[fickle.pending].sum() == pytest.approx(0.3)
    np.testing.assert_allclose(fickle.start[:N_OBSERVATIONS] + fickle.start[N_OBSERVATIONS:], dry)


#: (observation, action) pairs whose one-step distribution is checked against the real env:
#: moves with the passenger aboard (the redraw), a move blocked by a wall, a pickup.
ONE_STEP_CASES = [
    (encode(0, 0, IN_TAXI, 3), SOUTH),
    (encode(2, 2, IN_TAXI, 1), NORTH),
    (encode(0, 1, IN_TAXI, 2), EAST),  # a wall east of (0, 1): dry, the taxi stays put
    (encode(3, 1, IN_TAXI, 0), EAST),
    (encode(4, 3, 3, 0), PICKUP),
    (encode(1, 3, 0, 2), WEST),  # passenger outside: no redraw, the phase stays pending
]


@pytest.mark.parametrize("name", FICKLE)
@pytest.mark.parametrize("pending", [True, False])
def test_one_step_distribution_matches_the_real_env(name: str, pending: bool) -> None:
    """Put the real env in (observation, hidden flag), step it many times, compare frequencies
    of (next observation, reward, terminated, flag after) with the model's probabilities."""
    model = taxi_mdp(name)
    env = variant(name).make()
    env.reset(seed=12345)
    taxi: Any = env.unwrapped
    n = 3000
    for obs, action in ONE_STEP_CASES:
        counts: Counter[tuple[int, float, bool, bool]] = Counter()
        for _ in range(n):
            taxi.s, taxi.fickle_step = obs, pending
            next_obs, reward, terminated, _, _ = taxi.step(action)
            counts[next_obs, float(reward), terminated, taxi.fickle_step] += 1
        expected: defaultdict[tuple[int, float, bool, bool], float] = defaultdict(float)
        for p, s2, r, t in outcomes(model, model.state(obs, pending), action):
            expected[int(model.observation[s2]), r, t, bool(model.pending[s2])] += p
        assert set(counts) <= set(expected), (obs, action)
        for key, p in expected.items():
            tolerance = 5 * np.sqrt(p * (1 - p) / n) + 1 / n
            assert abs(counts[key] / n - p) <= tolerance, (obs, action, key, p, counts[key] / n)
    env.close()


@pytest.mark.parametrize("name", FICKLE)
def test_following_the_phase_aware_optimum_in_the_real_env_earns_the_optimal_mean(
    name: str,
) -> None:
    """Whole episodes from reset, acting greedily on (observation, the env's hidden flag)."""
    solution = optimal_solution(name)
    model = solution.model
    env = variant(name).make()
    returns = []
    pending_at_reset = 0
    for episode in range(1500):
        obs, _ = env.reset(seed=episode)
        taxi: Any = env.unwrapped
        pending_at_reset += taxi.fickle_step
        total, done = 0.0, False
        while not done:
            action = int(np.argmax(solution.q[model.state(obs, taxi.fickle_step)]))
            obs, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            assert not truncated
            done = terminated
        returns.append(total)
    env.close()
    standard_error = np.std(returns) / np.sqrt(len(returns))
    assert np.mean(returns) == pytest.approx(optimal_mean_return(name), abs=5 * standard_error)
    assert pending_at_reset / len(returns) == pytest.approx(0.3, abs=0.06)


def test_greedy_dry_policy_in_the_real_env_earns_each_start_value_exactly() -> None:
    policy = optimal_policy("dry")
    values = optimal_start_values("dry")
    env = variant("dry").make()
    env.reset(seed=0)
    taxi: Any = env.unwrapped
    for start in start_states():
        taxi.s, obs, total, terminated = start, start, 0.0, False
        for _ in range(200):
            obs, reward, terminated, _, _ = taxi.step(int(policy[obs]))
            total += float(reward)
            if terminated:
                break
        assert terminated and total == values[start], start
    env.close()


def test_every_optimal_action_includes_the_greedy_one_and_ties_exist() -> None:
    policy = optimal_policy("dry")
    solution = optimal_solution("dry")
    ties = 0
    for obs in start_states():
        best = optimal_actions("dry", obs)
        assert int(policy[obs]) == best[0]
        assert (solution.q[obs, list(best)] == solution.values[obs]).all()
        ties += len(best) > 1
    assert ties > 0, "many dry starts have two equally short routes"
    assert optimal_actions("dry", encode(0, 0, 0, 3)) == (PICKUP,)


def test_observation_policies_are_refused_where_the_phase_is_hidden() -> None:
    with pytest.raises(ValueError, match="hidden fickle phase"):
        optimal_policy("fickle")
    with pytest.raises(ValueError, match="no fickle phase"):
        taxi_mdp("dry").state(0, pending=True)


def test_dietterichs_rewards_cost_exactly_one_everywhere() -> None:
    dry = optimal_solution("dry").values
    dietterich = optimal_solution("dietterich").values
    np.testing.assert_allclose(dietterich, dry - 1.0, atol=1e-9)
    assert optimal_mean_return("dietterich") == pytest.approx(optimal_mean_return("dry") - 1)


def test_rain_never_helps_and_every_optimum_is_finite() -> None:
    dry = optimal_start_values("dry")
    rainy = optimal_start_values("rainy")
    assert all(rainy[s] <= dry[s] + 1e-9 for s in dry)
    assert optimal_mean_return("rainy") < optimal_mean_return("dry") - 1
    for name in VARIANTS:
        values = optimal_solution(name).values
        assert np.isfinite(values).all()
        mean = np.mean(list(optimal_start_values(name).values()))
        assert mean == pytest.approx(optimal_mean_return(name))


@pytest.mark.parametrize("name", ["rainy", "rainy-fickle"])
def test_evaluating_the_greedy_policy_gives_back_the_optimal_values(name: str) -> None:
    solution = optimal_solution(name)
    greedy = np.argmax(solution.q, axis=1)
    values = policy_evaluation(solution.model.mdp, greedy)
    np.testing.assert_allclose(values, solution.values, atol=1e-8)
