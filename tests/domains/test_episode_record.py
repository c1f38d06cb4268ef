"""Episode records: written and read back unchanged, every fault named by file, line, field."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from taskhier.domains.episode_play import header, play_driver
from taskhier.domains.episode_record import (
    FIELDS,
    FORMAT,
    EpisodeRecordError,
    Step,
    is_episode_record,
    read_episode,
    write_episode,
)


def recorded(tmp_path: Path) -> Path:
    steps = play_driver("dry", seed=4)
    path = tmp_path / "taxi.jsonl"
    write_episode(path, header("taxi", "dry", {"kind": "hand-coded"}, {"seed": 4}), steps)
    return path


def test_a_taxi_episode_reads_back_as_written(tmp_path: Path) -> None:
    steps = play_driver("dry", seed=4)
    path = tmp_path / "taxi.jsonl"
    written = header("taxi", "dry", {"kind": "hand-coded"}, {"seed": 4})
    write_episode(path, written, steps)
    episode = read_episode(path)
    assert episode.header == written
    assert [s.to_json() for s in episode.steps] == [s.to_json() for s in steps]
    assert [s.cell for s in episode.steps] == [s.cell for s in steps]
    assert episode.steps[-1].action is None and episode.steps[-1].tree is None
    assert all(s.tree is not None for s in episode.steps[:-1])
    assert episode.total_reward == sum(s.reward or 0 for s in steps) == 20 - (len(steps) - 2), (
        "-1 a move, +20 the delivery"
    )
    first = json.loads(path.read_text().splitlines()[0])
    assert is_episode_record(first) and first["format"] == FORMAT
    assert set(first["fields"]) == set(FIELDS) and first["grid"]["landmarks"]["G"] == [4, 0]


def test_a_fourroom_row_may_lie_just_outside_the_house(tmp_path: Path) -> None:
    path = tmp_path / "out.jsonl"
    steps = [Step(0, 2, 9, "up", -1.0), Step(1, 2, 10)]
    write_episode(path, header("fourroom", "house", {"kind": "hand-coded"}, {}), steps)
    assert read_episode(path).steps == steps


def rewrite(path: Path, line: int, change: dict[str, object]) -> None:
    lines = path.read_text().splitlines()
    data = json.loads(lines[line - 1])
    data.update(change)
    lines[line - 1] = json.dumps(data)
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize(
    ("line", "change", "field", "says"),
    [
        (1, {"format": "taskhier-match-record"}, "format", "expected 'taskhier-episode-record'"),
        (1, {"version": 9}, "version", "reads version 1"),
        (1, {"domain": "soccer"}, "domain", "expected one of fourroom, taxi"),
        (1, {"grid": {"width": 5}}, "grid.height", "missing"),
        (1, {"policy": {"kind": "magic"}}, "policy.kind", "'hand-coded' or 'learned'"),
        (3, {"step": 7}, "step", "expected 1"),
        (3, {"x": 5}, "x", "from 0 to 4"),
        (3, {"passenger": 6}, "passenger", "from 0 to 4"),
        (3, {"reward": "lots"}, "reward", "finite number"),
        (3, {"reward": None}, "reward", "both given or both null"),
        (3, {"tree": {"tick": 1}}, "tree", "missing field"),
        (3, {"action": 3}, "action", "a string or null"),
    ],
)
def test_faults_name_the_file_line_and_field(
    tmp_path: Path, line: int, change: dict[str, object], field: str, says: str
) -> None:
    path = recorded(tmp_path)
    rewrite(path, line, change)
    with pytest.raises(EpisodeRecordError, match=says) as caught:
        read_episode(path)
    assert (caught.value.line, caught.value.field) == (line, field)
    assert str(caught.value).startswith(f"{path}:{line}: {field}: ")


def test_broken_and_empty_files_are_refused(tmp_path: Path) -> None:
    path = recorded(tmp_path)
    with path.open("a") as out:
        out.write("{not json\n")
    with pytest.raises(EpisodeRecordError, match="not JSON"):
        read_episode(path)
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n")
    with pytest.raises(EpisodeRecordError, match="the file is empty"):
        read_episode(empty)
    only = tmp_path / "only.jsonl"
    only.write_text(recorded(tmp_path).read_text().splitlines()[0] + "\n")
    with pytest.raises(EpisodeRecordError, match="no rows"):
        read_episode(only)
    binary = tmp_path / "binary.jsonl"
    binary.write_bytes(b"\xff\xfe\n")
    with pytest.raises(EpisodeRecordError, match="not UTF-8"):
        read_episode(binary)
    with pytest.raises(OSError):
        read_episode(tmp_path / "missing.jsonl")
