"""Value tables: sparse dictionaries from (abstract state, action) keys to numbers."""

from __future__ import annotations

from collections.abc import Hashable, Iterator, Sequence
from typing import Any


class ValueTable:
    """A named table of learned values; missing entries read as `default` and cost nothing.

    Only written entries are stored, so `len(table)` is the number of values this table
    actually holds — the figure state abstraction is meant to shrink.
    """

    __slots__ = ("default", "name", "values")

    def __init__(self, name: str, default: float = 0.0) -> None:
        self.name = name
        self.default = default
        self.values: dict[Hashable, float] = {}

    def get(self, key: Hashable) -> float:
        return self.values.get(key, self.default)

    def update(self, key: Hashable, target: float, alpha: float) -> bool:
        """Move the entry a fraction `alpha` of the way towards `target`; return whether its
        value changed (a learner keeps values computed from entries that did not)."""
        old = self.values.get(key, self.default)
        new = self.values[key] = old + alpha * (target - old)
        return new != old

    def __len__(self) -> int:
        return len(self.values)

    def __iter__(self) -> Iterator[Hashable]:
        return iter(self.values)

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "default": self.default,
            "entries": [[_plain(k), v] for k, v in self.values.items()],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ValueTable:
        table = cls(str(data["name"]), float(data["default"]))
        for key, value in data["entries"]:
            table.values[_frozen(key)] = float(value)
        return table


class RowTable(ValueTable):
    """A value table over (state, action) keys stored as one list of values per state, so
    that a learner reads all of a state's action values with one lookup.

    `row(state)` gives the state's (values, written) lists, to read and update in place
    (counting `written` up when an entry is first written); `values` is the same table as
    a dictionary keyed by (state, action name), as checkpoints read and write it.
    """

    __slots__ = ("actions", "index", "rows", "written")

    def __init__(self, name: str, actions: Sequence[str], default: float = 0.0) -> None:
        self.name = name
        self.default = default
        self.actions = list(actions)
        self.index = {action: i for i, action in enumerate(self.actions)}
        self.rows: dict[Hashable, tuple[list[float], list[bool]]] = {}
        self.written = 0

    def row(self, state: Hashable) -> tuple[list[float], list[bool]]:
        found = self.rows.get(state)
        if found is None:
            size = len(self.actions)
            found = self.rows[state] = ([self.default] * size, [False] * size)
        return found

    def peek(self, state: Hashable) -> list[float]:
        """The state's values, without adding a row for a state never seen."""
        found = self.rows.get(state)
        return [self.default] * len(self.actions) if found is None else found[0]

    def get(self, key: Hashable) -> float:
        state, action = _pair(key)
        found = self.rows.get(state)
        return self.default if found is None else found[0][self.index[action]]

    def update(self, key: Hashable, target: float, alpha: float) -> bool:
        state, action = _pair(key)
        values, written = self.row(state)
        i = self.index[action]
        old = values[i]
        values[i] = old + alpha * (target - old)
        if not written[i]:
            written[i] = True
            self.written += 1
        return values[i] != old

    @property
    def values(self) -> dict[Hashable, float]:
        return {
            (state, action): values[i]
            for state, (values, written) in self.rows.items()
            for i, action in enumerate(self.actions)
            if written[i]
        }

    @values.setter
    def values(self, entries: dict[Hashable, float]) -> None:
        self.rows = {}
        self.written = 0
        for key, value in entries.items():
            state, action = _pair(key)
            values, written = self.row(state)
            values[self.index[action]] = value
            written[self.index[action]] = True
            self.written += 1

    def __len__(self) -> int:
        return self.written


def _pair(key: Hashable) -> tuple[Hashable, str]:
    """A (state, action name) key."""
    pair: tuple[Hashable, str] = key  # type: ignore[assignment]
    return pair


def _plain(key: Any) -> Any:
    if isinstance(key, tuple):
        return [_plain(k) for k in key]
    return key


def _frozen(key: Any) -> Any:
    if isinstance(key, list):
        return tuple(_frozen(k) for k in key)
    return key
