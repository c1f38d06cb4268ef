"""Flat Q-learning on Taxi-v4 written by hand: the floor that figure 5 measures the engine's
flat learner against.

The loop below is `FlatQLearner`'s algorithm without the engine, the hierarchy or the
module: the same ε-greedy draws from the same numpy generator, the first untried action
before the greedy one, known self-loops ranked last, the rate of each entry's n-th update,
the terminal update and the greedy flush at a truncation. `same_decisions` runs both on
one seed and compares every action taken, so the floor is known to learn what the engine's
learner learns before it is timed.

Usage: python benchmarks/flat_q_by_hand.py [--steps 20000] [--json]   # checks, then times it
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable

import numpy as np
from by_hand import rate, same_actions, train_noting

from taskhier.core.actions import Primitive
from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.hierarchy import build_flat_taxi
from taskhier.learning.experiment import RunConfig, build_learner
from taskhier.learning.rates import TABLED
from taskhier.learning.tables import LOOPING, UNTRIED, UNTRIED_LIMIT

#: The configuration figure 5 trains flat Q with.
CONFIG = RunConfig("taxi", "dry", "flat", alpha=0.5)


def run_by_hand(steps: int, seed: int = 0, taken: list[int] | None = None) -> int:
    """Train for at least ``steps`` primitive steps (whole episodes); the steps taken. Each
    action goes to ``taken`` when given."""
    problem = taxi_problem(CONFIG.variant)
    rate = CONFIG.make_rate()
    rates = rate.table()
    epsilon = CONFIG.epsilon
    gamma = problem.gamma
    env = problem.make_env()
    step = env.step
    rng = np.random.default_rng(seed)
    uniform, integers = rng.random, rng.integers
    rows: dict[int, tuple[list[float], list[int]]] = {}
    loops: dict[tuple[int, int], bool] = {}
    masked: dict[int, list[float]] = {}
    record = taken.append if taken is not None else None
    # The environment's action for each of the flat module's actions, in the table's order.
    env_action = [int(a.value) for a in build_flat_taxi().actions if isinstance(a, Primitive)]
    done = 0
    episodes = 0

    def mask(state: int) -> None:
        values = rows[state][0]
        if any(loops.get((state, i)) for i in range(6)):
            masked[state] = [LOOPING if loops.get((state, i)) else v for i, v in enumerate(values)]
        else:
            masked.pop(state, None)

    def unmask(last: tuple[list[float], list[int], int, int]) -> None:
        stale = masked.get(last[3])
        if stale is not None and not loops.get((last[3], last[2])):
            stale[last[2]] = last[0][last[2]]

    while done < steps:
        state, _ = env.reset(seed=seed if episodes == 0 else None)
        last: tuple[list[float], list[int], int, int] | None = None
        reward = 0.0
        flushing = False
        while True:
            found = rows.get(state)
            if found is None:
                found = rows[state] = ([UNTRIED] * 6, [0] * 6)
            values, visits = found
            ranked = masked.get(state, values)
            if last is not None:
                was_values, was_visits, i, before = last
                key = (before, i)
                was = loops.get(key)
                if was is not False:
                    stayed = state == before and reward < 0
                    now = stayed if was is None else was and stayed
                    if now != was:
                        loops[key] = now
                        if now or was:
                            mask(before)
                    ranked = masked.get(state, values)
                top = max(ranked)
                target = reward + gamma * (0.0 if top <= UNTRIED_LIMIT else top)
                n = was_visits[i] = was_visits[i] + 1
                if n == 1:
                    was_values[i] = target
                else:
                    step_size = rates[n] if n < TABLED else rate(n)
                    was_values[i] += step_size * (target - was_values[i])
            if flushing:  # a truncated episode's last update, made without exploring
                assert last is not None  # a truncation follows a step
                unmask(last)
                break
            if uniform() < epsilon:
                index = int(integers(6))
            elif min(ranked) <= UNTRIED_LIMIT:
                index = next(
                    (i for i, v in enumerate(ranked) if LOOPING / 2 < v <= UNTRIED_LIMIT),
                    ranked.index(max(ranked)),
                )
            else:
                index = ranked.index(max(ranked))
            if last is not None:
                stale = masked.get(last[3])
                if stale is not None and not loops.get((last[3], last[2])):
                    stale[last[2]] = last[0][last[2]]
            last = (values, visits, index, state)
            action = env_action[index]
            if record is not None:
                record(action)
            state, gained, terminated, truncated, _ = step(action)
            reward = float(gained)
            done += 1
            if terminated:  # the last update, towards the reward alone
                n = visits[index] = visits[index] + 1
                if n == 1:
                    values[index] = reward
                else:
                    step_size = rates[n] if n < TABLED else rate(n)
                    values[index] += step_size * (reward - values[index])
                unmask(last)
                break
            flushing = truncated
        episodes += 1
    return done


def run_engine(steps: int, seed: int = 0, taken: list[int] | None = None) -> int:
    """The engine's flat learner on the same configuration; its actions go to ``taken``."""
    learner = build_learner(CONFIG, taxi_problem(CONFIG.variant), seed=seed)
    train_noting(learner, steps, taken)
    return learner.steps


def same_decisions(steps: int, seed: int = 0) -> bool:
    """Whether the hand-written loop and the engine's flat learner take the same actions."""
    return same_actions(run_by_hand, run_engine, steps, seed)


def rate_by_hand(steps: int, clock: Callable[[], float]) -> float:
    """Primitive steps per second of the hand-written loop."""
    return rate(run_by_hand, steps, clock)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args()
    same = same_decisions(args.steps)
    by_hand = rate_by_hand(args.steps, time.process_time)
    if args.json:
        print(json.dumps({"same_decisions": same, "steps_per_cpu_second": by_hand}))
    else:
        print("same decisions as the engine's flat learner:", same)
        print(f"by hand: {by_hand:.0f} steps/s (CPU)")


if __name__ == "__main__":
    main()
