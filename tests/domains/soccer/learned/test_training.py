import json
from pathlib import Path

import pytest

from taskhier.domains.soccer.learned.env import KickEnv
from taskhier.domains.soccer.learned.features import ACTIONS
from taskhier.domains.soccer.learned.training import KickLearner, executed_action, train


def test_an_update_moves_towards_reward_plus_the_best_next_value() -> None:
    learner = KickLearner(alpha=0.3, epsilon=0.0, kick_prior=-1.0)
    a, b = (1, 1, 1), (2, 2, 2)
    learner.values[b] = [2.0, -1.0, 3.0]
    learner.learn(a, 0, -0.1, b)  # first visit: rate 1, the prior is replaced
    assert learner.values[a] == pytest.approx([-0.1 + 3.0, -1.0, -1.0])
    learner.learn(a, 2, 4.0, None)  # terminal: no next value
    learner.learn(a, 2, 2.0, None)  # second visit: rate 1/2, the mean of the outcomes
    assert learner.values[a][2] == pytest.approx(3.0)
    for _ in range(3):
        learner.learn(a, 2, 2.0, None)  # visits 3 to 5: rate 1/3, then the floor 0.3
    assert learner.values[a][2] == pytest.approx(2.0 + (3.0 - 2.0) * (2 / 3) * 0.7 * 0.7)
    assert learner.visits[a] == [1, 0, 5]


def test_the_greedy_policy_kicks_only_where_kicks_were_tried() -> None:
    learner = KickLearner(kick_prior=5.0)  # an untried kick looks best, yet is not taken
    learner.learn((1, 1, 1), 0, -0.5, None)
    assert learner.policy().action_in((1, 1, 1)) == "approach"
    learner.learn((1, 1, 1), 1, 10.0, None)
    assert learner.policy().action_in((1, 1, 1)) == "kick(L)"


def test_approach_in_the_ready_phase_is_learned_as_the_kick_it_runs() -> None:
    assert executed_action(0, {"phase": "ready", "leg": "R"}) == ACTIONS.index("kick(R)")
    assert executed_action(0, {"phase": "approach", "leg": "R"}) == 0
    assert executed_action(1, {"phase": "ready", "leg": "R"}) == 1


def test_a_checkpoint_reads_back_equal_and_bad_ones_name_the_field(tmp_path: Path) -> None:
    learner = KickLearner(alpha=0.3, epsilon=0.05, seed=4)
    learner.learn((0, 1, 2), 1, -0.7, None)
    learner.note((0, 1, 2), {"ahead": 0.01, "side": -0.05, "goal": 0.1, "ball_dist": 0.2})
    learner.episodes.append({"kicked": True, "success": False, "progress": 0.0})
    path = tmp_path / "k.json"
    learner.save(path)
    again = KickLearner.load(path)
    assert again.to_json() == learner.to_json()
    data = json.loads(path.read_text())
    data["cells"][0]["values"] = [0.0, float("nan"), 0.0]
    with pytest.raises(ValueError, match=r"cells\[0\]"):
        KickLearner.from_json(data, "k.json")
    with pytest.raises(ValueError, match="format"):
        KickLearner.from_json({"format": "other"}, "k.json")
    path.write_text("{")
    with pytest.raises(ValueError, match="k.json"):
        KickLearner.load(path)


def test_training_runs_episodes_in_the_simulator_until_the_ticks() -> None:
    env = KickEnv()
    try:
        learner = train(KickLearner(seed=1, epsilon=0.2), 1500, env=env)
    finally:
        env.close()
    assert learner.ticks >= 1500 and learner.episodes
    assert learner.decisions >= len(learner.episodes)
    assert sum(sum(v) for v in learner.visits.values()) == learner.decisions
    assert all(len(v) <= 8 for v in learner.views.values())
