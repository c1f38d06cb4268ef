"""`taskhier monitor` as a subprocess: a monitored lockstep match is the same match."""

from __future__ import annotations

import json
import socket
from pathlib import Path

import pytest

from taskhier.domains.soccer.record import read_record
from tests.cli.helpers import refused, taskhier

TINY = ["--halves", "1", "--half-seconds", "3", "--ready-seconds", "1.5", "--set-seconds", "0.5"]
TEAMS = ["--team-a", "runswift2010", "--team-b", "simple", "--seed", "2"]
#: The outcome of a match, without the wall clock.
SAME = ("score", "falls", "getups", "penalties", "outs", "simulated_seconds", "goals")


@pytest.mark.parametrize("processes", [False, True], ids=["in-process", "processes"])
def test_a_lockstep_match_gives_the_same_record_with_a_monitor(
    tmp_path: Path, processes: bool
) -> None:
    how = ["--processes"] if processes else []
    plain, watched = tmp_path / "plain.jsonl", tmp_path / "watched.jsonl"
    alone = taskhier(
        "soccer", *TEAMS, *TINY, *how, "--json", "--record", str(plain), "--record-rate", "10"
    )
    assert alone.returncode == 0, alone.stderr
    live = ["--port", "0", "--speed", "0", "--linger", "0", "--json"]
    seen = taskhier("monitor", *TEAMS, *TINY, *how, *live, "--record", str(watched))
    assert seen.returncode == 0, seen.stderr
    assert seen.stdout.startswith("monitor: http://127.0.0.1:")
    assert watched.read_text() == plain.read_text(), "the monitor changed the match"
    last = read_record(watched).states()[-1]
    assert sorted(last.beliefs) == ["A1", "A2", "A3"], "each rUNSWift robot's belief"
    result = json.loads(seen.stdout.splitlines()[-1])
    expected = json.loads(alone.stdout)
    assert {k: result[k] for k in SAME} == {k: expected[k] for k in SAME}


def test_help_and_refusals() -> None:
    done = taskhier("monitor", "--help")
    assert done.returncode == 0
    for words in ("127.0.0.1", "--speed", "--processes", "monitor.watch", "Ctrl-C"):
        assert words in done.stdout
    refused("monitor", "--port", "70000", says="argument --port")
    refused("monitor", "--speed", "-1", says="argument --speed")
    refused("monitor", "--team-a", "stand", "--mode", "hierarchical", says="--mode: applies to")
    refused("monitor", "--record", "x.txt", says="--record x.txt")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = str(taken.getsockname()[1])
        refused("monitor", "--port", port, says=f"--port {port}: cannot serve there")
