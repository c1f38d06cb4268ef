"""Checkpoints: exact resume, atomic versioned files, clear errors."""

import contextlib
import copy
import json
import tempfile
from dataclasses import asdict
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taskhier.domains.taxi import taxi_problem
from taskhier.learning import RunConfig, RunResult, train
from taskhier.learning.checkpoint import CheckpointError, load, restore_learner, save
from taskhier.learning.experiment import build_learner, load_progress, save_progress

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
        if len(calls) == 2:
            raise Stop

    with pytest.raises(KeyboardInterrupt):
        train(CONFIG, taxi_problem("rainy"), seed=5, on_checkpoint=save_then_stop)
    assert len(calls) == 3 and calls[0] == 0 and calls[1] == calls[2] >= 2_000, (
        "saved at each evaluation, and again on the interruption"
    )
    saved = load(path, asdict(CONFIG))
    resumed = train(CONFIG, taxi_problem("rainy"), seed=5, resume=saved["current"])
    assert resumed.curve == whole.curve
    assert resumed.stored == whole.stored
    assert resumed.steps == whole.steps
    assert resumed.digest == whole.digest, "tables, visits and generators are the same"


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


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """A real checkpoint of seeds (5, 6): seed 5 finished, seed 6 stopped at its evaluation."""
    path = tmp_path_factory.mktemp("run") / "run.json"
    finished = train(CONFIG, taxi_problem("rainy"), seed=5)

    def save_then_stop(result: RunResult, state: dict[str, Any]) -> None:
        save_progress(path, CONFIG, [finished], result, state, seeds=[5, 6])
        if result.steps > 0:
            raise Stop

    with pytest.raises(KeyboardInterrupt):
        train(CONFIG, taxi_problem("rainy"), seed=6, on_checkpoint=save_then_stop)
    data: dict[str, Any] = json.loads(path.read_text())
    return data


def _written(tmp_path: Path, data: Any) -> Path:
    path = tmp_path / "run.json"
    path.write_text(json.dumps(data))
    return path


def test_a_checkpoint_is_read_back_in_full(tmp_path: Path, interrupted: dict[str, Any]) -> None:
    saved = load_progress(_written(tmp_path, interrupted), CONFIG, [5, 6])
    assert [r.seed for r in saved.finished] == [5] and saved.finished[0].steps >= 4_000
    assert saved.current is not None and saved.current["seed"] == 6
    resumed = train(CONFIG, taxi_problem("rainy"), seed=6, resume=saved.current)
    assert resumed.done and resumed.curve[:2] == [tuple(p) for p in saved.current["curve"]]


def test_other_seeds_are_another_run(tmp_path: Path, interrupted: dict[str, Any]) -> None:
    with pytest.raises(CheckpointError, match=r"another run \(differs in: seeds\)"):
        load_progress(_written(tmp_path, interrupted), CONFIG, [5, 7])


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("current.learner.steps", -3, "current.learner.steps: expected an integer of at least 0"),
        ("current.curve.0.1", float("nan"), r"current.curve\[0\]\[1\]: expected a finite"),
        ("finished.0.stored", [1], "finished\\[0\\].stored: expected an object"),
        ("finished.0.train_seconds", "1", "finished\\[0\\].train_seconds: expected a number"),
        ("current.learner.exploration.kind", "boltzmann", "exploration.kind: expected 'epsilon'"),
        ("current.learner.rng.state.inc", 1.5, r"rng.state.inc: expected an integer"),
        ("current.learner.tables.0.entries.0", [1], r"entries\[0\]: expected a \[key, value, vis"),
        ("current.learner.loops", {}, r"current.learner.loops: expected a list"),
        ("current.seed", 5, "current.seed: expected a seed not yet finished"),
        ("current.learner", None, "current.learner is missing"),
    ],
)
def test_every_bad_field_is_named_with_its_file(
    tmp_path: Path, interrupted: dict[str, Any], field: str, value: Any, message: str
) -> None:
    data = copy.deepcopy(interrupted)
    *parents, last = field.split(".")
    holder: Any = data
    for key in parents:
        holder = holder[int(key)] if isinstance(holder, list) else holder[key]
    if value is None:
        del holder[last]
    else:
        holder[int(last) if isinstance(holder, list) else last] = value
    with pytest.raises(CheckpointError, match=message) as error:
        load_progress(_written(tmp_path, data), CONFIG, [5, 6])
    assert str(tmp_path / "run.json") in str(error.value)


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=6),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner),
    max_leaves=10,
)


def _paths(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every place in a JSON value, as a key path (the root is the empty path)."""
    places = [prefix]
    if isinstance(data, dict):
        for key, value in data.items():
            places += _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for index, value in enumerate(data[:3]):
            places += _paths(value, (*prefix, index))
    return places


@settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_mutated_checkpoints_raise_only_checkpoint_errors(
    tmp_path: Path, interrupted: dict[str, Any], data: st.DataObject
) -> None:
    changed = copy.deepcopy(interrupted)
    changed["current"]["learner"]["tables"] = changed["current"]["learner"]["tables"][:2]
    for table in changed["current"]["learner"]["tables"]:
        table["entries"] = table["entries"][:3]
    place = data.draw(st.sampled_from(_paths(changed)[1:]))
    holder: Any = changed
    for key in place[:-1]:
        holder = holder[key]
    if data.draw(st.booleans()) and isinstance(holder, dict):
        del holder[place[-1]]
    else:
        holder[place[-1]] = data.draw(JSON)
    path = _written(tmp_path, changed)
    try:
        saved = load_progress(path, CONFIG, [5, 6])
    except CheckpointError:
        return
    if saved.current is not None:
        learner = build_learner(CONFIG, taxi_problem("rainy"), 6)
        with contextlib.suppress(CheckpointError):  # a table this learner lacks
            restore_learner(learner, saved.current["learner"])


@settings(max_examples=100, deadline=None)
@given(content=st.binary(max_size=120))
def test_random_files_raise_only_checkpoint_errors(content: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "run.json"
        path.write_bytes(content)
        with pytest.raises(CheckpointError):
            load_progress(path, CONFIG, [5, 6])
