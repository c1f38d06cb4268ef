"""Execution-tree records: data first (JSON Lines, diffable, replayable), pictures elsewhere."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from types import TracebackType
from typing import IO, Any, ClassVar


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


class TickRecord:
    """The execution tree of one tick and the joint command it produced (immutable).

    An engine's `record()` keeps the tick's raw tree and makes its `NodeRecord`s only when
    `nodes` is first read (a subclass's `_convert`), so recording every tick costs little
    when few trees are read.
    """

    __slots__ = ("_command", "_nodes", "_tick", "_time")
    #: How a subclass turns its raw tree and command into NodeRecords (see `nodes`).
    _convert: ClassVar[Callable[..., tuple[NodeRecord, ...]] | None] = None

    def __init__(
        self, tick: int, time: float, nodes: tuple[NodeRecord, ...], command: dict[str, Any]
    ) -> None:
        self._tick = tick
        self._time = time
        self._nodes: Any = tuple(nodes)
        self._command: Any = command  # None in a record whose command is not yet copied

    @property
    def tick(self) -> int:
        """The engine's tick number."""
        return self._tick

    @property
    def time(self) -> float:
        """The clock's time of the tick."""
        return self._time

    @property
    def command(self) -> dict[str, Any]:
        """The joint command of the tick, by effector."""
        command: dict[str, Any] = self._command
        return command

    @property
    def nodes(self) -> tuple[NodeRecord, ...]:
        """The instances that took part in the tick, top-down."""
        nodes = self._nodes
        if type(nodes) is not tuple:  # still the raw tree: convert it once
            convert = type(self)._convert
            assert convert is not None
            nodes = self._nodes = convert(nodes, self._command, self._tick)
        return nodes  # type: ignore[no-any-return]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TickRecord):
            return NotImplemented
        return (self.tick, self.time, self.nodes, self.command) == (
            other.tick,
            other.time,
            other.nodes,
            other.command,
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"TickRecord(tick={self.tick!r}, time={self.time!r}, nodes={self.nodes!r}, "
            f"command={self.command!r})"
        )

    def __reduce__(self) -> tuple[Any, ...]:
        return (TickRecord, (self.tick, self.time, self.nodes, self.command))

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
    def from_json(cls, data: Any) -> TickRecord:
        """Rebuild a record read from JSON (states come back as JSON values); anything that
        is not a record's shape is a ValueError naming the field."""
        record = _fields(data, "tick record", ("tick", "time", "nodes", "command"))
        tick = record["tick"]
        if isinstance(tick, bool) or not isinstance(tick, int):
            raise ValueError(f"field 'tick': expected a whole number, got {_shown(tick)}")
        time = record["time"]
        if isinstance(time, bool) or not isinstance(time, int | float):
            raise ValueError(f"field 'time': expected a number, got {_shown(time)}")
        try:
            seconds = float(time)
        except OverflowError:
            raise ValueError(f"field 'time': {_shown(time)} is too large") from None
        command = record["command"]
        if not isinstance(command, dict):
            raise ValueError(f"field 'command': expected an object, got {_shown(command)}")
        nodes = record["nodes"]
        if not isinstance(nodes, list):
            raise ValueError(f"field 'nodes': expected a list, got {_shown(nodes)}")
        return cls(tick, seconds, tuple(_node(n, i) for i, n in enumerate(nodes)), dict(command))


_NODE_FIELDS = ("path", "module", "state", "block", "action", "status")


def _node(data: Any, index: int) -> NodeRecord:
    where = f"nodes[{index}]"
    node = _fields(data, f"field '{where}'", _NODE_FIELDS)
    for name in ("path", "module", "action", "status"):
        value = node[name]
        if not isinstance(value, str) and not (name == "action" and value is None):
            wanted = "a string or null" if name == "action" else "a string"
            raise ValueError(f"field '{where}.{name}': expected {wanted}, got {_shown(value)}")
    return NodeRecord(
        node["path"], node["module"], node["state"], node["block"], node["action"], node["status"]
    )


def _fields(data: Any, what: str, names: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ValueError(f"{what}: expected an object, got {_shown(data)}")
    missing = [name for name in names if name not in data]
    if missing:
        raise ValueError(f"{what}: missing field {', '.join(map(repr, missing))}")
    return data


def _shown(value: Any) -> str:
    """A JSON value in an error message, cut short."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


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
    """Read the records of a JSON Lines trace, one per line (blank lines skipped).

    A line that is not a record (not UTF-8, not JSON, or not a record's shape) is a
    ValueError that starts ``FILE:LINE:``; a file that cannot be opened is an OSError.
    """
    with Path(path).open("rb") as handle:
        for number, raw in enumerate(handle, 1):
            try:
                line = raw.decode("utf-8")
                if not line.strip():
                    continue
                record = TickRecord.from_json(json.loads(line))
            except (ValueError, RecursionError) as error:
                reason = "nested too deeply" if isinstance(error, RecursionError) else error
                raise ValueError(
                    f"{path}:{number}: not a taskhier trace record ({reason})"
                ) from None
            yield record
