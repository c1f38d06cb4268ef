"""Per-instance runtime state: one definition, several instances, none sharing state."""

from typing import Any

import pytest

from taskhier import Concurrent, Engine, Hierarchy, Invoke, Module, Primitive


def odometer() -> Module:
    """Accumulates its sensor into per-instance memory; emits the running total."""

    def observe(memory: dict[str, int], speed: int) -> int:
        memory["total"] += speed
        return memory["total"]

    return Module(
        "Odometer",
        inputs=("speed",),
        observe=observe,
        memory=lambda: {"total": 0},
        actions=(Primitive("log", lambda total: total),),
    )


def test_two_leaves_on_one_effector_in_one_tick_name_both_paths() -> None:
    wheel = odometer()
    left = Module("Left", actions=(Invoke(wheel),))
    right = Module("Right", actions=(Invoke(wheel),))
    per_robot = Module(
        "Robot",
        actions=(Concurrent(left, right),),
    )
    with pytest.raises(Exception, match="effector 'log'"):
        Hierarchy(per_robot, sensors=["speed"])
    engine = Engine(Hierarchy(per_robot, sensors=["speed"], allow_shared_effectors=True))
    with pytest.raises(
        Exception,
        match="commanded twice in tick 1: by Robot/Left/Odometer and by Robot/Right/Odometer",
    ):
        engine.tick({"speed": 2})


def test_instances_under_different_paths_do_not_share_memory() -> None:
    meter = odometer()
    pick_a, pick_b = Invoke(meter, instance="a"), Invoke(meter, instance="b")
    root = Module(
        "Root", inputs=("which",), actions=(pick_a, pick_b), policy={"a": pick_a, "b": pick_b}
    )
    engine = Engine(Hierarchy(root, sensors=["speed", "which"]))
    for which, speed in [("a", 1), ("a", 1), ("b", 10), ("a", 1)]:
        engine.tick({"which": which, "speed": speed})
    a, b = engine.instance("Root/a"), engine.instance("Root/b")
    assert a.module is b.module, "one definition"
    assert a.memory == {"total": 3} and b.memory == {"total": 10}
    assert a.memory is not b.memory


def test_definitions_are_reusable_across_robots() -> None:
    def robot(name: str) -> Module:
        return Module(name, actions=(Invoke(odometer()),))

    first = robot("Robot1")
    second = Module("Robot2", actions=first.actions)
    team = Module("Team", actions=(Concurrent(first, second),))
    engine = Engine(Hierarchy(team, sensors=["speed"], allow_shared_effectors=True))
    paths = [inst.path for inst in engine.instances]
    assert paths == [
        "Team",
        "Team/Robot1",
        "Team/Robot1/Odometer",
        "Team/Robot2",
        "Team/Robot2/Odometer",
    ]


def test_an_unknown_path_lists_the_known_ones() -> None:
    engine = Engine(Hierarchy(Module("Solo", actions=(Primitive("a", 1),))))
    with pytest.raises(KeyError, match="known paths: Solo"):
        engine.instance("Solo/Nobody")


def test_reset_forgets_runtime_state() -> None:
    meter = odometer()
    engine = Engine(Hierarchy(Module("Root", actions=(Invoke(meter),)), sensors=["speed"]))
    for _ in range(3):
        engine.tick({"speed": 5})
    inst: Any = engine.instance("Root/Odometer")
    assert inst.memory == {"total": 15}
    engine.reset()
    assert inst.memory == {"total": 0} and not inst.active and engine.tick_no == 0
    assert engine.tick({"speed": 1}) == {"log": 1}
