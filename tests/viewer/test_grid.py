"""The grid viewer's page data: an episode record, its trace and a checkpoint's values."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from taskhier.domains.episode_play import FourroomRows, Learned, header, play_driver
from taskhier.domains.episode_record import Step, write_episode
from taskhier.domains.fourroom.run import run_episode
from taskhier.execution.trace import TraceWriter
from taskhier.viewer.grid import episode_data, episode_page
from taskhier.viewer.page import DATA_ID

REMOTE = re.compile(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", re.IGNORECASE)


def fourroom_record(path: Path, start: tuple[int, int] = (8, 0), **options: object) -> list[Step]:
    """Record the hand-coded house from `start` (teleports etc. as `options`)."""
    rows = FourroomRows()
    result = run_episode(start, on_tick=rows.on_tick, **options)  # type: ignore[arg-type]
    steps = rows.finish(result.path[-1])
    policy = {"kind": "hand-coded"}
    write_episode(path, header("fourroom", "house", policy, {"scheme": "all"}), steps)
    return steps


def taxi_record(path: Path, learned: Learned | None = None, seed: int = 4) -> list[Step]:
    """Record a taxi episode of the driver, or of `learned`."""
    if learned is None:
        steps = play_driver("dry", seed=seed)
        policy: dict[str, object] = {"kind": "hand-coded"}
    else:
        steps, policy = learned.play(seed=seed), learned.describe()
    write_episode(path, header("taxi", "dry", policy, {"seed": seed}), steps)
    return steps


def shown_tree(data: dict[str, object], row: int) -> list[tuple[str, str | None]] | None:
    """The (path, action) pairs of the tree the page holds for `row`."""
    number = data["steps"]["tree"][row]  # type: ignore[index]
    if number is None:
        return None
    table = data["trees"]
    return [(table["nodes"][i][0], table["nodes"][i][2]) for i in table["trees"][number]]  # type: ignore[index]


def test_the_page_data_holds_every_row_and_its_tree(tmp_path: Path) -> None:
    record = tmp_path / "house.jsonl"
    steps = fourroom_record(record, teleports={3: (6, 6)})
    data = episode_data(record)
    assert list(zip(data["steps"]["x"], data["steps"]["y"], strict=True)) == [s.cell for s in steps]
    assert data["steps"]["action"] == [s.action for s in steps]
    for row, step in enumerate(steps):
        expected = None if step.tree is None else [(n.path, n.action) for n in step.tree.nodes]
        assert shown_tree(data, row) == expected
    assert len(data["trees"]["trees"]) < len(steps) - 1, "repeated trees are kept once"
    assert [n["path"] for n in data["graph"]] == ["House", "House/X", "House/Y"]
    assert data["heat"] is None and data["grid"]["y_up"] is True


def test_a_trace_gives_the_trees_by_tick(tmp_path: Path) -> None:
    record, trace = tmp_path / "taxi.jsonl", tmp_path / "trees.jsonl"
    steps = taxi_record(record)
    write_episode(
        record,
        header("taxi", "dry", {"kind": "hand-coded"}, {}),
        [Step(s.step, s.x, s.y, s.action, s.reward, s.passenger, s.destination) for s in steps],
    )
    assert shown_tree(episode_data(record), 0) is None
    with TraceWriter(trace) as writer:
        for step in steps[:-1]:
            assert step.tree is not None
            writer.write(step.tree)
    data = episode_data(record, trace)
    assert shown_tree(data, 2) == [(n.path, n.action) for n in steps[2].tree.nodes]  # type: ignore[union-attr]
    assert [n["path"] for n in data["graph"]][:3] == ["Root", "Root/Get", "Root/Get/Navigate"]
    other = tmp_path / "other.jsonl"
    with TraceWriter(other) as writer:
        writer.write(type(steps[0].tree).from_json(dict(steps[0].tree.to_json(), tick=99)))  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="tick 99 has no step in the record"):
        episode_data(record, other)


def test_a_checkpoint_gives_the_heat_map_per_passenger_and_destination(tmp_path: Path) -> None:
    checkpoint = tmp_path / "taxi.json"
    learned = Learned.train("taxi", "dry", 8000, 0, checkpoint)
    record = tmp_path / "taxi.jsonl"
    steps = taxi_record(record, learned)
    data = episode_data(record, None, checkpoint)
    heat = data["heat"]
    graph = [n["path"] for n in data["graph"]]
    assert graph[:3] == ["Root", "Root/Get", "Root/Get/Navigate"] and "Root/Put" in graph
    for row, step in enumerate(steps):
        key = heat["context"][row]
        assert key == f"{step.passenger},{step.destination}"
        sensors = {"row": step.y, "col": step.x, "passenger": step.passenger}
        value = learned.value({**sensors, "destination": step.destination})
        assert heat["maps"][key][step.y][step.x] == round(value, 4)
    assert heat["low"] <= heat["high"] and heat["method"] == "maxq"
    house = tmp_path / "house.jsonl"
    fourroom_record(house)
    with pytest.raises(ValueError, match="a checkpoint of taxi, but the record is a fourroom"):
        episode_data(house, None, checkpoint)


def test_the_page_is_self_contained(tmp_path: Path) -> None:
    record = tmp_path / "taxi.jsonl"
    taxi_record(record)
    text = episode_page(record, None, None)
    assert not REMOTE.search(text)
    assert "taxi (dry)" in text and "grid viewer" in text
    blob = re.search(rf'id="{DATA_ID}">(.*?)</script>', text, re.S)
    assert blob is not None and json.loads(blob.group(1))["domain"] == "taxi"


def test_taskhier_replay_writes_the_page_of_an_episode(tmp_path: Path) -> None:
    from tests.cli.helpers import refused, taskhier

    record, checkpoint = tmp_path / "taxi.jsonl", tmp_path / "taxi.json"
    learn = ("episode", "taxi", "--learn", "3000", "--checkpoint", str(checkpoint))
    assert taskhier(*learn, "--record", str(record)).returncode == 0
    out = tmp_path / "taxi.html"
    done = taskhier("replay", str(record), "--checkpoint", str(checkpoint), "-o", str(out))
    assert done.returncode == 0, done.stderr
    blob = re.search(rf'id="{DATA_ID}">(.*?)</script>', out.read_text(), re.S)
    assert blob is not None and json.loads(blob.group(1))["heat"]["method"] == "maxq"
    house = tmp_path / "house.jsonl"
    fourroom_record(house)
    refused(
        "replay", str(house), "--checkpoint", str(checkpoint), "-o", str(out),
        says="a checkpoint of taxi, but the record is a fourroom episode",
    )  # fmt: skip
