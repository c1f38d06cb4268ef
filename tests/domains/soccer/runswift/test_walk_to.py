"""WalkTo's command towards a field pose."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_TURN, POWER_FORWARD
from taskhier.domains.soccer.runswift.walk_to import walk_to_command
from taskhier.perception import PoseEstimate

HOME = PoseEstimate(0.0, 0.0, 0.0, 0.05, "localised")


def test_far_away_it_turns_towards_the_target_and_walks_straight_in_power_mode() -> None:
    ahead = walk_to_command(HOME, (2.0, 0.0, 0.0))
    assert ahead == pytest.approx((POWER_FORWARD, 0.0, 0.0, False, 1.0))
    forward, left, turn, arrived, power = walk_to_command(HOME, (0.0, 2.0, 0.0))
    assert forward == 0.0 and left == 0.0 and turn == MAX_TURN and not arrived and power == 0.0
    veering = walk_to_command(HOME, (2.0, 0.6, 0.0))
    assert veering.turn > 0.1 and veering.power == 0.0 and veering.forward < MAX_FORWARD


def test_near_it_steps_onto_the_target_and_turns_to_its_heading() -> None:
    forward, left, turn, arrived, _ = walk_to_command(HOME, (0.2, -0.1, 0.4))
    assert (forward, left, turn) == pytest.approx((0.03, -0.03, 0.2)) and not arrived
    assert walk_to_command(HOME, (0.05, 0.0, 0.1)) == (0.0, 0.0, 0.0, True, 0.0)
    assert not walk_to_command(HOME, (0.05, 0.0, math.pi / 2.0))[3], "not yet facing its way"
