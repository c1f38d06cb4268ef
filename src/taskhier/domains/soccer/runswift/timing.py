"""When the rUNSWift behaviour modules decide, and a timer for modes that last a while."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final, NamedTuple

from taskhier.core.exits import Exit
from taskhier.execution.instance import Instance

#: Behaviour decides every 3 ticks of 10 ms (33 Hz, about the camera's 30 Hz).
BEHAVIOUR_PERIOD: Final = 3


@dataclass
class _Timer:
    start: float | None = None


class TimedState(NamedTuple):
    """Seconds since the invocation began, and what ends it."""

    elapsed: float
    done: bool


def timed(limit: float, early: Callable[..., bool] | None = None) -> dict[str, Any]:
    """A module's timer, as keyword arguments of its :class:`~taskhier.core.module.Module`:
    its state is ``elapsed`` since its invocation began and ``done`` after ``limit`` s or when
    ``early(elapsed, inputs…)`` holds, and it exits when done. Its first input is ``time``."""

    def observe(m: _Timer, now: float, *inputs: Any) -> TimedState:
        if m.start is None:
            m.start = now
        elapsed = now - m.start
        done = elapsed >= limit or (early is not None and early(elapsed, *inputs))
        return TimedState(elapsed, done)

    def restart(inst: Instance) -> None:
        inst.memory.start = None

    return {
        "memory": _Timer,
        "observe": observe,
        "on_start": restart,
        "exits": (Exit(lambda s: s.done),),
    }
