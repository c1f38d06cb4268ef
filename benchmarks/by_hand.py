"""What the hand-written learners of figure 5 share: the library's learner trained with its
actions noted, the comparison of two runs' actions, and the timing of a hand-written loop."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol


class Learner(Protocol):
    """The part of the library's learners the floors drive."""

    env: Any
    steps: int

    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]: ...


Run = Callable[[int, int, "list[int] | None"], int]


def train_noting(learner: Learner, steps: int, taken: list[int] | None) -> None:
    """Train `learner` for at least `steps` primitive steps (whole episodes), each action it
    sends the environment appended to `taken` when given."""
    if taken is not None:
        env_step = learner.env.step

        def noted(action: int) -> Any:
            taken.append(action)
            return env_step(action)

        learner.env.step = noted
    while learner.steps < steps:
        learner.run_episode()


def same_actions(by_hand: Run, by_library: Run, steps: int, seed: int) -> bool:
    """Whether the two runs send the environment the same actions, step by step."""
    mine: list[int] = []
    theirs: list[int] = []
    by_hand(steps, seed, mine)
    by_library(steps, seed, theirs)
    return mine == theirs


def rate(run: Run, steps: int, clock: Callable[[], float]) -> float:
    """Primitive steps per second (of `clock`) of one run on seed 0."""
    started = clock()
    done = run(steps, 0, None)
    return done / (clock() - started)
