"""The state of play: READY → SET → PLAYING, goals, halves, penalties."""

import json

import pytest

from taskhier.domains.soccer.gamecontroller.controller import GameController, MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState, Penalty, decode, encode

RULES = MatchRules(half_seconds=60.0, ready_seconds=10.0, set_seconds=2.0)


def playing(now: float = 0.0) -> GameController:
    gc = GameController((5, 9), RULES)
    gc.start(now)
    gc.update(now + 10.0)
    gc.update(now + 12.0)
    return gc


def test_ready_then_set_then_playing_on_their_timers() -> None:
    gc = GameController((5, 9), RULES)
    assert gc.state is GameState.INITIAL
    gc.start(0.0)
    gc.update(9.9)
    assert gc.state is GameState.READY
    gc.update(10.0)
    assert gc.state is GameState.SET
    gc.update(12.0)
    assert gc.state is GameState.PLAYING
    with pytest.raises(ValueError, match="needs INITIAL"):
        gc.start(13.0)


def test_a_goal_returns_to_ready_and_the_conceding_team_kicks_off() -> None:
    gc = playing()
    gc.goal(5, 20.0)
    assert gc.state is GameState.READY
    assert gc.kicking_team == 9
    assert gc.score_text() == "5 1 : 0 9"
    with pytest.raises(ValueError, match="only count while PLAYING"):
        gc.goal(9, 21.0)
    with pytest.raises(ValueError, match="team 7 does not play"):
        playing().goal(7, 30.0)


def test_the_half_clock_runs_only_while_playing_and_halves_end() -> None:
    gc = playing()
    gc.update(42.0)
    assert gc.secs_remaining == pytest.approx(30.0)
    gc.update(72.0)
    assert gc.state is GameState.INITIAL and gc.half == 2
    assert gc.kicking_team == 9, "the other team kicks off the second half"
    gc.start(80.0)
    gc.update(90.0)
    gc.update(92.0)
    gc.update(200.0)
    assert gc.state is GameState.FINISHED
    assert [e for _, e in gc.events][-1] == "FINISHED: final whistle"


def test_penalties_last_thirty_seconds_unless_manual() -> None:
    gc = playing()
    gc.penalise(9, 2, Penalty.LEAVING_THE_FIELD, 20.0)
    packet = decode(encode(gc.data(25.0)))
    robot = packet.teams[1].players[1]
    assert robot.penalty == Penalty.LEAVING_THE_FIELD and robot.secs_till_unpenalised == 25
    gc.update(49.9)
    assert gc.penalty_of(9, 2) is Penalty.LEAVING_THE_FIELD
    gc.update(50.0)
    assert gc.penalty_of(9, 2) is Penalty.NONE
    gc.penalise(5, 1, Penalty.MANUAL, 51.0)
    gc.update(500.0)
    assert gc.penalty_of(5, 1) is Penalty.NONE, "a half's end clears penalties"
    with pytest.raises(ValueError, match="player numbers are 1..3"):
        gc.penalise(5, 4, Penalty.PUSHING, 1.0)


@pytest.mark.parametrize("version", [7, 18])
def test_packets_carry_the_state_of_play(version: int) -> None:
    gc = GameController((5, 9), RULES, version=version)
    gc.start(0.0)
    gc.update(10.0)
    gc.update(12.0)
    gc.goal(9, 15.0)
    data = decode(encode(gc.data(15.0)))
    assert data.version == version
    assert data.state == GameState.READY
    assert data.kicking_team == (5 if version == 18 else 0), "v7 names the kick-off colour"
    assert [t.team_number for t in data.teams] == [5, 9]
    assert [t.score for t in data.teams] == [0, 1]
    assert data.first_half and data.players_per_team == 3


def test_changes_are_flagged_for_immediate_broadcast() -> None:
    gc = playing()
    gc.changed = False
    gc.update(13.0)
    assert not gc.changed
    gc.penalise(5, 3, Penalty.PUSHING, 14.0)
    assert gc.changed


def test_a_restored_snapshot_plays_on_exactly_like_the_original() -> None:
    gc = playing()
    gc.penalise(9, 2, Penalty.LEAVING_THE_FIELD, 13.0)
    gc.penalise(5, 1, Penalty.MANUAL, 13.5)
    gc.update(14.25)
    copy = GameController((5, 9), RULES)
    copy.restore(json.loads(json.dumps(gc.snapshot())))
    assert copy.snapshot() == gc.snapshot()
    assert encode(copy.data(15.0)) == encode(gc.data(15.0))
    for now in (20.0, 43.0, 44.0, 80.0):
        for controller in (gc, copy):
            controller.update(now)
        assert copy.snapshot() == gc.snapshot()
    assert copy.state is GameState.INITIAL and copy.half == 2
    assert copy.penalty_of(5, 1) is Penalty.NONE
