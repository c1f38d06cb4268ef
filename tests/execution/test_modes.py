"""Polling versus hierarchical execution, subtree termination and interruption notices."""

from typing import Any

from taskhier import NULL, Engine, Exit, Hierarchy, Instance, Invoke, Module
from tests.execution.helpers import elapsed_counter, run


def room_hierarchy(notices: list[str]) -> Hierarchy:
    """Parent picks child A in room 1 and child B in room 2; each child ends after 3 ticks."""
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    a.on_interrupt = lambda inst: notices.append(inst.path)
    go_a = Invoke(a, Exit(lambda s: s >= 3, NULL))
    go_b = Invoke(b, Exit(lambda s: s >= 3, NULL))
    parent = Module("P", inputs=("room",), actions=(go_a, go_b), policy={1: go_a, 2: go_b})
    return Hierarchy(parent, sensors=["t", "room"])


def ticks(engine: Engine, rooms: list[int]) -> list[Any]:
    out = []
    for room in rooms:
        out.extend(run(engine, 1, room=room))
    return out


def test_polling_re_decides_and_interrupts_the_old_child() -> None:
    notices: list[str] = []
    engine = Engine(room_hierarchy(notices), mode="polling", trace=True)
    records = ticks(engine, [1, 1, 2, 2])
    assert [r.command for r in records] == [{"a": 0}, {"a": 1}, {"b": 0}, {"b": 1}]
    assert records[1].statuses()["P/A"] == "running", "same choice: the child keeps its state"
    assert records[2].statuses() == {"P": "running", "P/A": "interrupted", "P/B": "started"}
    assert notices == ["P/A"]
    assert engine.interruptions == 1


def test_hierarchical_lets_the_running_child_keep_control_until_its_exit() -> None:
    notices: list[str] = []
    engine = Engine(room_hierarchy(notices), mode="hierarchical", trace=True)
    records = ticks(engine, [1, 1, 2, 2, 2, 2])
    assert [r.command for r in records] == [{"a": 0}, {"a": 1}, {"a": 2}, {}, {"b": 0}, {"b": 1}]
    assert records[3].statuses()["P/A"] == "exited"
    assert notices == []


def test_an_ancestor_whose_exit_holds_terminates_its_whole_subtree() -> None:
    seen: list[str] = []
    leaf = elapsed_counter("Leaf", "motor")
    mid = Module("Mid", inputs=("abort",), actions=(Invoke(leaf),), exits=(Exit(True),))
    to_mid, to_stop = Invoke(mid), Invoke(Module("Stop", actions=(NULL,)))
    root = Module(
        "Root", inputs=("abort",), actions=(to_mid, to_stop), policy={False: to_mid, True: to_stop}
    )
    for mode in ("hierarchical", "polling"):
        seen.clear()
        engine = Engine(Hierarchy(root, sensors=["t", "abort"]), mode=mode, trace=True)
        engine.on_interrupt(lambda inst: seen.append(inst.path))
        run(engine, 2, abort=False)
        record = run(engine, 1, abort=True)[0]
        if mode == "hierarchical":
            assert record.statuses()["Root/Mid"] == "exited", "Mid's own exit ends it"
            assert seen == ["Root/Mid/Leaf"]
        else:
            assert record.statuses()["Root/Mid"] == "interrupted", "Root re-decided first"
            assert seen == ["Root/Mid/Leaf", "Root/Mid"]
        assert record.statuses()["Root/Mid/Leaf"] == "interrupted"
        assert record.statuses()["Root/Stop"] == "started"


def test_every_interrupted_instance_is_notified_deepest_first() -> None:
    seen: list[Instance] = []
    leaf = elapsed_counter("Leaf", "motor")
    mid = Module("Mid", actions=(Invoke(leaf),))
    other = elapsed_counter("Other", "other")
    to_mid, to_other = Invoke(mid), Invoke(other)
    root = Module(
        "Root",
        inputs=("pick",),
        actions=(to_mid, to_other),
        policy={"mid": to_mid, "other": to_other},
    )
    engine = Engine(Hierarchy(root, sensors=["t", "pick"]), mode="polling", trace=True)
    engine.on_interrupt(seen.append)
    run(engine, 2, pick="mid")
    run(engine, 1, pick="other")
    assert [i.path for i in seen] == ["Root/Mid/Leaf", "Root/Mid"]
    assert not engine.instance("Root/Mid").active
    assert engine.instance("Root/Other").active
