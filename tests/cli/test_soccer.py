"""`taskhier soccer` as a subprocess: refusals, the record, and Ctrl-C."""

import json
import os
from collections.abc import Callable
from pathlib import Path

import pytest

from taskhier.domains.soccer.record import StateRow, read_record
from tests.cli.helpers import INTERRUPTED, interrupt, refused, taskhier

TINY = ["--halves", "1", "--half-seconds", "2", "--ready-seconds", "1", "--set-seconds", "0.5"]


def test_numbers_are_checked_when_the_command_line_is_read() -> None:
    for value in ("inf", "nan", "-1", "0", "two"):
        refused("soccer", "--half-seconds", value, says="argument --half-seconds: expected a")
    refused("soccer", "--seed", "-1", says="argument --seed: expected an integer of at least 0")
    refused("soccer", "--ready-seconds", "-inf", says="argument --ready-seconds")
    refused("soccer", "--halves", "0", says="argument --halves")


def test_options_that_cannot_apply_are_refused(tmp_path: Path) -> None:
    trace = str(tmp_path / "t.jsonl")
    refused("soccer", "--processes", "--trace", trace, says="--trace: not with --processes")
    refused("soccer", "--trace-every", "5", says="--trace-every: needs --trace")
    refused("soccer", "--trace", trace, says="--trace: applies to a runswift2010 team only")
    refused("soccer", "--mode", "hierarchical", says="--mode: applies to a runswift2010 team")
    refused("soccer", "--realtime", says="--realtime: needs --processes")
    refused("soccer", "--processes", "--picture", "x.png", says="--picture: not with --processes")


def test_the_runswift_robots_play_strictly_in_processes_and_talk_over_udp() -> None:
    args = ["soccer", "--team-a", "runswift2010", "--processes", "--mode", "hierarchical"]
    args += [*TINY, "--json"]
    done = taskhier(*args)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["failures"] == []
    received = result["team_radio"]["received"]
    assert all(received[f"A{p}"] > 0 for p in (1, 2, 3)), received
    assert received == result["team_radio"]["carried"], "UDP delivered what the frames carried"
    assert result["team_messages"]["A"]["sent"] > 0


def test_output_paths_are_checked_before_the_match(tmp_path: Path) -> None:
    refused("soccer", "--record", str(tmp_path / "no" / "m.jsonl"), says="does not exist")
    refused("soccer", "--record", str(tmp_path / "m.txt"), says="cannot write a '.txt' file")
    refused("soccer", "--picture", str(tmp_path / "end.gif"), says="--picture")
    refused("soccer", "--record", str(tmp_path), says="cannot write")
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    if os.geteuid() != 0:  # root may write anywhere
        refused("soccer", "--record", str(locked / "m.jsonl"), says="not writable")


def test_a_tiny_match_writes_a_record_the_library_reads(tmp_path: Path) -> None:
    record = tmp_path / "match.jsonl"
    done = taskhier(
        "soccer", "--team-a", "stand", "--team-b", "stand", *TINY, "--json", "--record", str(record)
    )
    assert done.returncode == 0
    assert json.loads(done.stdout)["score"] == {"A": 0, "B": 0}
    rows = read_record(record).rows
    assert any(isinstance(r, StateRow) for r in rows)


def states_in(record: Path, at_least: int) -> Callable[[str], bool]:
    """A condition for `interrupt`: the match record holds `at_least` state rows."""

    def ready(_: str) -> bool:
        return record.exists() and record.read_text().count('"kind":"state"') >= at_least

    return ready


def test_ctrl_c_prints_the_score_so_far_and_keeps_the_record(tmp_path: Path) -> None:
    record = tmp_path / "match.jsonl"
    args = ["soccer", "--half-seconds", "600", "--ready-seconds", "1", "--set-seconds", "0.5"]
    done, _ = interrupt(*args, "--record", str(record), when=states_in(record, 3))
    assert done.returncode == INTERRUPTED
    assert "interrupted" in done.stdout and "(Ctrl-C): so far" in done.stdout
    assert "score" in done.stdout and "realtime factor" in done.stdout
    states = read_record(record).states()
    assert len(states) >= 3, "every line written before Ctrl-C is whole"


def test_ctrl_c_with_one_process_per_robot_leaves_no_process(tmp_path: Path) -> None:
    record = tmp_path / "match.jsonl"
    args = ["soccer", "--processes", "--half-seconds", "600", "--ready-seconds", "1", "--json"]
    done, children = interrupt(*args, "--record", str(record), when=states_in(record, 2))
    assert done.returncode == INTERRUPTED
    assert len(children) >= 7, "six robots and the GameController were running"
    result = json.loads(done.stdout)
    last_state = read_record(record).states()[-1]
    assert result["interrupted"] is True
    assert result["simulated_seconds"] >= last_state.t > 1, "the score covers what was recorded"


def test_a_gif_of_a_stretch_and_a_picture_with_a_legend(tmp_path: Path) -> None:
    from PIL import Image

    gif, picture = tmp_path / "stretch.gif", tmp_path / "end.png"
    done = taskhier(
        "soccer", *TINY, "--json", "--gif", "0.5", "1.5", "--gif-file", str(gif),
        "--picture", str(picture),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["gif"] == str(gif)
    with Image.open(gif) as frames:
        assert frames.n_frames == 11, "10 frames a second from 0.5 s to 1.5 s"
    assert picture.read_bytes()[:4] == b"\x89PNG"
    refused("soccer", "--gif", "2", "1", says="--gif 2 1: FROM must come before TO")
    refused("soccer", "--gif-file", "x.gif", says="--gif-file: needs --gif FROM TO")
    refused("soccer", "--gif", "0", "1", "--gif-file", "x.png", says="--gif-file x.png")
    refused("soccer", "--processes", "--gif", "0", "1", says="--gif: not with --processes")


def test_the_record_rate_sets_the_state_rows(tmp_path: Path) -> None:
    from taskhier.cli.soccer import DEFAULT_RECORD_RATE
    from taskhier.domains.soccer.record import DEFAULT_RATE

    assert DEFAULT_RECORD_RATE == DEFAULT_RATE
    record = tmp_path / "match.jsonl"
    done = taskhier("soccer", *TINY, "--record", str(record), "--record-rate", "20")
    assert done.returncode == 0, done.stderr
    match = read_record(record)
    assert match.header.rate == 20.0 and match.header.teams == {"A": "simple", "B": "simple"}
    times = [s.t for s in match.states()]
    assert times[1] - times[0] == pytest.approx(0.05)
    refused("soccer", "--record-rate", "5", says="--record-rate: needs --record")
    refused("soccer", "--record", str(record), "--record-rate", "101", says="--record-rate")
