"""Each action kind executed by the engine: primitive, null, unitary, ⊕, ⊗, and their mix."""

from typing import Any

import pytest

from taskhier import (
    NULL,
    Concurrent,
    Engine,
    ExecutionError,
    Exit,
    Hierarchy,
    Invoke,
    Module,
    Primitive,
    Sequential,
)
from tests.execution.helpers import elapsed_counter, run


def test_a_primitive_commands_its_effector_every_tick() -> None:
    root = Module("R", inputs=("t",), actions=(Primitive("motor", lambda t: 10 * t),))
    records = run(Engine(Hierarchy(root, sensors=["t"]), trace=True), 3)
    assert [r.command for r in records] == [{"motor": 10}, {"motor": 20}, {"motor": 30}]


def test_null_commands_nothing() -> None:
    root = Module("R", actions=(NULL,))
    records = run(Engine(Hierarchy(root), trace=True), 2)
    assert [r.command for r in records] == [{}, {}]
    assert records[0].nodes[0].action == "null"


def test_unitary_child_runs_to_its_goal_then_takes_the_exit_action() -> None:
    child = elapsed_counter("C", "c")
    stop = Primitive("c", "stop")
    go = Invoke(child, Exit(2, stop))
    rest = Primitive("p", 1)
    root = Module(
        "R",
        inputs=("C",),
        actions=(go, rest),
        policy=lambda s, call: go if engine.tick_no <= 4 else rest,
    )
    engine = Engine(Hierarchy(root, sensors=["t"]), trace=True)
    records = run(engine, 5)
    assert [r.command for r in records] == [{"c": 0}, {"c": 1}, {"c": "stop"}, {"c": 0}, {"p": 1}]
    assert records[2].statuses()["R/C"] == "exited"
    assert records[3].statuses()["R/C"] == "started"
    assert records[4].statuses()["R/C"] == "interrupted"


def test_a_goal_without_action_ends_the_child_before_it_acts() -> None:
    child = elapsed_counter("C", "c")
    go = Invoke(child, Exit(lambda s: s >= 1))
    other = Primitive("p", "other")
    picks: list[str] = []

    def policy(state: Any) -> Any:
        picks.append("go" if not picks or picks[-1] == "other" else "other")
        return go if picks[-1] == "go" else other

    root = Module("R", actions=(go, other), policy=policy)
    engine = Engine(Hierarchy(root, sensors=["t"]), mode="hierarchical", trace=True)
    records = run(engine, 3)
    assert [r.command for r in records] == [{"c": 0}, {"p": "other"}, {"c": 0}]
    assert records[1].statuses()["R/C"] == "exited", "the child ended in tick 2 without acting"


def test_sequential_runs_each_child_once_in_an_order_chosen_by_state() -> None:
    left = elapsed_counter("LeftSock", "left")
    right = elapsed_counter("RightSock", "right")

    def cold_foot_first(state: str, remaining: Any) -> Any:
        for part in remaining:
            if part.instance.lower().startswith(state):
                return part
        return remaining[0]

    socks = Sequential(left, right, choose=cold_foot_first, exit=(1, 1, NULL))
    root = Module("Dress", inputs=("cold",), actions=(socks,))
    engine = Engine(Hierarchy(root, sensors=["t", "cold"]), trace=True)
    records = run(engine, 4, cold="right")
    assert [r.command for r in records] == [{"right": 0}, {"left": 0}, {}, {"right": 0}]
    assert records[1].statuses() == {
        "Dress": "running",
        "Dress/RightSock": "exited",
        "Dress/LeftSock": "started",
    }
    assert records[2].statuses() == {"Dress": "running", "Dress/LeftSock": "exited"}
    assert records[3].statuses()["Dress/RightSock"] == "started", "⊕ starts over afterwards"


def test_concurrent_mixes_child_modules_and_primitives() -> None:
    a = elapsed_counter("A", "a")
    both = Concurrent(a, Primitive("led", "on"))
    root = Module("R", actions=(both,))
    records = run(Engine(Hierarchy(root, sensors=["t"]), trace=True), 2)
    assert [r.command for r in records] == [{"a": 0, "led": "on"}, {"a": 1, "led": "on"}]


def test_kinds_nest_and_mix_across_levels() -> None:
    legs = Concurrent(elapsed_counter("LeftLeg", "lknee"), elapsed_counter("RightLeg", "rknee"))
    walk = Module("Walk", actions=(legs,))
    head = elapsed_counter("Head", "yaw")
    approach = Module("Approach", actions=(Concurrent(head, walk),))
    striker = Module("Striker", actions=(Sequential(approach),))
    records = run(Engine(Hierarchy(striker, sensors=["t"]), trace=True), 1)
    assert records[0].command == {"yaw": 0, "lknee": 0, "rknee": 0}
    paths = [n.path for n in records[0].nodes]
    assert "Striker/Approach/Walk/LeftLeg" in paths and "Striker/Approach/Head" in paths


def test_available_actions_may_depend_on_the_state() -> None:
    jump, duck = Primitive("legs", "jump"), Primitive("legs", "duck")
    root = Module(
        "R",
        inputs=("wall",),
        actions=(jump, duck),
        available=lambda wall: (duck,) if wall else (jump, duck),
        policy=lambda wall: jump,
    )
    engine = Engine(Hierarchy(root, sensors=["wall"]))
    assert engine.tick({"wall": False}) == {"legs": "jump"}
    with pytest.raises(ExecutionError, match="R: policy chose legs='jump' in state True"):
        engine.tick({"wall": True})


def test_a_policy_must_choose_a_declared_action() -> None:
    root = Module("R", actions=(Primitive("a", 1), NULL), policy=lambda s: Primitive("a", 1))
    with pytest.raises(ExecutionError, match="not one of the actions module 'R' declares"):
        Engine(Hierarchy(root)).tick({})


def test_a_policy_table_without_the_state_is_reported() -> None:
    one = Primitive("a", 1)
    root = Module("R", inputs=("s",), actions=(one, NULL), policy={0: one})
    with pytest.raises(ExecutionError, match="no action for state 7"):
        Engine(Hierarchy(root, sensors=["s"])).tick({"s": 7})


def test_choosing_only_actions_that_end_at_once_is_an_error() -> None:
    child = elapsed_counter("C", "c")
    go = Invoke(child, Exit(lambda s: True))
    root = Module("R", actions=(go,))
    with pytest.raises(ExecutionError, match="kept choosing actions that end at once"):
        Engine(Hierarchy(root, sensors=["t"])).tick({"t": 1})
