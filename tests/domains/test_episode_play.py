"""Playing episodes to record: the four-room rows, and learned policies from checkpoints."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from taskhier.domains.episode_play import FourroomRows, Learned, context_of, fourroom_action
from taskhier.domains.fourroom.run import run_episode
from taskhier.learning.checkpoint import CheckpointError


def test_fourroom_rows_follow_the_episode_path() -> None:
    rows = FourroomRows()
    result = run_episode((8, 0), on_tick=rows.on_tick)
    steps = rows.finish(result.path[-1])
    assert [s.cell for s in steps] == result.path
    assert [s.step for s in steps] == list(range(len(steps)))
    assert steps[-1].cell == (2, 10) and steps[-1].action is None
    assert all(s.tree is not None and s.tree.tick == s.step + 1 for s in steps[:-1])
    assert steps[0].action == "left+up", "from (8, 0) X heads for 7 while Y climbs"
    assert fourroom_action({"x": 0, "y": 0}) == "stay"


@pytest.fixture(scope="module")
def taxi_checkpoint(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Learned]:
    path = tmp_path_factory.mktemp("learned") / "taxi.json"
    return path, Learned.train("taxi", "dry", 8000, 3, path)


def test_a_saved_learner_plays_and_values_as_the_trained_one(
    taxi_checkpoint: tuple[Path, Learned],
) -> None:
    path, trained = taxi_checkpoint
    loaded = Learned.load(path)
    assert (loaded.config, loaded.seed) == (trained.config, 3)
    assert loaded.learner.steps == trained.learner.steps >= 8000
    first, again = trained.play(seed=5), loaded.play(seed=5)
    assert [s.to_json() for s in first] == [s.to_json() for s in again]
    contexts = {context_of(s) for s in first}
    assert trained.values(contexts) == loaded.values(contexts)
    heat = loaded.values([(0, 1)])
    assert len(heat["0,1"]) == 5 and len(heat["0,1"][0]) == 5
    assert loaded.describe()["kind"] == "learned"


def test_checkpoints_without_a_learner_or_of_other_domains_are_refused(
    taxi_checkpoint: tuple[Path, Learned], tmp_path: Path
) -> None:
    path, _ = taxi_checkpoint
    data = json.loads(path.read_text())
    finished = tmp_path / "finished.json"
    done = dict(data, finished=[{k: v for k, v in data["current"].items() if k != "learner"}])
    del done["current"]
    finished.write_text(json.dumps(done))
    with pytest.raises(CheckpointError, match="holds no learned values"):
        Learned.load(finished)
    other = tmp_path / "twotaxi.json"
    other.write_text(json.dumps(dict(data, config=dict(data["config"], domain="twotaxi"))))
    with pytest.raises(CheckpointError, match="episodes are of taxi or fourroom"):
        Learned.load(other)
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        Learned.load(broken)
