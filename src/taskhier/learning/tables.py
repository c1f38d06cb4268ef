"""Value tables: sparse dictionaries from (abstract state, action) keys to numbers, with the
number of updates of every entry (its visits), which set its learning rate."""

from __future__ import annotations

from collections.abc import Hashable, Iterator, Sequence
from typing import Any

from taskhier.learning.rates import TABLED, Rate

#: What an entry never updated reads as: below every learned value, so that a greedy choice
#: takes an action never tried only when no action has been tried (see `known`).
UNTRIED = -1e12
#: Values at or below this hold at least one untried entry.
UNTRIED_LIMIT = UNTRIED / 2
#: What a known self-loop reads as (a primitive that, every time it was taken in a state,
#: left it unchanged at a cost): below untried actions too, since repeating it can only
#: lose; values at or below LOOPING_LIMIT are such loops.
LOOPING = -1e15
LOOPING_LIMIT = LOOPING / 2


def known(value: float) -> float:
    """A best value as a target: 0 (the value of knowing nothing) when nothing was tried."""
    return 0.0 if value <= UNTRIED_LIMIT else value


def stays_a_loop(was: bool | None, stayed: bool) -> bool:
    """Whether an action is still a known self-loop after one more outcome (`stayed`: the
    state did not change and the step cost something); `was` is None before its first."""
    return stayed if was is None else was and stayed


class ValueTable:
    """A named table of learned values; missing entries read as `default` and cost nothing.

    Only written entries are stored, so `len(table)` is the number of values this table
    actually holds — the figure state abstraction is meant to shrink. `visits` counts each
    entry's updates; the first sets the entry to its target, the n-th moves it by `rate(n)`.
    """

    __slots__ = ("default", "name", "rate", "rates", "values", "visits")

    def __init__(self, name: str, default: float = UNTRIED, rate: Rate | None = None) -> None:
        self.name = name
        self.default = default
        self.rate = rate or Rate()
        self.rates = self.rate.table()
        self.values: dict[Hashable, float] = {}
        self.visits: dict[Hashable, int] = {}

    def get(self, key: Hashable) -> float:
        return self.values.get(key, self.default)

    def update(self, key: Hashable, target: float) -> bool:
        """Move the entry towards `target` at its visit's rate; return whether its value
        changed (a learner keeps values computed from entries that did not)."""
        visits = self.visits
        n = visits[key] = visits.get(key, 0) + 1
        values = self.values
        if n == 1:
            values[key] = target
            return True
        old = values[key]
        rates = self.rates
        rate = rates[n] if n < TABLED else self.rate(n)
        new = values[key] = old + rate * (target - old)
        return new != old

    def __len__(self) -> int:
        return len(self.values)

    def __iter__(self) -> Iterator[Hashable]:
        return iter(self.values)

    def to_json(self) -> dict[str, Any]:
        visits = self.visits
        return {
            "name": self.name,
            "default": self.default,
            "entries": [[plain_key(k), v, visits.get(k, 1)] for k, v in self.values.items()],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ValueTable:
        table = cls(str(data["name"]), float(data["default"]))
        for key, value, visits in data["entries"]:
            frozen = frozen_key(key)
            table.values[frozen] = float(value)
            table.visits[frozen] = int(visits)
        return table

    def load(self, other: ValueTable) -> None:
        """Take the entries and visits of a table read back from a checkpoint."""
        self.values = dict(other.values)
        self.visits = dict(other.visits)


class RowTable(ValueTable):
    """A value table over (state, action) keys stored as one list of values per state, so
    that a learner reads all of a state's action values with one lookup.

    `row(state)` gives the state's (values, visits) lists, to read and update in place
    (with `learn`); `values` is the same table as a dictionary keyed by (state, action
    name), as checkpoints read and write it, and `visits` likewise.
    """

    __slots__ = ("actions", "index", "rows", "written")

    def __init__(
        self, name: str, actions: Sequence[str], default: float = UNTRIED, rate: Rate | None = None
    ) -> None:
        self.name = name
        self.default = default
        self.rate = rate or Rate()
        self.rates = self.rate.table()
        self.actions = list(actions)
        self.index = {action: i for i, action in enumerate(self.actions)}
        self.rows: dict[Hashable, tuple[list[float], list[int]]] = {}
        self.written = 0

    def row(self, state: Hashable) -> tuple[list[float], list[int]]:
        found = self.rows.get(state)
        if found is None:
            size = len(self.actions)
            found = self.rows[state] = ([self.default] * size, [0] * size)
        return found

    def peek(self, state: Hashable) -> list[float]:
        """The state's values, without adding a row for a state never seen."""
        found = self.rows.get(state)
        return [self.default] * len(self.actions) if found is None else found[0]

    def learn(self, values: list[float], visits: list[int], i: int, target: float) -> None:
        """Update entry `i` of a row towards `target` at its visit's rate."""
        n = visits[i] = visits[i] + 1
        if n == 1:
            self.written += 1
            values[i] = target
        else:
            values[i] += (self.rates[n] if n < TABLED else self.rate(n)) * (target - values[i])

    def get(self, key: Hashable) -> float:
        state, action = _pair(key)
        found = self.rows.get(state)
        return self.default if found is None else found[0][self.index[action]]

    def update(self, key: Hashable, target: float) -> bool:
        state, action = _pair(key)
        values, visits = self.row(state)
        i = self.index[action]
        old = values[i]
        self.learn(values, visits, i, target)
        return values[i] != old

    @property
    def values(self) -> dict[Hashable, float]:
        return {
            (state, action): values[i]
            for state, (values, visits) in self.rows.items()
            for i, action in enumerate(self.actions)
            if visits[i]
        }

    @values.setter
    def values(self, entries: dict[Hashable, float]) -> None:
        self.rows = {}
        self.written = 0
        for key, value in entries.items():
            state, action = _pair(key)
            values, visits = self.row(state)
            values[self.index[action]] = value
            visits[self.index[action]] = 1
            self.written += 1

    @property
    def visits(self) -> dict[Hashable, int]:
        return {
            (state, action): visits[i]
            for state, (_, visits) in self.rows.items()
            for i, action in enumerate(self.actions)
            if visits[i]
        }

    @visits.setter
    def visits(self, counts: dict[Hashable, int]) -> None:
        for key, n in counts.items():
            state, action = _pair(key)
            self.row(state)[1][self.index[action]] = n

    def load(self, other: ValueTable) -> None:
        self.values = other.values
        self.visits = other.visits

    def __len__(self) -> int:
        return self.written


def _pair(key: Hashable) -> tuple[Hashable, str]:
    """A (state, action name) key."""
    pair: tuple[Hashable, str] = key  # type: ignore[assignment]
    return pair


def plain_key(key: Any) -> Any:
    """A table key as JSON (tuples become lists)."""
    if isinstance(key, tuple):
        return [plain_key(k) for k in key]
    return key


def frozen_key(key: Any) -> Any:
    """A key read back from JSON (lists become tuples, so that it is hashable)."""
    if isinstance(key, list):
        return tuple(frozen_key(k) for k in key)
    return key
