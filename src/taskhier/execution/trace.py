"""Execution-tree records: data first (JSON Lines, diffable, replayable), pictures elsewhere."""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from types import TracebackType
from typing import IO, Any


@dataclass(frozen=True, slots=True)
class NodeRecord:
    """One instance in one tick's execution tree."""

    path: str
    module: str
    state: Any
    block: Any
    action: str | None
    status: str

    @property
    def depth(self) -> int:
        """How far below the root this instance is (the root is 0)."""
        return self.path.count("/")

    @property
    def parent_path(self) -> str | None:
        """The path of the parent instance, or None for the root."""
        head, sep, _ = self.path.rpartition("/")
        return head if sep else None


@dataclass(frozen=True, slots=True)
class TickRecord:
    """The execution tree of one tick and the joint command it produced."""

    tick: int
    time: float
    nodes: tuple[NodeRecord, ...]
    command: dict[str, Any]

    def node(self, path: str) -> NodeRecord | None:
        """The record of the instance at `path` in this tick, if it took part."""
        for n in self.nodes:
            if n.path == path:
                return n
        return None

    def statuses(self) -> dict[str, str]:
        """Status by instance path; the last record wins when an instance appears twice."""
        return {n.path: n.status for n in self.nodes}

    def to_json(self) -> dict[str, Any]:
        """A JSON-serialisable form (tuples become lists; other objects their repr)."""
        return {
            "tick": self.tick,
            "time": round(self.time, 9),
            "command": {k: jsonable(v) for k, v in self.command.items()},
            "nodes": [
                {
                    "path": n.path,
                    "module": n.module,
                    "state": jsonable(n.state),
                    "block": jsonable(n.block),
                    "action": n.action,
                    "status": n.status,
                }
                for n in self.nodes
            ],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> TickRecord:
        """Rebuild a record read from JSON (states come back as JSON values)."""
        nodes = tuple(
            NodeRecord(n["path"], n["module"], n["state"], n["block"], n["action"], n["status"])
            for n in data["nodes"]
        )
        return cls(int(data["tick"]), float(data["time"]), nodes, dict(data["command"]))


def jsonable(value: Any) -> Any:
    """Convert a state, block or command value to plain JSON types."""
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, Enum):
        return jsonable(value.value)
    fields = getattr(value, "_fields", None)
    if isinstance(value, tuple) and fields is not None:
        return {name: jsonable(v) for name, v in zip(fields, value, strict=True)}
    if isinstance(value, tuple | list):
        return [jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    item = getattr(value, "item", None)
    if callable(item):
        try:
            return jsonable(item())
        except (TypeError, ValueError):
            pass
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return jsonable(tolist())
    return repr(value)


class TraceWriter:
    """Writes one JSON object per tick to a JSON Lines file (a context manager)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._file: IO[str] = self.path.open("w", encoding="utf-8")
        self.count = 0

    def write(self, record: TickRecord) -> None:
        self._file.write(json.dumps(record.to_json(), separators=(",", ":"), sort_keys=True))
        self._file.write("\n")
        self.count += 1

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def read_trace(path: str | Path) -> Iterator[TickRecord]:
    """Read the records of a JSON Lines trace, with the line number in any error."""
    with Path(path).open(encoding="utf-8") as handle:
        for number, line in enumerate(handle, 1):
            if not line.strip():
                continue
            try:
                yield TickRecord.from_json(json.loads(line))
            except (json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
                raise ValueError(
                    f"{path}:{number}: not a taskhier trace record ({error})"
                ) from None
