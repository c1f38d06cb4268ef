"""The kick spot and the kicking foot."""

from __future__ import annotations

from taskhier.domains.soccer.nao.kick_spot import (
    KICK_AHEAD,
    KICK_BEHIND,
    KICK_SIDE,
    KICK_X,
    KICK_Y,
    LEG_SWITCH,
    kick_spot_error,
    kickable,
    kicking_leg,
)


def test_the_spot_is_ahead_and_to_the_kicking_foots_side() -> None:
    assert kick_spot_error(KICK_X, KICK_Y, "L") == (0.0, 0.0)
    assert kick_spot_error(KICK_X, -KICK_Y, "R") == (0.0, 0.0)
    assert kickable(KICK_X, KICK_Y, "L") and not kickable(KICK_X, KICK_Y, "R")


def test_the_tolerances_and_their_slack() -> None:
    assert kickable(KICK_X + KICK_AHEAD * 0.9, -KICK_Y, "R")
    assert not kickable(KICK_X + KICK_AHEAD * 1.1, -KICK_Y, "R")
    assert not kickable(KICK_X - KICK_BEHIND * 1.1, -KICK_Y, "R")
    assert not kickable(KICK_X, -KICK_Y + KICK_SIDE * 1.1, "R")
    assert kickable(KICK_X, -KICK_Y + KICK_SIDE * 1.1, "R", slack=1.2)


def test_the_kicking_foot_follows_the_ball_with_a_dead_band() -> None:
    assert kicking_leg("R", 1.5 * LEG_SWITCH) == "L"
    assert kicking_leg("L", -1.5 * LEG_SWITCH) == "R"
    assert kicking_leg("R", 0.5 * LEG_SWITCH) == "R"
    assert kicking_leg("L", -0.5 * LEG_SWITCH) == "L"
