"""Algorithm 1 as the roles evaluate it, and the roles' goals from the Role."""

from __future__ import annotations

import math

from taskhier.domains.soccer.runswift.perception import Ball
from taskhier.domains.soccer.runswift.role import (
    BALL_FORGOTTEN,
    algorithm_1,
    role_distance,
    striker_yields,
    supporter_takes_over,
)
from taskhier.domains.soccer.runswift.striker import StrikerState
from taskhier.domains.soccer.runswift.supporter import SupporterState
from taskhier.perception import BallEstimate
from taskhier.policies import ROLE_CONSTANTS, role_tree


def ball(distance: float, age: float = 0.0) -> Ball:
    return Ball(BallEstimate(distance, 0.0, 0.0, 0.0, 0.01, age, "far"), 0.0, 0.0)


def test_the_role_distance_is_the_trackers_until_the_ball_is_forgotten() -> None:
    assert role_distance(ball(1.5, BALL_FORGOTTEN - 0.1)) == 1.5
    assert role_distance(ball(1.5, BALL_FORGOTTEN + 0.1)) == math.inf


def test_algorithm_1_keeps_a_role_within_its_hysteresis() -> None:
    pick = algorithm_1(role_tree(ROLE_CONSTANTS).compile("attrs"))
    t1, t2 = ROLE_CONSTANTS["T1"], ROLE_CONSTANTS["T2"]
    # A striker hands over only when the teammate is nearer by more than T1...
    assert pick("striker", ball(2.0), 2.0 - 0.9 * t1) == "striker"
    assert pick("striker", ball(2.0), 2.0 - 1.1 * t1) == "supporter"
    # ...and a supporter takes over once it is nearer than the teammate + T2.
    assert pick("supporter", ball(2.0), 2.0 - 0.5 * t2) == "striker"
    assert pick("supporter", ball(2.0), 2.0 - 1.5 * t2) == "supporter"
    assert pick("supporter", ball(2.0, BALL_FORGOTTEN + 1.0), 3.0) == "supporter"


def test_the_goals_end_a_role_when_algorithm_1_picks_the_other() -> None:
    assert striker_yields(StrikerState("approach", "L", True, "supporter"))
    assert not striker_yields(StrikerState("approach", "L", True))
    assert supporter_takes_over(SupporterState((0.0, 0.0, 0.0), "striker", False))
    assert not supporter_takes_over(SupporterState((0.0, 0.0, 0.0), "supporter", False))
