"""Clocks the engine reads once per tick; inject a StepClock for deterministic tests."""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    """Gives the time of each tick; `tick()` is called exactly once per engine tick."""

    def tick(self) -> float: ...

    def reset(self) -> None: ...


class StepClock:
    """Simulated time: tick n happens at n × period seconds (deterministic)."""

    __slots__ = ("count", "period")

    def __init__(self, period: float = 0.01) -> None:
        if period <= 0:
            raise ValueError(f"StepClock period must be positive, got {period}")
        self.period = period
        self.count = 0

    def tick(self) -> float:
        self.count = count = self.count + 1
        return count * self.period

    def reset(self) -> None:
        self.count = 0


class ManualClock:
    """Time set by hand (`set`, `advance`); ticking does not move it."""

    def __init__(self, start: float = 0.0) -> None:
        self.start = start
        self.now = start

    def set(self, now: float) -> None:
        self.now = now

    def advance(self, seconds: float) -> None:
        self.now += seconds

    def tick(self) -> float:
        return self.now

    def reset(self) -> None:
        self.now = self.start


class WallClock:
    """Real elapsed time since construction or the last reset (monotonic)."""

    def __init__(self) -> None:
        self.origin = time.monotonic()

    def tick(self) -> float:
        return time.monotonic() - self.origin

    def reset(self) -> None:
        self.origin = time.monotonic()
