"""Stepping away from a robot in the way."""

from __future__ import annotations

from taskhier.domains.soccer.nao.approach import SIDE_STEP
from taskhier.domains.soccer.nao.avoid import (
    AVOID_BEARING,
    AVOID_CLEAR,
    AVOID_DISTANCE,
    avoid_command,
    blocked,
    should_avoid,
)


def test_a_robot_close_in_front_or_beside_blocks_and_one_behind_does_not() -> None:
    assert blocked((AVOID_DISTANCE - 0.01, 0.0))
    assert blocked((AVOID_DISTANCE - 0.01, AVOID_BEARING - 0.1))
    assert not blocked((AVOID_DISTANCE - 0.01, AVOID_BEARING + 0.1))
    assert not blocked((AVOID_DISTANCE + 0.01, 0.0))
    assert not blocked(None)


def test_stepping_away_goes_on_until_the_robot_is_clear() -> None:
    between = (0.5 * (AVOID_DISTANCE + AVOID_CLEAR), 0.0)
    assert not should_avoid(False, between)
    assert should_avoid(True, between)
    assert not should_avoid(True, (AVOID_CLEAR + 0.01, 0.0))


def test_it_steps_aside_away_from_the_robot_and_back_when_very_close() -> None:
    assert avoid_command((AVOID_DISTANCE - 0.01, 0.3)) == (0.0, -SIDE_STEP, 0.0)
    assert avoid_command((AVOID_DISTANCE - 0.1, -0.3)) == (-0.02, SIDE_STEP, 0.0)
