"""Learning rates per value entry: constant, or decreasing with the entry's visit count.

Every entry of a value table counts its updates. Its first update sets it to its target
(α₁ = 1), so an initial value is never averaged into what is learned: it only ranks an
action never tried below every tried one (see `tables.UNTRIED`). Later updates move the
entry a fraction α_n of the way: a constant α, or α·k / (k + n − 1) for the n-th update,
which decreases with the visits of that (state, action) as stochastic-approximation
convergence asks (Σ α_n = ∞, Σ α_n² < ∞, the conditions of Dietterich's MAXQ-Q proof),
down to an optional floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SCHEDULES = ("constant", "visits")


@dataclass(frozen=True)
class Rate:
    """The learning rate of an entry's n-th update (n counts from 1).

    `kind` is "constant" (α for every update after the first) or "visits" (α·k/(k+n−1),
    never below `minimum`). `alpha` is α, `visits` is k.
    """

    alpha: float = 0.25
    kind: str = "constant"
    visits: float = 100.0
    minimum: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in SCHEDULES:
            raise ValueError(f"schedule must be one of {', '.join(SCHEDULES)}, got {self.kind!r}")
        if not (math.isfinite(self.alpha) and 0 < self.alpha <= 1):
            raise ValueError(f"alpha must be in (0, 1], got {self.alpha}")
        if not (math.isfinite(self.visits) and self.visits > 0):
            raise ValueError(f"the schedule's visits must be a positive number, got {self.visits}")
        if not (math.isfinite(self.minimum) and 0 <= self.minimum <= self.alpha):
            raise ValueError(f"the minimum rate must be in [0, alpha], got {self.minimum}")

    def __call__(self, n: int) -> float:
        """α_n; 1 for the first update."""
        if n <= 1:
            return 1.0
        if self.kind == "constant":
            return self.alpha
        rate = self.alpha * self.visits / (self.visits + n - 1)
        return rate if rate > self.minimum else self.minimum

    def table(self) -> list[float]:
        """α_n for n below `TABLED`, indexed by n, computed once per schedule: tables read
        the rate of an update from it instead of computing it each time."""
        found = _TABLES.get(self)
        if found is None:
            found = _TABLES[self] = [self(n) for n in range(TABLED)]
        return found


#: How many visits' rates `Rate.table` holds (later visits compute theirs).
TABLED = 4096
_TABLES: dict[Rate, list[float]] = {}
