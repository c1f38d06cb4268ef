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


def counting_filter() -> Module:
    """A perception module with memory: counts the ticks it was sensed, sums its sensor."""

    def observe(memory: dict[str, int], seen: int) -> tuple[int, int]:
        memory["ticks"] += 1
        memory["sum"] += seen
        return memory["ticks"], memory["sum"]

    return Module(
        "Filter", inputs=("seen",), observe=observe, memory=lambda: {"ticks": 0, "sum": 0}
    )


def two_readers(ball: Module) -> Module:
    """A robot whose root and whose one child both read the perception module ``ball``."""
    head = Module("Head", inputs=(ball,), actions=(Primitive("yaw", lambda s: s[1]),))
    return Module("Robot", inputs=(ball,), actions=(Invoke(head),))


def test_readers_in_one_scope_share_one_perception_instance() -> None:
    ball = counting_filter()
    engine = Engine(Hierarchy(two_readers(ball), sensors=["seen"]))
    for seen in (1, 2, 3):
        command = engine.tick({"seen": seen})
    assert command == {"yaw": 6}
    shared = engine.instance("Robot/Filter")
    assert engine.instance("Robot/Head").children["Filter"] is shared
    assert shared.memory == {"ticks": 3, "sum": 6}
    assert [i.path for i in engine.root.walk()].count("Robot/Filter") == 1


def test_each_scope_has_its_own_perception_instance() -> None:
    ball = counting_filter()
    robot = two_readers(ball)
    team = Module(
        "Team",
        actions=(
            Concurrent(
                Invoke(robot, instance="A", scope="A"), Invoke(robot, instance="B", scope="B")
            ),
        ),
    )
    engine = Engine(Hierarchy(team, sensors=["seen"]))
    command = engine.tick({"A.seen": 1, "B.seen": 10})
    assert command == {"A.yaw": 1, "B.yaw": 10}
    assert engine.instance("Team/A/Filter") is not engine.instance("Team/B/Filter")


def test_a_shared_filter_keeps_running_while_its_first_reader_is_inactive() -> None:
    ball = counting_filter()
    watcher = Module("Watcher", inputs=(ball,), actions=(Primitive("yaw", lambda s: s[0]),))
    scanner = Module("Scanner", inputs=(ball,), actions=(Primitive("yaw", 0),))
    watch, scan = Invoke(watcher), Invoke(scanner)
    root = Module(
        "Robot",
        inputs=("look",),
        actions=(watch, scan),
        policy=lambda look: watch if look else scan,
    )
    engine = Engine(Hierarchy(root, sensors=["seen", "look"]))
    for look in (False, False, True):
        command = engine.tick({"seen": 1, "look": look})
    assert (
        engine.instance("Robot/Watcher/Filter")
        is engine.instance("Robot/Scanner").children["Filter"]
    )
    assert command == {"yaw": 3}


def test_reset_restarts_a_shared_perception_instance_once() -> None:
    ball = counting_filter()
    engine = Engine(Hierarchy(two_readers(ball), sensors=["seen"]))
    engine.tick({"seen": 5})
    engine.reset()
    engine.tick({"seen": 1})
    assert engine.instance("Robot/Filter").memory == {"ticks": 1, "sum": 1}
