"""Robot controllers and the GameController in their own processes: identical matches,
real UDP, robot failures survived, GameController failures reported, clean shutdowns."""

import dataclasses
import io
import multiprocessing
import time

import pytest

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.runtime.gamecontroller_process import GameControllerError
from taskhier.domains.soccer.runtime.processes import (
    GAMECONTROLLER,
    play_match_processes,
    udp_rows,
)
from taskhier.domains.soccer.runtime.wire import (
    command_from_bytes,
    command_to_bytes,
    frame_from_bytes,
    frame_to_bytes,
)
from taskhier.domains.soccer.sim.interface import JointCommand
from taskhier.domains.soccer.sim.world import World

RULES = MatchRules(half_seconds=2.0, ready_seconds=1.0, set_seconds=0.5)
ROBOTS = ["A1", "A2", "A3", "B1", "B2", "B3"]


def test_frames_and_commands_cross_the_wire_exactly() -> None:
    world = World(seed=1)
    world.start()
    for _ in range(40):
        frames = world.step({})
    frame = frames["A2"]
    assert frame.camera_frame or frame.sightings == ()
    assert frame_from_bytes(frame_to_bytes(frame)) == frame
    talking = dataclasses.replace(frame, team_packets=(b"\x00\xffTHTM", b""))
    assert frame_from_bytes(frame_to_bytes(talking)) == talking
    command = JointCommand({"HeadYaw": 0.1234567890123, "LKneePitch": 1.0 / 3.0})
    assert command_from_bytes(command_to_bytes(command)) == command
    sent = JointCommand({"HeadYaw": 0.5}, camera=1, messages=(bytes(range(41)),))
    assert command_from_bytes(command_to_bytes(sent)) == sent


def test_the_multi_process_match_logs_exactly_what_the_in_process_one_logs() -> None:
    alone, apart = io.StringIO(), io.StringIO()
    play_match(TEAMS["simple"], TEAMS["simple"], rules=RULES, seed=2, record=alone)
    result = play_match_processes("simple", "simple", rules=RULES, seed=2, record=apart)
    assert result.failures == []
    assert alone.getvalue() == apart.getvalue()
    assert "FINISHED" in apart.getvalue()
    # 2 Hz, plus one at once for each change of the game (each is a "game" line, but the
    # first whistle, which is logged as an event)
    sent, seconds = result.packets_broadcast, result.match.simulated_seconds
    changes = apart.getvalue().count('"game"') + 1
    assert 2 * seconds - 1 <= sent <= 2 * seconds + 1 + changes
    assert result.packets_received == dict.fromkeys(ROBOTS, sent), "every packet over UDP"
    assert list(result.alive) == ROBOTS, "every robot's return packets reached the GC"
    data = result.to_json()["gamecontroller"]
    assert data["packets_broadcast"] == sent and data["alive"] == ROBOTS
    assert dict(udp_rows(result))["GameController packets broadcast"] == str(sent)
    assert multiprocessing.active_children() == []


@pytest.mark.parametrize("kind", ["die", "stall"])
def test_a_failed_robot_process_goes_limp_and_the_match_goes_on(kind: str) -> None:
    record = io.StringIO()
    result = play_match_processes(
        "simple",
        "stand",
        rules=RULES,
        seed=2,
        record=record,
        stall_timeout=0.5,
        faults={"B2": (2.5, kind)},
    )
    assert [(f.robot, f.reason) for f in result.failures] == [
        ("B2", "died" if kind == "die" else "stalled")
    ]
    assert result.failures[0].time == pytest.approx(2.5, abs=0.02)
    assert "B2 went limp" in record.getvalue()
    assert "FINISHED: final whistle" in record.getvalue()
    assert result.match.falls >= 1


