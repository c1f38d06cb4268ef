"""Modules that decide every k ticks: the choice is kept in between, exits still end them."""

from typing import Any

import pytest

from taskhier import NULL, Concurrent, Engine, Exit, Hierarchy, Invoke, Module, Primitive
from tests.execution.helpers import elapsed_counter, run


def chooser(period: int, calls: list[int]) -> Hierarchy:
    """A parent that picks child A in room 1 and B in room 2, deciding every `period` ticks."""
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    go_a, go_b = Invoke(a), Invoke(b)

    def policy(room: int) -> Invoke:
        calls.append(room)
        return go_a if room == 1 else go_b

    parent = Module("P", inputs=("room",), actions=(go_a, go_b), policy=policy, period=period)
    return Hierarchy(parent, sensors=["t", "room"])


def test_a_polling_module_with_a_period_keeps_its_choice_between_decisions() -> None:
    calls: list[int] = []
    engine = Engine(chooser(3, calls), mode="polling", trace=True)
    rooms = [1, 2, 2, 2, 2, 2, 2]
    commands = [run(engine, 1, room=room)[0].command for room in rooms]
    # Decisions at ticks 1, 4 and 7: the change of room at tick 2 is acted on at tick 4.
    assert calls == [1, 2, 2]
    assert commands[:5] == [{"a": 0}, {"a": 1}, {"a": 2}, {"b": 0}, {"b": 1}]


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_a_chosen_primitive_is_held_for_the_period(mode: str) -> None:
    left, right = Primitive("wheel", -1, name="left"), Primitive("wheel", 1, name="right")
    steer = Module(
        "Steer", inputs=("side",), actions=(left, right), policy={-1: left, 1: right}, period=2
    )
    engine = Engine(Hierarchy(steer, sensors=["t", "side"]), mode=mode, trace=True)
    sides = [-1, 1, 1, -1, -1]
    commands = [run(engine, 1, side=side)[0].command["wheel"] for side in sides]
    assert commands == [-1, -1, 1, 1, -1]


def test_without_a_period_polling_decides_every_tick() -> None:
    calls: list[int] = []
    engine = Engine(chooser(1, calls), mode="polling", trace=True)
    commands = [run(engine, 1, room=room)[0].command for room in [1, 2, 2]]
    assert calls == [1, 2, 2]
    assert commands == [{"a": 0}, {"b": 0}, {"b": 1}]


def test_an_exit_ends_a_module_between_its_decisions() -> None:
    leaf = Module("Leaf", actions=(Primitive("motor", 1),))
    slow = Module("Slow", inputs=("stop",), actions=(Invoke(leaf),), exits=(Exit(True),), period=10)
    go, rest = Invoke(slow), Invoke(Module("Rest", actions=(Primitive("motor", 0),)))
    root = Module("Root", inputs=("stop",), actions=(go, rest), policy={False: go, True: rest})
    engine = Engine(Hierarchy(root, sensors=["t", "stop"]), mode="hierarchical", trace=True)
    assert run(engine, 2, stop=False)[-1].command == {"motor": 1}
    record = run(engine, 1, stop=True)[0]
    assert record.statuses()["Root/Slow"] == "exited"
    assert run(engine, 1, stop=True)[0].command == {"motor": 0}


def test_a_finished_action_is_replaced_at_once_not_at_the_next_period() -> None:
    calls: list[Any] = []
    short = elapsed_counter("Short", "s")
    go = Invoke(short, Exit(lambda s: s >= 1, NULL))

    def policy(_: Any) -> Invoke:
        calls.append(None)
        return go

    parent = Module("P", inputs=("t",), actions=(go,), policy=policy, period=100)
    engine = Engine(Hierarchy(parent, sensors=["t"]), mode="polling", trace=True)
    commands = [r.command for r in run(engine, 5)]
    # The child exits with Null every second tick; the next tick the parent, whose action
    # has ended, decides again at once although its period (100) has not passed.
    assert commands == [{"s": 0}, {}, {"s": 0}, {}, {"s": 0}]
    assert len(calls) == 3


@pytest.mark.parametrize("period", [0, -1, 1.5, True])
def test_a_bad_period_is_refused_with_the_module_named(period: Any) -> None:
    with pytest.raises(ValueError, match=r"module M: period must be"):
        Module("M", actions=(NULL,), period=period)


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_a_chosen_concurrent_action_of_primitives_is_held_for_the_period(mode: str) -> None:
    """A ⊗ of primitives lasts one tick like a primitive: kept between decisions, and
    issued again with the current state (a head that tracks or sweeps at 1/3 the rate)."""
    calls: list[int] = []
    track = Concurrent(Primitive("yaw", lambda s: s), Primitive("pitch", 1), name="track")
    sweep = Concurrent(Primitive("yaw", lambda s: -s), Primitive("pitch", 0), name="sweep")

    def policy(seen: int) -> Concurrent:
        calls.append(seen)
        return track if seen > 0 else sweep

    head = Module("Head", inputs=("seen",), actions=(track, sweep), policy=policy, period=3)
    engine = Engine(Hierarchy(head, sensors=["t", "seen"]), mode=mode, trace=True)
    seen = [1, 0, 0, 0, 2, 3, -1]
    records = [run(engine, 1, seen=s)[0] for s in seen]
    assert calls == [1, 0, -1], "decided at ticks 1, 4 and 7 only"
    assert [r.command for r in records] == [
        {"yaw": 1, "pitch": 1},
        {"yaw": 0, "pitch": 1},
        {"yaw": 0, "pitch": 1},
        {"yaw": 0, "pitch": 0},
        {"yaw": -2, "pitch": 0},
        {"yaw": -3, "pitch": 0},
        {"yaw": 1, "pitch": 0},
    ]
    assert [r.node("Head").action for r in records] == ["track"] * 3 + ["sweep"] * 4  # type: ignore[union-attr]
    assert [r.node("Head").status for r in records][:2] == ["started", "running"]  # type: ignore[union-attr]
