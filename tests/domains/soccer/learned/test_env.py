import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from taskhier.domains.soccer.learned.env import SUCCESS_BONUS, TIME_COST, KickEnv
from taskhier.domains.soccer.learned.features import ACTIONS, DECISION_DISTANCE


@pytest.fixture
def env():
    made = KickEnv()
    yield made
    made.close()


def test_gymnasium_accepts_the_environment(env: KickEnv) -> None:
    check_env(env, skip_render_check=True)


def test_an_episode_is_decisions_near_the_ball_until_the_kick_or_the_timeout(
    env: KickEnv,
) -> None:
    obs, info = env.reset(seed=2)
    assert env.observation_space.contains(obs)
    assert obs[3] <= DECISION_DISTANCE and info["phase"] in ("approach", "ready")
    steps, total = 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(0)  # approach: kicks when ready
        steps += 1
        total += reward
        assert env.observation_space.contains(obs)
        if terminated or truncated:
            break
        assert reward == pytest.approx(-TIME_COST * info["seconds"])
    if terminated:
        outcome = info["outcome"]
        assert info["outcome"] is not None
        assert (
            reward >= outcome["progress"] + SUCCESS_BONUS * outcome["success"] - 2 * TIME_COST * 5
        )
    assert steps > 1
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)


def test_a_kick_far_from_the_ball_misses_and_the_episode_goes_on(env: KickEnv) -> None:
    env.reset(seed=3)
    _, reward, terminated, truncated, info = env.step(ACTIONS.index("kick(L)"))
    if not truncated:
        assert not terminated  # no success: the Striker approaches again
        assert info["kicks"] == 1
        assert reward < 0  # the kick's seconds, and the ball hardly moved
    obs, _ = env.reset()  # the next ball, in the same world
    assert env.observation_space.contains(obs)


def test_one_seed_gives_one_episode() -> None:
    runs = []
    for _ in range(2):
        env = KickEnv()
        try:
            obs, _ = env.reset(seed=7)
            trace = [obs]
            for _ in range(20):
                obs, reward, terminated, truncated, _ = env.step(0)
                trace += [obs, np.float32(reward)]
                if terminated or truncated:
                    break
            runs.append(np.concatenate([np.atleast_1d(t) for t in trace]))
        finally:
            env.close()
    assert np.array_equal(runs[0], runs[1])


def test_an_unknown_action_is_refused(env: KickEnv) -> None:
    env.reset(seed=1)
    with pytest.raises(ValueError, match="action"):
        env.step(7)
