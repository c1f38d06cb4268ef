"""The episode record of the grid domains (`taskhier episode`, `taskhier fourroom --record`).

A self-describing JSON Lines log of one episode. Line 1 is a header: the format and its
version, the domain (fourroom or taxi) and variant, the grid (size, which way y runs, walls as
segments on cell corners, named landmarks), the policy that acted, and the fields of a row
with their meaning. Every further line is one primitive step: the state at that step, the
action taken from it, its reward and the execution tree of the tick that chose it; the last
row is the state the episode ended in, with no action. `read_episode` reads a file back;
any fault is an `EpisodeRecordError` naming the file, the line and the field.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from taskhier.core.errors import RecordError
from taskhier.execution.trace import TickRecord

FORMAT = "taskhier-episode-record"
VERSION = 1
DOMAINS = ("fourroom", "taxi")
#: What each field of a row holds, and in which unit.
FIELDS: dict[str, str] = {
    "step": "primitive steps taken before this row (0 at the start)",
    "x": "cell column, 0 at the left",
    "y": "cell row: counted up from the bottom when grid.y_up, else down from the top",
    "passenger": "taxi only: landmark index 0-3 where the passenger waits, 4 = in the taxi",
    "destination": "taxi only: landmark index 0-3 of the destination",
    "action": "name of the primitive action taken from this row's state (null on the last row)",
    "reward": "reward of that action (null on the last row)",
    "tree": "execution tree of the tick that chose the action (a trace record), or null",
}

Cell = tuple[int, int]
Segment = tuple[int, int, int, int]


class EpisodeRecordError(RecordError):
    """An episode record that cannot be read: names the file, the line and the field."""


@dataclass(frozen=True)
class Grid:
    """The board: `width` × `height` cells, walls on cell corners, named landmark cells."""

    width: int
    height: int
    y_up: bool
    walls: tuple[Segment, ...]
    landmarks: dict[str, Cell] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "width": self.width,
            "height": self.height,
            "y_up": self.y_up,
            "walls": [list(w) for w in self.walls],
            "landmarks": {name: list(c) for name, c in self.landmarks.items()},
        }


@dataclass(frozen=True)
class Header:
    """Line 1: the domain, its variant, the grid and the policy that acted (`policy` holds
    at least "kind": "hand-coded" or "learned"; `settings` how the episode was run)."""

    domain: str
    variant: str
    grid: Grid
    policy: dict[str, Any]
    settings: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "domain": self.domain,
            "variant": self.variant,
            "grid": self.grid.to_json(),
            "policy": self.policy,
            "settings": self.settings,
            "fields": FIELDS,
        }


@dataclass(frozen=True)
class Step:
    """One row: the state at `step`, the action taken from it, its reward, and its tree."""

    step: int
    x: int
    y: int
    action: str | None = None
    reward: float | None = None
    passenger: int | None = None
    destination: int | None = None
    tree: TickRecord | None = None

    @property
    def cell(self) -> Cell:
        return (self.x, self.y)

    def to_json(self) -> dict[str, Any]:
        data: dict[str, Any] = {"step": self.step, "x": self.x, "y": self.y}
        if self.passenger is not None:
            data["passenger"] = self.passenger
            data["destination"] = self.destination
        data["action"] = self.action
        data["reward"] = self.reward
        data["tree"] = None if self.tree is None else self.tree.to_json()
        return data


@dataclass(frozen=True)
class Episode:
    """A record read back: its header and its rows, in step order."""

    header: Header
    steps: list[Step]

    @property
    def total_reward(self) -> float:
        return sum(s.reward for s in self.steps if s.reward is not None)


class EpisodeWriter:
    """Writes a record: the header when opened, then one row per `write` (a context manager)."""

    def __init__(self, path: str | Path, header: Header) -> None:
        self.path = Path(path)
        self._file: IO[str] = self.path.open("w", encoding="utf-8")
        self._line(header.to_json())
        self.count = 0

    def _line(self, data: dict[str, Any]) -> None:
        self._file.write(json.dumps(data, separators=(",", ":")))
        self._file.write("\n")

    def write(self, step: Step) -> None:
        self._line(step.to_json())
        self.count += 1

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> EpisodeWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def write_episode(path: str | Path, header: Header, steps: list[Step]) -> None:
    """Write a whole record at once."""
    with EpisodeWriter(path, header) as writer:
        for step in steps:
            writer.write(step)


def is_episode_record(header: Any) -> bool:
    """Whether a parsed first line is the header of an episode record (of any version)."""
    return isinstance(header, dict) and header.get("format") == FORMAT


class _Reader:
    """Typed reads of one line, each fault an `EpisodeRecordError` at that line."""

    def __init__(self, path: Path, line: int) -> None:
        self.path = path
        self.line = line

    def fail(self, name: str, problem: str) -> EpisodeRecordError:
        return EpisodeRecordError(self.path, self.line, name, problem)

    def get(self, data: dict[str, Any], key: str, where: str = "") -> Any:
        if key not in data:
            raise self.fail(f"{where}{key}", "missing")
        return data[key]

    def integer(self, value: Any, name: str, low: int, high: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise self.fail(name, f"expected a whole number from {low} to {high}, got {value!r}")
        return value

    def mapping(self, value: Any, name: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(name, f"expected an object, got {_shown(value)}")
        return value

    def cell(self, value: Any, name: str, grid_size: tuple[int, int]) -> Cell:
        if not isinstance(value, list) or len(value) != 2:
            raise self.fail(name, f"expected [x, y], got {_shown(value)}")
        width, height = grid_size
        return (
            self.integer(value[0], f"{name}[0]", 0, width - 1),
            self.integer(value[1], f"{name}[1]", 0, height - 1),
        )


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _header(data: Any, reader: _Reader) -> Header:
    data = reader.mapping(data, "header")
    if data.get("format") != FORMAT:
        raise reader.fail("format", f"expected {FORMAT!r}, got {_shown(data.get('format'))}")
    if data.get("version") != VERSION:
        raise reader.fail(
            "version", f"this taskhier reads version {VERSION}, got {_shown(data.get('version'))}"
        )
    domain = reader.get(data, "domain")
    if domain not in DOMAINS:
        raise reader.fail("domain", f"expected one of {', '.join(DOMAINS)}, got {_shown(domain)}")
    variant = reader.get(data, "variant")
    if not isinstance(variant, str):
        raise reader.fail("variant", f"expected a string, got {_shown(variant)}")
    grid = reader.mapping(reader.get(data, "grid"), "grid")
    width = reader.integer(reader.get(grid, "width", "grid."), "grid.width", 1, 1000)
    height = reader.integer(reader.get(grid, "height", "grid."), "grid.height", 1, 1000)
    y_up = reader.get(grid, "y_up", "grid.")
    if not isinstance(y_up, bool):
        raise reader.fail("grid.y_up", f"expected true or false, got {_shown(y_up)}")
    walls = reader.get(grid, "walls", "grid.")
    if not isinstance(walls, list):
        raise reader.fail("grid.walls", f"expected a list, got {_shown(walls)}")
    segments = []
    for index, wall in enumerate(walls):
        name = f"grid.walls[{index}]"
        if not isinstance(wall, list) or len(wall) != 4:
            raise reader.fail(name, f"expected [x0, y0, x1, y1], got {_shown(wall)}")
        bounds = (width, height, width, height)
        x0, y0, x1, y1 = (
            reader.integer(v, f"{name}[{i}]", 0, bounds[i]) for i, v in enumerate(wall)
        )
        segments.append((x0, y0, x1, y1))
    marks = reader.mapping(reader.get(grid, "landmarks", "grid."), "grid.landmarks")
    landmarks = {
        str(name): reader.cell(c, f"grid.landmarks.{name}", (width, height))
        for name, c in marks.items()
    }
    policy = reader.mapping(reader.get(data, "policy"), "policy")
    if policy.get("kind") not in ("hand-coded", "learned"):
        raise reader.fail(
            "policy.kind", f"expected 'hand-coded' or 'learned', got {_shown(policy.get('kind'))}"
        )
    settings = reader.mapping(data.get("settings", {}), "settings")
    return Header(
        domain, variant, Grid(width, height, y_up, tuple(segments), landmarks), policy, settings
    )


def _step(data: Any, reader: _Reader, header: Header, expected: int) -> Step:
    data = reader.mapping(data, "row")
    grid = header.grid
    step = reader.integer(reader.get(data, "step"), "step", 0, 2**53)
    if step != expected:
        raise reader.fail("step", f"expected {expected} (rows count the steps from 0), got {step}")
    x = reader.integer(reader.get(data, "x"), "x", 0, grid.width - 1)
    y = reader.integer(reader.get(data, "y"), "y", -1, grid.height)
    passenger = destination = None
    if header.domain == "taxi":
        passenger = reader.integer(reader.get(data, "passenger"), "passenger", 0, 4)
        destination = reader.integer(reader.get(data, "destination"), "destination", 0, 3)
    action = reader.get(data, "action")
    if action is not None and not isinstance(action, str):
        raise reader.fail("action", f"expected a string or null, got {_shown(action)}")
    reward = reader.get(data, "reward")
    if reward is not None and (
        isinstance(reward, bool) or not isinstance(reward, int | float) or not math.isfinite(reward)
    ):
        raise reader.fail("reward", f"expected a finite number or null, got {_shown(reward)}")
    if (action is None) != (reward is None):
        raise reader.fail("reward", "an action and its reward are both given or both null")
    raw_tree = reader.get(data, "tree")
    tree = None
    if raw_tree is not None:
        try:
            tree = TickRecord.from_json(raw_tree)
        except ValueError as error:
            raise reader.fail("tree", str(error)) from None
    return Step(
        step, x, y, action, None if reward is None else float(reward), passenger, destination, tree
    )


def read_episode(path: str | Path) -> Episode:
    """Read a record written by `EpisodeWriter`; an unreadable file is an OSError, anything
    else wrong an `EpisodeRecordError` naming the file, the line and the field."""
    source = Path(path)
    header: Header | None = None
    steps: list[Step] = []
    with source.open("rb") as handle:
        for number, raw in enumerate(handle, 1):
            reader = _Reader(source, number)
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError:
                raise reader.fail("line", "not UTF-8 text") from None
            if not line.strip():
                continue
            try:
                data = json.loads(line)
            except (ValueError, RecursionError) as error:
                raise reader.fail("line", f"not JSON ({error})") from None
            if header is None:
                header = _header(data, reader)
            else:
                steps.append(_step(data, reader, header, len(steps)))
    if header is None:
        raise EpisodeRecordError(source, 1, "header", "the file is empty")
    if not steps:
        raise EpisodeRecordError(source, 2, "row", "the record has a header but no rows")
    return Episode(header, steps)
