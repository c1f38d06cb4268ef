"""Checkpoints of learned values: exact, atomic, versioned JSON.

A checkpoint holds every value table, the learner's and the environment's random generators,
the step and episode counters and the exploration schedule, so that a run resumed from it
continues exactly as the uninterrupted run would (checkpoints are taken between episodes:
see `experiment.train` and `interrupts`).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from taskhier.learning.exploration import Exploration
from taskhier.learning.tables import ValueTable, frozen_key, plain_key

FORMAT = "taskhier-checkpoint"
VERSION = 2


class CheckpointError(ValueError):
    """A checkpoint file is missing, corrupt, of another version, or for another run; the
    message names the file and, for a bad field, the field."""


class Fields:
    """Typed reads of a checkpoint's JSON: each fault a `CheckpointError` naming the file and
    the field (as a path such as ``current.learner.steps``)."""

    def __init__(self, source: Path) -> None:
        self.source = source

    def fail(self, field: str, expected: str, value: Any) -> CheckpointError:
        shown = repr(value)
        shown = shown if len(shown) <= 40 else shown[:37] + "..."
        return CheckpointError(f"{self.source}: field {field}: expected {expected}, got {shown}")

    def mapping(self, data: Any, field: str) -> dict[str, Any]:
        if not isinstance(data, dict):
            raise self.fail(field, "an object", data)
        return data

    def items(self, data: Any, field: str) -> list[Any]:
        if not isinstance(data, list):
            raise self.fail(field, "a list", data)
        return data

    def get(self, data: dict[str, Any], key: str, field: str) -> Any:
        if key not in data:
            raise CheckpointError(f"{self.source}: field {field}.{key} is missing")
        return data[key]

    def integer(self, value: Any, field: str, minimum: int = 0) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise self.fail(field, f"an integer of at least {minimum}", value)
        return value

    def number(self, value: Any, field: str, minimum: float | None = None) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(field, "a number", value)
        if not math.isfinite(value) or (minimum is not None and value < minimum):
            at_least = "" if minimum is None else f" of at least {minimum:g}"
            raise self.fail(field, f"a finite number{at_least}", value)
        return float(value)

    def text(self, value: Any, field: str) -> str:
        if not isinstance(value, str):
            raise self.fail(field, "a string", value)
        return value


def _check_key(fields: Fields, key: Any, field: str) -> None:
    """A table key must be JSON that freezes into something hashable (lists of scalars)."""
    if isinstance(key, list):
        for index, part in enumerate(key):
            _check_key(fields, part, f"{field}[{index}]")
    elif isinstance(key, dict) or (isinstance(key, float) and not math.isfinite(key)):
        raise fields.fail(field, "a string, a number, null or a list of those", key)


def _check_rng(fields: Fields, state: Any, field: str) -> None:
    """A PCG64 state: 128-bit state and increment, a 32-bit buffer and its flag."""
    data = fields.mapping(state, field)
    inner = fields.mapping(fields.get(data, "state", field), f"{field}.state")
    for key in ("state", "inc"):
        value = fields.integer(fields.get(inner, key, f"{field}.state"), f"{field}.state.{key}")
        if value >= 2**128:
            raise fields.fail(f"{field}.state.{key}", "a 128-bit integer", value)
    if fields.integer(fields.get(data, "has_uint32", field), f"{field}.has_uint32") > 1:
        raise fields.fail(f"{field}.has_uint32", "0 or 1", data["has_uint32"])
    if fields.integer(fields.get(data, "uinteger", field), f"{field}.uinteger") >= 2**32:
        raise fields.fail(f"{field}.uinteger", "a 32-bit integer", data["uinteger"])
    try:
        np.random.PCG64().state = data  # type: ignore[assignment]  # checked just above
    except (KeyError, TypeError, ValueError, OverflowError):
        raise fields.fail(field, "a PCG64 generator state", state) from None


def check_learner_state(fields: Fields, state: Any, field: str, exploration: str) -> None:
    """Check, without a learner, everything `restore_learner` will read from `state`;
    `exploration` is the kind the run's configuration uses (epsilon or boltzmann)."""
    state = fields.mapping(state, field)
    tables = fields.items(fields.get(state, "tables", field), f"{field}.tables")
    for index, table in enumerate(tables):
        where = f"{field}.tables[{index}]"
        table = fields.mapping(table, where)
        fields.text(fields.get(table, "name", where), f"{where}.name")
        fields.number(fields.get(table, "default", where), f"{where}.default")
        entries = fields.items(fields.get(table, "entries", where), f"{where}.entries")
        for number, entry in enumerate(entries):
            at = f"{where}.entries[{number}]"
            triple = fields.items(entry, at)
            if len(triple) != 3:
                raise fields.fail(at, "a [key, value, visits] triple", entry)
            _check_key(fields, triple[0], f"{at}[0]")
            fields.number(triple[1], f"{at}[1]")
            fields.integer(triple[2], f"{at}[2]", minimum=1)
    for key in ("rng", "env_rng"):
        _check_rng(fields, fields.get(state, key, field), f"{field}.{key}")
    for key in ("steps", "episodes"):
        fields.integer(fields.get(state, key, field), f"{field}.{key}")
    loops = fields.items(fields.get(state, "loops", field), f"{field}.loops")
    for number, entry in enumerate(loops):
        at = f"{field}.loops[{number}]"
        pair = fields.items(entry, at)
        if len(pair) != 2 or not isinstance(pair[1], bool):
            raise fields.fail(at, "a [key, true or false] pair", entry)
        _check_key(fields, pair[0], f"{at}[0]")
    where = f"{field}.exploration"
    schedule = fields.mapping(fields.get(state, "exploration", field), where)
    kind = fields.get(schedule, "kind", where)
    if kind != exploration:
        raise fields.fail(f"{where}.kind", repr(exploration), kind)
    if kind == "epsilon":
        epsilon = fields.number(fields.get(schedule, "epsilon", where), f"{where}.epsilon", 0.0)
        if epsilon > 1:
            raise fields.fail(f"{where}.epsilon", "a probability in [0, 1]", epsilon)
    else:
        temperatures = fields.get(schedule, "temperatures", where)
        for module, value in fields.mapping(temperatures, f"{where}.temperatures").items():
            if fields.number(value, f"{where}.temperatures.{module}", 0.0) == 0:
                raise fields.fail(f"{where}.temperatures.{module}", "a positive number", value)


