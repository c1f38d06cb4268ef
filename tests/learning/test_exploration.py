"""Exploration tries every action of a state once before it weighs values."""

import numpy as np

from taskhier.learning.exploration import Boltzmann, EpsilonGreedy, greedy_index
from taskhier.learning.tables import UNTRIED


def test_an_untried_action_is_explored_first_but_never_greedy_while_one_was_tried() -> None:
    rng = np.random.default_rng(0)
    values = [-5.0, UNTRIED - 1.0, -2.0, UNTRIED]
    assert EpsilonGreedy(0.0).pick("M", values, rng) == 1
    assert Boltzmann(1.0).pick("M", values, rng) == 1
    assert greedy_index(values) == 2
    tried = [-5.0, -1.0, -2.0]
    assert EpsilonGreedy(0.0).pick("M", tried, rng) == 1
    picks = {Boltzmann(0.05).pick("M", tried, rng) for _ in range(50)}
    assert picks == {1}, "a cold Boltzmann is greedy"


def test_greedy_index_takes_the_first_of_equal_values_as_a_scan_does() -> None:
    rng = np.random.default_rng(3)
    for _ in range(500):
        values = [float(v) for v in rng.integers(-3, 3, size=int(rng.integers(1, 7)))]
        values = [-0.0 if v == 0 and rng.random() < 0.5 else v for v in values]
        scan = 0
        for i in range(1, len(values)):
            if values[i] > values[scan]:
                scan = i
        assert greedy_index(values) == scan
        assert greedy_index(tuple(values)) == scan