def test_in_real_time_the_robots_play_on_the_packets_their_udp_sockets_received() -> None:
    rules = MatchRules(halves=1, half_seconds=1.0, ready_seconds=0.5, set_seconds=0.3)
    record = io.StringIO()
    result = play_match_processes(
        "simple", "simple", rules=rules, seed=1, realtime=True, record=record
    )
    assert "FINISHED: final whistle" in record.getvalue()
    assert result.match.wall_seconds >= 0.9 * result.match.simulated_seconds
    sent = result.packets_broadcast
    assert sent >= 2 * result.match.simulated_seconds - 1
    assert set(result.packets_received) == set(ROBOTS)
    assert all(sent - 1 <= n <= sent for n in result.packets_received.values())


def test_a_game_controller_process_that_dies_stops_the_match_with_a_clear_error() -> None:
    started = time.monotonic()
    with pytest.raises(GameControllerError, match=r"GameController process died .* 1\.50 s"):
        play_match_processes("stand", "stand", rules=RULES, faults={GAMECONTROLLER: (1.5, "die")})
    assert time.monotonic() - started < 30
    assert multiprocessing.active_children() == []


class Interrupted(io.StringIO):
    """A match log whose writer is interrupted (Ctrl-C) after a few lines."""

    def write(self, text: str) -> int:
        if self.tell() > 200:
            raise KeyboardInterrupt
        return super().write(text)


def test_an_interrupted_match_leaves_no_process_behind() -> None:
    with pytest.raises(KeyboardInterrupt):
        play_match_processes("stand", "stand", rules=RULES, record=Interrupted())
    assert multiprocessing.active_children() == []


SHORT = MatchRules(halves=1, half_seconds=3.0, ready_seconds=1.0, set_seconds=0.5)
RUNSWIFT = ["A1", "A2", "A3"]


def test_the_runswift_robots_log_the_same_match_in_processes_talking_over_udp() -> None:
    alone, apart = io.StringIO(), io.StringIO()
    here = play_match(TEAMS["runswift2010"], TEAMS["simple"], rules=SHORT, seed=2, record=alone)
    result = play_match_processes("runswift2010", "simple", rules=SHORT, seed=2, record=apart)
    assert result.failures == []
    assert alone.getvalue() == apart.getvalue()
    assert "FINISHED" in apart.getvalue()
    assert result.match.messages == here.messages, "the same messages, lost and delivered"
    assert here.messages["A"]["lost"] > 0 and here.messages["A"]["read"] > 0
    received = result.team_received
    assert all(received[name] > 0 for name in RUNSWIFT), received
    assert received == result.team_carried, "each radio delivered what the frames carried"
    assert sum(received.values()) == here.messages["A"]["read"]
    assert dict(udp_rows(result))["team messages received over UDP"].startswith("A1 ")
    assert multiprocessing.active_children() == []


def test_a_killed_runswift_robot_goes_limp_and_its_teammates_play_on() -> None:
    record = io.StringIO()
    result = play_match_processes(
        "runswift2010", "simple", rules=SHORT, seed=2, record=record, faults={"A3": (3.0, "die")}
    )
    assert [(f.robot, f.reason) for f in result.failures] == [("A3", "died")]
    assert result.failures[0].time == pytest.approx(3.0, abs=0.02)
    assert "A3 went limp" in record.getvalue()
    assert "FINISHED: final whistle" in record.getvalue()
    assert set(result.team_received) == set(ROBOTS) - {"A3"}, "the others reported at the end"
    assert result.team_received["A1"] > 0 and result.team_received["A2"] > 0
    assert multiprocessing.active_children() == []


def test_robot_processes_run_the_team_options_they_are_given() -> None:
    def log(play: object, **kwargs: object) -> str:
        out = io.StringIO()
        play(rules=SHORT, seed=2, record=out, **kwargs)  # type: ignore[operator]
        return out.getvalue()

    strict = RunswiftTeam(mode="hierarchical")
    here = log(lambda **k: play_match(strict, TEAMS["simple"], **k))
    apart = log(lambda **k: play_match_processes(RunswiftTeam(mode="hierarchical"), "simple", **k))
    polling = log(lambda **k: play_match(RunswiftTeam(), TEAMS["simple"], **k))
    assert here == apart
    assert here != polling, "the two modes play this seed differently, so the test can fail"
    assert multiprocessing.active_children() == []