class Learner(Protocol):
    """What a checkpoint saves of a learner."""

    rng: np.random.Generator
    env: Any
    steps: int
    episodes: int
    exploration: Exploration
    loops: dict[Any, bool]

    def tables(self) -> list[ValueTable]: ...

    def set_loops(self, loops: dict[Any, bool]) -> None: ...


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
        "loops": [[plain_key(key), flag] for key, flag in learner.loops.items()],
    }


def digest(state: dict[str, Any]) -> str:
    """A fingerprint of a `learner_state`: equal for equal states whatever order the
    entries of a table were first written in."""
    tables = {
        table["name"]: sorted(json.dumps(entry) for entry in table["entries"])
        for table in state["tables"]
    }
    canonical = {**state, "tables": dict(sorted(tables.items()))}
    return hashlib.sha256(json.dumps(canonical, sort_keys=True).encode()).hexdigest()[:16]


def restore_learner(learner: Learner, state: dict[str, Any]) -> None:
    """Put a state from `learner_state` back into a freshly built learner of the same run."""
    try:
        by_name = {t.name: t for t in learner.tables()}
        for data in state["tables"]:
            table = ValueTable.from_json(data)
            if table.name not in by_name:
                raise CheckpointError(f"checkpoint has a table {table.name!r} this learner lacks")
            by_name[table.name].load(table)
        learner.rng.bit_generator.state = state["rng"]
        generator = np.random.Generator(np.random.PCG64())
        generator.bit_generator.state = state["env_rng"]
        learner.env.unwrapped.np_random = generator
        learner.steps = int(state["steps"])
        learner.episodes = int(state["episodes"])
        learner.exploration.restore(state["exploration"])
        learner.set_loops({frozen_key(key): bool(flag) for key, flag in state["loops"]})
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
    """Read a checkpoint and check that it belongs to a run with this `config`; every other
    fault (missing, unreadable, not JSON, another format or version) is a CheckpointError."""
    source = Path(path)
    try:
        data = json.loads(source.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CheckpointError(f"{source}: no such checkpoint") from None
    except OSError as error:
        raise CheckpointError(f"{source}: cannot read the checkpoint ({error})") from None
    except (ValueError, RecursionError) as error:  # bad JSON or UTF-8, absurd numbers/nesting
        raise CheckpointError(f"{source}: not a readable checkpoint ({error})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise CheckpointError(f"{source}: not a taskhier checkpoint")
    if data.get("version") != VERSION:
        raise CheckpointError(
            f"{source}: checkpoint version {data.get('version')!r}, this taskhier reads {VERSION}"
        )
    saved = data.get("config")
    if not isinstance(saved, dict):
        raise Fields(source).fail("config", "an object", saved)
    if saved != config:
        differing = sorted(k for k in set(saved) | set(config) if saved.get(k) != config.get(k))
        raise CheckpointError(
            f"{source}: checkpoint is for another run (differs in: {', '.join(differing)})"
        )
    return data
