"""A whole (short) match in one process, and the team messages it carries between robots."""

import io
import math
from pathlib import Path

import pytest

from taskhier.domains.soccer.comms import (
    IDEAL,
    DeliveryModel,
    LockstepPort,
    PoseReport,
    Report,
    TeamMessage,
    Transport,
    decode,
    encode,
)
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import MatchResult, Talker, play_match, standing_team
from taskhier.domains.soccer.record import GameRow, read_record
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame

RULES = MatchRules(half_seconds=5.0, ready_seconds=1.0, set_seconds=0.5)


def test_a_match_runs_through_both_halves_and_logs_deterministically(tmp_path: Path) -> None:
    logs = []
    for _ in range(2):
        record = io.StringIO()
        result = play_match(standing_team, standing_team, rules=RULES, seed=4, record=record)
        logs.append(record.getvalue())
    assert logs[0] == logs[1]
    (tmp_path / "match.jsonl").write_text(logs[0])
    rows = read_record(tmp_path / "match.jsonl").rows
    games = [row.text for row in rows if isinstance(row, GameRow)]
    assert games[-1] == "FINISHED: final whistle"
    assert any("half-time" in g for g in games)
    assert result.score == {"A": 0, "B": 0} and result.falls == 0
    assert result.simulated_seconds > 2 * RULES.half_seconds
    assert result.realtime_factor > 1.0


def test_recording_beliefs_every_tick_leaves_the_match_as_it_was() -> None:
    from taskhier.domains.soccer.runswift.team import RunswiftTeam

    rules = MatchRules(halves=1, half_seconds=3.0, ready_seconds=1.0, set_seconds=0.5)
    outcomes = []
    for record in (None, io.StringIO()):
        result = play_match(
            RunswiftTeam(), standing_team, rules=rules, seed=5, record=record, record_rate=100
        )
        outcomes.append({**result.to_json(), "wall_seconds": 0, "realtime_factor": 0})
    assert outcomes[0] == outcomes[1]


class Chatty:
    """A robot that sends a message every tick and keeps what its frames carried; with
    ``impostor`` its messages claim to come from player ``impostor``."""

    def __init__(self, team: int, player: int, impostor: int | None = None) -> None:
        self.team, self.player = team, player
        self.sender = player if impostor is None else impostor
        self.seq = 0
        self.heard: list[tuple[float, bytes]] = []

    def act(self, frame: SensorFrame) -> JointCommand:
        self.heard.extend((frame.time, packet) for packet in frame.team_packets)
        report = Report(ball=None, pose=PoseReport(0.0, 0.0, 0.0))
        packet = encode(TeamMessage(self.team, self.sender, self.seq, frame.time, report))
        self.seq += 1
        return JointCommand(messages=(packet,))


def chatter(
    comms: DeliveryModel, impostor: int | None = None
) -> tuple[dict[int, Chatty], MatchResult]:
    """A short match of team A's chatty robots (player 3 an impostor if asked)."""
    robots: dict[int, Chatty] = {}

    def make(team: int, attack: float, player: int) -> Chatty:
        robots[player] = Chatty(team, player, impostor if player == 3 else None)
        return robots[player]

    rules = MatchRules(halves=1, half_seconds=1.0, ready_seconds=0.5, set_seconds=0.2)
    return robots, play_match(make, standing_team, rules=rules, seed=1, comms=comms)


def test_the_match_carries_each_message_to_the_teammates_frames_after_its_latency() -> None:
    model = DeliveryModel(latency=0.05, jitter=0.0, loss=0.0, rate_hz=math.inf)
    robots, result = chatter(model)
    for player, robot in robots.items():
        assert robot.heard, f"player {player} heard nobody"
        for now, packet in robot.heard:
            message = decode(packet)
            assert message.player != player and message.team == robot.team
            assert now == pytest.approx(message.time + 0.05), "after the latency, not before"
    counts = result.messages["A"]
    assert counts["sent"] == sum(r.seq for r in robots.values())
    assert counts["delivered"] == 2 * counts["sent"] and counts["lost"] == 0
    assert result.messages["B"]["sent"] == 0, "the standing team says nothing"


def test_messages_that_are_not_the_robots_own_are_dropped_and_counted() -> None:
    robots, result = chatter(IDEAL, impostor=2)
    assert all(decode(p).player == 1 for _, p in robots[2].heard), "nothing claiming to be 2"
    assert result.messages["A"]["rejected"] == robots[3].seq > 0


def test_a_talking_controller_is_given_a_transport_with_the_matchs_rate_limit() -> None:
    ports: list[Transport] = []

    class Listener:
        def connect(self, transport: Transport) -> None:
            ports.append(transport)

        def act(self, frame: SensorFrame) -> JointCommand:
            return JointCommand()

    assert isinstance(Listener(), Talker)
    rules = MatchRules(halves=1, half_seconds=0.1, ready_seconds=0.0, set_seconds=0.0)
    play_match(lambda n, a, p: Listener(), standing_team, rules=rules, comms=IDEAL)
    assert len(ports) == 3 and all(isinstance(p, LockstepPort) for p in ports)
    assert all(p.ready(0.0) and p.send(b"", 0.0) and p.ready(0.0) for p in ports), "no limit"
