"""Checkpoints of learned values: exact, atomic, versioned JSON.

A checkpoint holds every value table, the learner's and the environment's random generators,
the step and episode counters and the exploration schedule, so that a run resumed from it
continues exactly as the uninterrupted run would (checkpoints are taken between episodes).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from taskhier.learning.exploration import Exploration
from taskhier.learning.tables import ValueTable

FORMAT = "taskhier-checkpoint"
VERSION = 1


class CheckpointError(ValueError):
    """A checkpoint file is missing, corrupt, of another version, or for another run."""


class Learner(Protocol):
    """What a checkpoint saves of a learner."""

    rng: np.random.Generator
    env: Any
    steps: int
    episodes: int
    exploration: Exploration

    def tables(self) -> list[ValueTable]: ...


def learner_state(learner: Learner) -> dict[str, Any]:
    """Everything needed to continue `learner` exactly, as JSON-ready data."""
    env_rng = learner.env.unwrapped.np_random
    return {
        "tables": [t.to_json() for t in learner.tables() if len(t)],
        "rng": learner.rng.bit_generator.state,
        "env_rng": env_rng.bit_generator.state,
        "steps": learner.steps,
        "episodes": learner.episodes,
        "exploration": learner.exploration.state(),
    }


def restore_learner(learner: Learner, state: dict[str, Any]) -> None:
    """Put a state from `learner_state` back into a freshly built learner of the same run."""
    try:
        by_name = {t.name: t for t in learner.tables()}
        for data in state["tables"]:
            table = ValueTable.from_json(data)
            if table.name not in by_name:
                raise CheckpointError(f"checkpoint has a table {table.name!r} this learner lacks")
            by_name[table.name].values = table.values
        learner.rng.bit_generator.state = state["rng"]
        generator = np.random.Generator(np.random.PCG64())
        generator.bit_generator.state = state["env_rng"]
        learner.env.unwrapped.np_random = generator
        learner.steps = int(state["steps"])
        learner.episodes = int(state["episodes"])
        learner.exploration.restore(state["exploration"])
    except (KeyError, TypeError, ValueError) as error:
        if isinstance(error, CheckpointError):
            raise
        raise CheckpointError(f"checkpoint learner state is malformed: {error!r}") from None


def save(path: str | Path, config: dict[str, Any], payload: dict[str, Any]) -> None:
    """Write atomically: a temporary file in the same folder, then a rename."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    data = {"format": FORMAT, "version": VERSION, "config": config, **payload}
    handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            json.dump(data, out)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, target)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def load(path: str | Path, config: dict[str, Any]) -> dict[str, Any]:
    """Read a checkpoint and check that it belongs to a run with this `config`."""
    source = Path(path)
    try:
        data = json.loads(source.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CheckpointError(f"{source}: no such checkpoint") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{source}: not a readable checkpoint ({error})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise CheckpointError(f"{source}: not a taskhier checkpoint")
    if data.get("version") != VERSION:
        raise CheckpointError(
            f"{source}: checkpoint version {data.get('version')!r}, this taskhier reads {VERSION}"
        )
    saved = data.get("config")
    if saved != config:
        differing = sorted(
            k for k in set(saved or {}) | set(config) if (saved or {}).get(k) != config.get(k)
        )
        raise CheckpointError(
            f"{source}: checkpoint is for another run (differs in: {', '.join(differing)})"
        )
    return data
