import pytest

from taskhier.domains.soccer.learned import TreePolicy
from taskhier.domains.soccer.learned.distil import distil_kick
from taskhier.domains.soccer.learned.features import KickView, cell_of
from taskhier.domains.soccer.learned.training import KickLearner
from taskhier.domains.soccer.nao.kick_spot import KICK_X
from taskhier.policies import DecisionTree


def learner_kicking_right_of_centre() -> KickLearner:
    """Values that kick with the right foot when the ball is right of the feet and close to
    the kick spot's x, and approach elsewhere, with views spread over the cells."""
    learner = KickLearner()
    for i in range(-8, 9):
        for j in range(-6, 7):
            ahead, side = i * 0.012, j * 0.018
            cell = cell_of(KICK_X + ahead, side, 0.0)
            kick = -0.02 <= ahead <= 0.035 and side < -0.03
            learner.values[cell] = [0.5, -1.0, 2.0 if kick else -1.0]
            learner.visits[cell] = [5, 0, 5]
            learner.note(cell, {"ahead": ahead, "side": side, "goal": 0.0, "ball_dist": 0.2})
    return learner


def test_the_tree_agrees_with_the_values_and_reads_back_from_its_text() -> None:
    result = distil_kick(learner_kicking_right_of_centre(), max_depth=4, min_samples_leaf=1)
    assert result.agreement >= 0.95
    text = str(result.tree)
    assert DecisionTree.parse(text) == result.tree
    chooser = TreePolicy(text)
    near = KickView(KICK_X, -0.055, 0.2, 0.0, True, "approach", "R")
    far_left = KickView(KICK_X + 0.09, 0.09, 0.3, 0.0, True, "approach", "R")
    assert chooser(near) == "kick(R)"
    assert chooser(far_left) == "approach"


def test_values_that_never_kick_have_nothing_to_distil() -> None:
    learner = KickLearner()
    learner.learn((1, 1, 1), 0, 1.0, None)
    learner.visits[(1, 1, 1)] = [5, 0, 0]
    learner.note((1, 1, 1), {"ahead": 0.0, "side": 0.0, "goal": 0.0, "ball_dist": 0.2})
    with pytest.raises(ValueError, match="train longer"):
        distil_kick(learner)
