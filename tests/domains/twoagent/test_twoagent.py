"""Two agents with independent rewards: the ⊗ value is the sum of the parts."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from taskhier.domains.twoagent import TwoCorridorsEnv, exact_value, joint_values, twoagent_problem
from taskhier.learning import Boltzmann, HierarchicalLearner, evaluate
from taskhier.learning.graph import Context


def test_the_environment_reports_each_agents_reward() -> None:
    check_env(TwoCorridorsEnv(), skip_render_check=True)
    env = TwoCorridorsEnv(length_a=3, length_b=3)
    env.reset(options={"start": (1, 0)})
    _, reward, terminated, _, info = env.step(np.array([2, 2]))
    assert info["rewards"] == {"a": -1.0, "b": -2.0} and reward == -3.0 and not terminated
    _, reward, terminated, _, info = env.step(np.array([2, 2]))
    assert info["rewards"] == {"a": 0.0, "b": -2.0}, "a finished agent costs nothing"
    assert terminated


@pytest.mark.parametrize("method", ["maxq", "smdp"])
def test_the_learned_concurrent_value_is_the_sum_of_the_parts(method: str) -> None:
    problem = twoagent_problem(4, 3)
    learner = HierarchicalLearner(
        problem, method=method, alpha=0.5, seed=0, exploration=Boltzmann(5.0, 0.99, 0.01)
    )
    while learner.steps < 6_000:
        learner.run_episode()
    concurrent = learner.root.actions[0]
    for a, b in problem.starts:
        sensors = {"a": a, "b": b}
        joint = learner.action_value(learner.root, Context(), concurrent, sensors, True)
        assert joint == pytest.approx(exact_value(4, 3, a, b), rel=0.01), (a, b)
    assert evaluate(problem).mean == pytest.approx(problem.optimum)


def test_value_iteration_on_the_joint_mdp_matches_the_closed_form() -> None:
    values = joint_values(5, 4)
    assert len(values) == 20
    for (a, b), value in values.items():
        assert value == pytest.approx(exact_value(5, 4, a, b)), (a, b)
