"""Robot controllers in their own processes: identical matches, failures survived."""

import io

import pytest

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runtime.processes import play_match_processes
from taskhier.domains.soccer.runtime.wire import (
    command_from_bytes,
    command_to_bytes,
    frame_from_bytes,
    frame_to_bytes,
)
from taskhier.domains.soccer.sim.interface import JointCommand
from taskhier.domains.soccer.sim.world import World

RULES = MatchRules(half_seconds=2.0, ready_seconds=1.0, set_seconds=0.5)


def test_frames_and_commands_cross_the_wire_exactly() -> None:
    world = World(seed=1)
    world.start()
    for _ in range(40):
        frames = world.step({})
    frame = frames["A2"]
    assert frame.camera_frame or frame.sightings == ()
    assert frame_from_bytes(frame_to_bytes(frame)) == frame
    command = JointCommand({"HeadYaw": 0.1234567890123, "LKneePitch": 1.0 / 3.0})
    assert command_from_bytes(command_to_bytes(command)) == command


def test_the_multi_process_match_logs_exactly_what_the_in_process_one_logs() -> None:
    alone, apart = io.StringIO(), io.StringIO()
    play_match(TEAMS["simple"], TEAMS["simple"], rules=RULES, seed=2, record=alone)
    result = play_match_processes("simple", "simple", rules=RULES, seed=2, record=apart)
    assert result.failures == []
    assert alone.getvalue() == apart.getvalue()
    assert "FINISHED" in apart.getvalue()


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
