"""What a robot keeps of its teammates' messages: the newest one, its age, and staleness."""

import math

import pytest

from taskhier.domains.soccer.comms.board import STALE_AFTER, TeammateBoard
from taskhier.domains.soccer.comms.message import (
    BallReport,
    PoseReport,
    Report,
    TeamMessage,
    encode,
)

TEAM = 4
POSE = PoseReport(0.0, 0.0, 0.0)


def packet(
    player: int,
    seq: int,
    time: float,
    distance: float | None = 2.0,
    *,
    team: int = TEAM,
    fallen: bool = False,
    penalised: bool = False,
) -> bytes:
    ball = None if distance is None else BallReport(distance, 0.0, 0.1)
    report = Report(ball=ball, pose=POSE, fallen=fallen, penalised=penalised)
    return encode(TeamMessage(team, player, seq, time, report))


def test_a_teammate_is_stale_until_heard_and_after_stale_after() -> None:
    board = TeammateBoard(TEAM, 1)
    assert board.stale(2, 0.0) and board.age(2, 0.0) is None and board.last(2) is None
    assert board.ball_distance(2, 0.0) == math.inf, "missing: infinity"
    assert board.feed(packet(2, 0, 4.9), now=5.0)
    assert board.age(2, 5.25) == pytest.approx(0.25), "counted from its arrival"
    assert board.ball_distance(2, 5.0 + STALE_AFTER) == pytest.approx(2.0)
    assert board.stale(2, 5.0 + STALE_AFTER + 0.01)
    assert board.ball_distance(2, 5.0 + STALE_AFTER + 0.01) == math.inf, "stale: infinity"
    assert board.last(2) is not None, "the last message is kept when stale"
    assert board.feed(packet(2, 1, 7.0), now=7.0)
    assert not board.stale(2, 7.5)


@pytest.mark.parametrize(
    "raw",
    [
        packet(2, 0, 1.0, distance=None),
        packet(2, 0, 1.0, fallen=True),
        packet(2, 0, 1.0, penalised=True),
    ],
    ids=["not seen", "fallen", "penalised"],
)
def test_a_teammate_without_the_ball_or_out_of_play_is_at_infinity(raw: bytes) -> None:
    board = TeammateBoard(TEAM, 1)
    assert board.feed(raw, 1.0)
    assert board.ball_distance(2, 1.0) == math.inf


def test_the_nearest_ball_distance_of_the_fresh_teammates() -> None:
    board = TeammateBoard(TEAM, 2, stale_after=0.5)
    board.feed(packet(1, 0, 0.0, 0.5), 0.0)
    board.feed(packet(3, 0, 0.4, 1.5), 0.4)
    assert board.teammates == (1, 3)
    assert board.nearest_ball_distance(0.4) == pytest.approx(0.5)
    assert board.nearest_ball_distance(0.4, among=(3,)) == pytest.approx(1.5)
    assert board.nearest_ball_distance(0.6) == pytest.approx(1.5), "player 1 has gone stale"
    assert board.nearest_ball_distance(1.0) == math.inf


def test_a_reordered_message_cannot_replace_a_newer_one() -> None:
    board = TeammateBoard(TEAM, 1)
    assert board.feed(packet(2, 5, 1.0, 1.0), 1.05)
    assert not board.feed(packet(2, 4, 0.8, 3.0), 1.06)
    assert not board.feed(packet(2, 5, 1.0, 1.0), 1.07), "a duplicate"
    assert board.rejected == {"old": 2}
    assert board.ball_distance(2, 1.1) == pytest.approx(1.0)
    assert board.age(2, 1.1) == pytest.approx(0.05)


def test_a_restarted_teammate_is_heard_though_its_numbers_start_again() -> None:
    board = TeammateBoard(TEAM, 1)
    board.feed(packet(2, 900, 30.0), 30.0)
    assert board.feed(packet(2, 0, 31.0, 0.7), 31.0)
    assert board.ball_distance(2, 31.0) == pytest.approx(0.7)


def test_bad_foreign_and_own_datagrams_are_counted_never_raised() -> None:
    board = TeammateBoard(TEAM, 1)
    bad = [b"", b"\0" * 41, packet(2, 0, 0.0)[:-1], packet(2, 0, 0.0, team=TEAM + 1)]
    for raw in [*bad, packet(1, 0, 0.0)]:
        assert board.feed(raw, 0.0) is False
    assert board.rejected == {"size": 2, "header": 1, "team": 1, "self": 1}
    assert board.accepted == 0 and board.teammates == ()


def test_stale_after_must_be_positive() -> None:
    with pytest.raises(ValueError, match="stale_after"):
        TeammateBoard(TEAM, 1, stale_after=0.0)


def test_the_nearest_ball_distance_is_the_smallest_ball_distance_at_any_moment() -> None:
    import random

    rng = random.Random(5)
    for _ in range(200):
        board = TeammateBoard(TEAM, rng.choice((1, 2)), stale_after=0.5)
        for seq in range(rng.randrange(6)):
            board.feed(
                packet(
                    rng.choice((1, 2, 3)),
                    seq,
                    seq * 0.2,
                    rng.choice((None, rng.uniform(0.0, 5.0))),
                    fallen=rng.random() < 0.2,
                    penalised=rng.random() < 0.2,
                ),
                seq * 0.2,
            )
        now = rng.uniform(0.0, 2.0)
        for among in (None, (1, 3), (2,), ()):
            players = board.teammates if among is None else among
            expected = min(
                (board.ball_distance(p, now) for p in players if p != board.player),
                default=math.inf,
            )
            assert board.nearest_ball_distance(now, among) == expected
