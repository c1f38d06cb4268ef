"""The corridor environment and its closed-form optimum."""

import pytest
from gymnasium.utils.env_checker import check_env

from taskhier.domains.corridor import CorridorEnv, corridor_problem, optimal_return


def test_it_is_a_valid_gymnasium_environment() -> None:
    check_env(CorridorEnv(), skip_render_check=True)


def test_walking_right_reaches_the_end_in_the_optimal_number_of_steps() -> None:
    env = CorridorEnv(length=5)
    env.reset(options={"start": 1})
    total, done = 0.0, False
    while not done:
        _, reward, done, _, _ = env.step(1)
        total += float(reward)
    assert total == optimal_return(5, 1) == -3.0
    env.reset(options={"start": 0})
    assert env.step(0)[0] == 0, "the wall holds"
    with pytest.raises(ValueError, match="at least 2 cells"):
        CorridorEnv(length=1)


def test_the_problem_knows_its_optimum() -> None:
    assert corridor_problem(length=6).optimum == pytest.approx(-3.0)
