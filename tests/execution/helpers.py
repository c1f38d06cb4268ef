"""Small hierarchies used by the engine tests, with every tick observable."""

from __future__ import annotations

from typing import Any

from taskhier import Engine, Module, Primitive, TickRecord


def elapsed_counter(name: str, effector: str) -> Module:
    """A child whose state is the number of ticks since its current invocation started.

    It reads the sensor `t` (the tick number) and emits `effector=<state>` each tick.
    """

    def restart(instance: Any) -> None:
        instance.memory["start"] = None

    def observe(memory: dict[str, Any], t: int) -> int:
        if memory["start"] is None:
            memory["start"] = t
        return int(t - memory["start"])

    return Module(
        name,
        inputs=("t",),
        observe=observe,
        memory=lambda: {"start": None},
        on_start=restart,
        actions=(Primitive(effector, lambda s: s, name=f"{effector}=s"),),
    )


def run(engine: Engine, ticks: int, **sensors: Any) -> list[TickRecord]:
    """Tick `ticks` times with sensor `t` set to the tick number; return each tick's record."""
    records = []
    for _ in range(ticks):
        engine.tick({"t": engine.tick_no + 1, **sensors})
        records.append(engine.record())
    return records


def statuses(record: TickRecord) -> dict[str, str]:
    """Status of each instance path in one tick (last record wins)."""
    return record.statuses()
