"""Checkpoints: exact resume, atomic versioned files, clear errors."""

import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

import pytest

from taskhier.domains.taxi import taxi_problem
from taskhier.learning import RunConfig, RunResult, train
from taskhier.learning.checkpoint import CheckpointError, load, save
from taskhier.learning.experiment import save_progress

CONFIG = RunConfig(
    domain="taxi",
    variant="rainy",
    method="maxq",
    steps=4_000,
    eval_every=2_000,
    alpha=0.5,
    eval_repeats=1,
)


class Stop(KeyboardInterrupt):
    """Ctrl-C, injected at a chosen checkpoint."""


def test_a_resumed_run_equals_the_uninterrupted_run(tmp_path: Path) -> None:
    whole = train(CONFIG, taxi_problem("rainy"), seed=5)
    path = tmp_path / "run.json"
    calls: list[int] = []

    def save_then_stop(result: RunResult, state: dict[str, Any]) -> None:
        calls.append(result.steps)
        save_progress(path, CONFIG, [], result, state)
        if len(calls) == 1:
            raise Stop

    with pytest.raises(KeyboardInterrupt):
        train(CONFIG, taxi_problem("rainy"), seed=5, on_checkpoint=save_then_stop)
    assert len(calls) == 2, "saved at the evaluation, and again on the interruption"
    saved = load(path, asdict(CONFIG))
    resumed = train(CONFIG, taxi_problem("rainy"), seed=5, resume=saved["current"])
    assert resumed.curve == whole.curve
    assert resumed.stored == whole.stored
    assert resumed.steps == whole.steps


def test_checkpoints_are_written_atomically_and_checked(tmp_path: Path) -> None:
    path = tmp_path / "c.json"
    save(path, {"a": 1}, {"payload": [1, 2]})
    assert load(path, {"a": 1})["payload"] == [1, 2]
    assert [p.name for p in tmp_path.iterdir()] == ["c.json"], "no temporary file left"
    with pytest.raises(CheckpointError, match="another run .differs in: a"):
        load(path, {"a": 2})
    data = json.loads(path.read_text())
    data["version"] = 99
    path.write_text(json.dumps(data))
    with pytest.raises(CheckpointError, match="version 99"):
        load(path, {"a": 1})
    path.write_text('{"format": "taskhier-checkpoint", "vers')
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load(path, {"a": 1})
    path.write_text("[]")
    with pytest.raises(CheckpointError, match="not a taskhier checkpoint"):
        load(path, {"a": 1})
    with pytest.raises(CheckpointError, match="no such checkpoint"):
        load(tmp_path / "missing.json", {})
