"""Invocation arguments read as inputs (`@name`), static or set every tick by the caller's state."""

import pytest

from taskhier import Engine, Hierarchy, HierarchyError, Invoke, Module, Primitive


def walk() -> Module:
    """Drives `motor` at its invocation's `speed`; its state is that speed."""
    return Module("Walk", inputs=("@speed",), actions=(Primitive("motor", lambda s: s),))


def test_a_callable_argument_follows_the_callers_state_while_the_child_keeps_running() -> None:
    go = Invoke(walk(), speed=lambda distance: min(1.0, distance / 2))
    approach = Module("Approach", inputs=("distance",), actions=(go,))
    engine = Engine(Hierarchy(approach, sensors=["distance"]), trace=True)
    speeds = [engine.tick({"distance": d})["motor"] for d in (4.0, 1.0, 0.5)]
    assert speeds == [1.0, 0.5, 0.25]
    assert engine.record().statuses()["Approach/Walk"] == "running"
    assert go.name == "Walk(speed=<lambda>)"


def test_a_static_argument_is_read_as_is() -> None:
    legs = walk()
    slow = Invoke(legs, speed=0.3, instance="Slow")
    fast = Invoke(legs, speed=0.9, instance="Fast")
    chooser = Module(
        "Chooser", inputs=("hurry",), actions=(slow, fast), policy={False: slow, True: fast}
    )
    engine = Engine(Hierarchy(chooser, sensors=["hurry"]))
    assert [engine.tick({"hurry": h})["motor"] for h in (False, True)] == [0.3, 0.9]


def test_an_invocation_without_the_argument_an_input_reads_is_refused_at_build() -> None:
    parent = Module("P", actions=(Invoke(walk()),))
    with pytest.raises(HierarchyError, match=r"without the argument 'speed'.*'@speed'"):
        Hierarchy(parent)
