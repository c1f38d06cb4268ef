"""The hand-written learners of figure 5 against the library's: each is the floor its learner
is timed against only while it learns exactly the same, and the comparison doubles as an
independent check of flat Q and of MAXQ-Q (Dietterich's taxi hierarchy) in the library."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import flat_q_by_hand
import maxq_by_hand

STEPS = 4000


def test_flat_q_by_hand_takes_the_flat_learners_actions() -> None:
    for seed in (0, 1):
        assert flat_q_by_hand.same_decisions(STEPS, seed)


def test_maxq_by_hand_takes_the_learners_actions_and_learns_its_tables() -> None:
    for seed in (0, 1):
        assert maxq_by_hand.same_decisions(STEPS, seed)
        assert maxq_by_hand.same_values(STEPS, seed)


def test_the_comparison_tells_two_runs_apart() -> None:
    by_hand: list[int] = []
    other_seed: list[int] = []
    maxq_by_hand.run_by_hand(STEPS, 0, by_hand)
    maxq_by_hand.run_engine(STEPS, 1, other_seed)
    assert by_hand != other_seed
    flat_hand: list[int] = []
    flat_other: list[int] = []
    flat_q_by_hand.run_by_hand(STEPS, 0, flat_hand)
    flat_q_by_hand.run_engine(STEPS, 1, flat_other)
    assert flat_hand != flat_other
