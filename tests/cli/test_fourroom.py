"""`taskhier fourroom` as a subprocess: refusals with the option named."""

import json
from pathlib import Path

from tests.cli.helpers import refused, taskhier


def test_bad_numbers_and_teleports_outside_the_episode_are_refused() -> None:
    refused("fourroom", "--seed", "-1", says="argument --seed: expected an integer of at least 0")
    refused("fourroom", "--perturb", "nan", says="argument --perturb: expected a finite number")
    refused("fourroom", "--max-steps", "0", says="argument --max-steps")
    refused(
        "fourroom",
        "--teleport",
        "50",
        "1",
        "1",
        "--max-steps",
        "30",
        says="--teleport 50 1 1: STEP must be from 1 to 29",
    )
    refused("fourroom", "--teleport", "3", "1", "12", says="X and Y must be cells 0-9")
    refused("fourroom", "--teleport", "0", "1", "1", says="STEP must be from 1")
    refused("fourroom", "--every", "3", "--quiet", says="--every: no trees are printed")


def test_a_trace_path_is_checked_before_the_run(tmp_path: Path) -> None:
    refused("fourroom", "--trace", str(tmp_path / "run.txt"), says="cannot write a '.txt' file")
    refused("fourroom", "--trace", str(tmp_path / "none" / "r.jsonl"), says="does not exist")
    done = taskhier(
        "fourroom", "--start", "9", "0", "--quiet", "--trace", str(tmp_path / "r.jsonl")
    )
    assert done.returncode == 0 and (tmp_path / "r.jsonl").stat().st_size > 0


def test_record_writes_an_episode_record_of_the_run(tmp_path: Path) -> None:
    from taskhier.domains.episode_record import read_episode

    refused("fourroom", "--record", str(tmp_path / "run.json"), says="cannot write a '.json'")
    record = tmp_path / "run.jsonl"
    done = taskhier("fourroom", "--start", "8", "0", "--json", "--record", str(record))
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    episode = read_episode(record)
    assert [list(s.cell) for s in episode.steps] == summary["path"]
    assert episode.header.settings["seed"] == 0 and episode.header.domain == "fourroom"
    assert episode.total_reward == -summary["steps"]
    assert all(s.tree is not None for s in episode.steps[:-1])
