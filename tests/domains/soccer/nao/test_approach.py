"""Walking at the ball: the approach to the kick spot, circling round it, searching."""

from __future__ import annotations

import pytest

from taskhier.domains.soccer.nao.approach import (
    CIRCLE_MARGIN,
    CIRCLE_NEAR,
    CIRCLE_START,
    CIRCLE_STOP,
    SIDE_STEP,
    approach_command,
    circle_command,
    should_circle,
)
from taskhier.domains.soccer.nao.kick_spot import KICK_X, KICK_Y
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_TURN


def test_far_from_the_spot_it_walks_at_full_speed_and_turns_towards_it() -> None:
    forward, left, turn = approach_command(1.0 + KICK_X, -KICK_Y, "R", 0.0)
    assert (forward, left, turn) == pytest.approx((MAX_FORWARD, 0.0, 0.0))
    forward, _, turn = approach_command(0.3, 0.8, "L", 0.0)
    assert turn == MAX_TURN and forward < 0.5 * MAX_FORWARD  # off to the side: slower


def test_near_the_spot_it_steps_onto_it_and_turns_slowly_to_the_goal() -> None:
    forward, left, turn = approach_command(KICK_X + 0.05, -KICK_Y + 0.05, "R", 1.0)
    assert 0.0 < forward <= 0.04
    assert left == SIDE_STEP
    assert turn == 0.1
    assert approach_command(KICK_X, -KICK_Y, "R", 0.0) == (0.0, 0.0, 0.0)


def test_circling_starts_and_stops_with_hysteresis() -> None:
    near = CIRCLE_NEAR - 0.05
    assert should_circle(False, near, CIRCLE_START + 0.1)
    assert not should_circle(False, near, CIRCLE_START - 0.1)
    assert should_circle(True, near, CIRCLE_STOP + 0.1)  # keeps going below the start
    assert not should_circle(True, near, CIRCLE_STOP - 0.1)
    assert should_circle(True, CIRCLE_NEAR + CIRCLE_MARGIN - 0.05, 1.0)
    assert not should_circle(False, CIRCLE_NEAR + 0.05, 1.0)


def test_circling_steps_to_the_goals_side_while_facing_the_ball() -> None:
    forward, left, turn = circle_command(0.25, 0.0, 1.0)
    assert forward == 0.0 and left == -SIDE_STEP and turn > 0.0
    forward, left, _ = circle_command(0.6, 0.0, -1.0)
    assert forward == 0.02 and left == SIDE_STEP
