"""The three termination schemes of ⊗, asserted tick by tick on one case where they differ.

Parent P runs ⊗(A, B) forever. A's goal holds once it has run for 1 tick (then it emits
a=fin), B's once it has run for 3 ticks (then b=fin). States count ticks since invocation.
"""

from taskhier import Concurrent, Engine, Exit, Hierarchy, Module, Primitive, Scheme
from tests.execution.helpers import elapsed_counter, run

A_FIN = Primitive("a", "fin", name="a=fin")
B_FIN = Primitive("b", "fin", name="b=fin")


def engine_for(scheme: Scheme) -> Engine:
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    both = Concurrent(
        a, b, scheme=scheme, exit=((lambda s: s >= 1, A_FIN), (lambda s: s >= 3, B_FIN))
    )
    parent = Module("P", actions=(both,))
    return Engine(Hierarchy(parent, sensors=["t"]), trace=True)


def commands(scheme: Scheme, ticks: int = 6) -> list[dict[str, object]]:
    return [r.command for r in run(engine_for(scheme), ticks)]


def test_all_waits_with_null_until_every_child_is_at_its_exit() -> None:
    records = run(engine_for(Scheme.ALL), 6)
    assert [r.command for r in records] == [
        {"a": 0, "b": 0},
        {"b": 1},
        {"b": 2},
        {"a": "fin", "b": "fin"},
        {"a": 0, "b": 0},
        {"b": 1},
    ]
    assert records[1].statuses() == {"P": "running", "P/A": "waiting", "P/B": "running"}
    assert records[3].statuses() == {"P": "running", "P/A": "exited", "P/B": "exited"}
    assert records[4].statuses() == {"P": "running", "P/A": "started", "P/B": "started"}


def test_any_interrupts_the_others_when_one_child_exits() -> None:
    records = run(engine_for(Scheme.ANY), 6)
    assert [r.command for r in records] == [
        {"a": 0, "b": 0},
        {"a": "fin", "b": 1},
        {"a": 0, "b": 0},
        {"a": "fin", "b": 1},
        {"a": 0, "b": 0},
        {"a": "fin", "b": 1},
    ]
    assert records[1].statuses() == {"P": "running", "P/A": "exited", "P/B": "interrupted"}
    assert records[2].statuses()["P/B"] == "started"


def test_continue_keeps_unfinished_children_running_with_their_state() -> None:
    records = run(engine_for(Scheme.CONTINUE), 6)
    assert [r.command for r in records] == [
        {"a": 0, "b": 0},
        {"a": "fin", "b": 1},
        {"a": 0, "b": 2},
        {"a": "fin", "b": "fin"},
        {"a": 0, "b": 0},
        {"a": "fin", "b": 1},
    ]
    assert records[1].statuses() == {"P": "running", "P/A": "exited", "P/B": "running"}
    assert records[2].statuses() == {"P": "running", "P/A": "started", "P/B": "running"}


def test_the_three_schemes_give_three_different_traces() -> None:
    traces = {scheme: commands(scheme) for scheme in Scheme}
    assert len({repr(t) for t in traces.values()}) == 3


def test_a_module_exit_on_a_concurrent_action_needs_its_whole_exit_tuple() -> None:
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    both = Concurrent(
        a, b, scheme=Scheme.ANY, exit=((lambda s: s >= 1, A_FIN), (lambda s: s >= 3, B_FIN))
    )
    parent = Module("P", actions=(both,), exits=(Exit(None, both),))
    engine = Engine(Hierarchy(parent, sensors=["t"]), trace=True)
    run(engine, 4)
    assert not engine.done, "ANY ended the ⊗ before B reached its exit: P must not exit"
