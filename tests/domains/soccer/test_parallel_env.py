"""The match as a PettingZoo ParallelEnv."""

import numpy as np
from pettingzoo.test import parallel_api_test

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.nao.gait import stand_pose
from taskhier.domains.soccer.nao.joints import JOINTS
from taskhier.domains.soccer.parallel_env import OBSERVATION_SIZE, SoccerParallelEnv

RULES = MatchRules(half_seconds=2.0, ready_seconds=0.5, set_seconds=0.5)


def test_it_passes_pettingzoos_parallel_api_test() -> None:
    parallel_api_test(SoccerParallelEnv(RULES), num_cycles=200)


def test_observations_actions_and_the_end_of_a_match() -> None:
    env = SoccerParallelEnv(RULES, seed=2)
    observations, _ = env.reset()
    assert set(observations) == {"A1", "A2", "A3", "B1", "B2", "B3"}
    assert observations["A1"].shape == (OBSERVATION_SIZE,)
    stand = np.array([stand_pose()[j] for j in JOINTS], dtype=np.float32)
    steps = 0
    while env.agents:
        _, _, terminations, _, _ = env.step(dict.fromkeys(env.agents, stand))
        steps += 1
        assert steps < 2000
    assert all(terminations.values())
    assert steps * 0.01 > 2 * RULES.half_seconds
