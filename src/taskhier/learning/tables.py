"""Value tables: sparse dictionaries from (abstract state, action) keys to numbers."""

from __future__ import annotations

from collections.abc import Hashable, Iterator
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

    def update(self, key: Hashable, target: float, alpha: float) -> None:
        """Move the entry a fraction `alpha` of the way towards `target`."""
        old = self.values.get(key, self.default)
        self.values[key] = old + alpha * (target - old)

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


def _plain(key: Any) -> Any:
    if isinstance(key, tuple):
        return [_plain(k) for k in key]
    return key


def _frozen(key: Any) -> Any:
    if isinstance(key, list):
        return tuple(_frozen(k) for k in key)
    return key
