"""Evaluate learned policies by running them in the engine, polling or hierarchically."""

from __future__ import annotations

import statistics
from dataclasses import dataclass

from taskhier.core.hierarchy import Hierarchy
from taskhier.execution.engine import Engine, Mode
from taskhier.learning.problem import Problem


@dataclass(frozen=True)
class Evaluation:
    """Mean return of the greedy policy over the problem's start states (`episodes` run; 0
    with no `stdev` when it was evaluated from the problem's model)."""

    mean: float
    episodes: int
    exact: bool
    mode: str
    stdev: float


def evaluate(
    problem: Problem,
    *,
    flat: bool = False,
    mode: Mode | str = Mode.POLLING,
    repeats: int = 1,
    seed: int = 10_000,
    max_steps: int = 200,
) -> Evaluation:
    """Run every start state `repeats` times in a fresh engine and average the returns.

    For a deterministic problem one run per start state is the exact mean return. A policy
    that decides from the sensors alone (polling, flat) on a problem with `exact_return` is
    read off the engine one observation at a time and evaluated exactly instead.
    """
    if flat:
        if problem.flat is None:
            raise ValueError(f"problem {problem.name!r} has no flat module")
        hierarchy = Hierarchy(problem.flat, sensors=problem.hierarchy.sensors)
    else:
        hierarchy = problem.hierarchy
    engine = Engine(hierarchy, mode=mode)
    if problem.exact_return is not None and (flat or engine.mode is Mode.POLLING):
        actions = []
        for obs in problem.observations:
            engine.reset()
            actions.append(problem.encode(engine.tick(problem.sensors(obs))))
        mean = problem.exact_return(actions)
        return Evaluation(mean, 0, True, engine.mode.value, float("nan"))
    env = problem.make_env()
    returns: list[float] = []
    episode = 0
    for _ in range(repeats if not problem.deterministic else 1):
        for start in problem.starts:
            env.reset(seed=seed + episode)
            episode += 1
            obs = problem.place(env, start)
            engine.reset()
            total = 0.0
            for _ in range(max_steps):
                command = engine.tick(problem.sensors(obs))
                obs, reward, terminated, truncated, _ = env.step(problem.encode(command))
                total += float(reward)
                if terminated or truncated or engine.done:
                    break
            returns.append(total)
    return Evaluation(
        mean=statistics.fmean(returns),
        episodes=len(returns),
        exact=problem.deterministic,
        mode=engine.mode.value,
        stdev=statistics.pstdev(returns),
    )
