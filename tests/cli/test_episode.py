"""`taskhier episode` as a subprocess: records of hand-coded and learned episodes, refusals."""

from __future__ import annotations

from pathlib import Path

from taskhier.domains.episode_record import read_episode
from taskhier.execution.trace import read_trace
from tests.cli.helpers import refused, taskhier


def test_a_hand_coded_taxi_episode_with_its_trace(tmp_path: Path) -> None:
    record, trace = tmp_path / "taxi.jsonl", tmp_path / "trees.jsonl"
    done = taskhier(
        "episode", "taxi", "--seed", "4", "--record", str(record), "--trace", str(trace)
    )
    assert done.returncode == 0, done.stderr
    episode = read_episode(record)
    assert episode.header.policy["kind"] == "hand-coded"
    assert f"{len(episode.steps) - 1} steps, return {episode.total_reward:g}" in done.stdout
    trees = list(read_trace(trace))
    assert [t.tick for t in trees] == [s.step + 1 for s in episode.steps[:-1]]
    assert trees[0] == episode.steps[0].tree


def test_learn_saves_a_checkpoint_that_a_later_episode_reads(tmp_path: Path) -> None:
    checkpoint = tmp_path / "house.json"
    first = tmp_path / "first.jsonl"
    done = taskhier(
        "episode", "fourroom", "--learn", "6000", "--checkpoint", str(checkpoint),
        "--start", "9", "0", "--record", str(first),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    again = tmp_path / "again.jsonl"
    done = taskhier(
        "episode", "fourroom", "--checkpoint", str(checkpoint), "--start", "9", "0",
        "--record", str(again),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    one, two = read_episode(first), read_episode(again)
    assert [s.cell for s in one.steps] == [s.cell for s in two.steps]
    assert one.steps[0].cell == (9, 0) and two.header.policy["method"] == "maxq"
    assert two.header.variant == "concurrent-all"
    refused(
        "episode", "fourroom", "--learn", "10", "--checkpoint", str(checkpoint),
        "--record", str(again), says="the file exists",
    )  # fmt: skip
    refused(
        "episode", "taxi", "--checkpoint", str(checkpoint), "--record", str(again),
        says="a checkpoint of fourroom, not taxi",
    )  # fmt: skip
    refused(
        "episode", "fourroom", "--checkpoint", str(checkpoint), "--variant", "sequential",
        "--record", str(again), says="learned concurrent-all",
    )  # fmt: skip


def test_refusals_name_the_option(tmp_path: Path) -> None:
    out = str(tmp_path / "e.jsonl")
    refused("episode", "taxi", says="the following arguments are required: --record")
    refused("episode", "taxi", "--record", str(tmp_path / "e.txt"), says="cannot write a '.txt'")
    refused("episode", "taxi", "--learn", "5", "--record", out, says="--learn: needs --checkpoint")
    refused("episode", "taxi", "--variant", "wet", "--record", out, says="not a taxi variant")
    refused("episode", "taxi", "--start", "1", "1", "--record", out, says="only for fourroom")
    refused("episode", "fourroom", "--variant", "sequential", "--record", out, says="no variants")
    refused(
        "episode", "taxi", "--checkpoint", str(tmp_path / "no.json"), "--record", out,
        says="no such checkpoint",
    )  # fmt: skip
    refused("episode", "taxi", "--record", out, "--trace", out, says="another file than --record")
