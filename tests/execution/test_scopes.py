"""Scoped invocations: one definition running for several robots, each with its own sensors
and effectors."""

import pytest

from taskhier import (
    Concurrent,
    Engine,
    ExecutionError,
    Hierarchy,
    HierarchyError,
    Invoke,
    Module,
    Primitive,
)


def robot() -> Module:
    """Reads its sensor `x` and drives its `motor` at twice that."""
    return Module("Robot", inputs=("x",), actions=(Primitive("motor", lambda x: 2 * x),))


def team(*names: str, scoped: bool = True) -> Module:
    body = robot()
    both = Concurrent(
        *(Invoke(body, instance=n, scope=n if scoped else "") for n in names), name="team"
    )
    return Module("Team", actions=(both,))


def test_each_scoped_branch_reads_and_commands_under_its_own_name() -> None:
    engine = Engine(Hierarchy(team("R1", "R2"), sensors=["x"]), trace=True)
    command = engine.tick({"R1.x": 1, "R2.x": 3})
    assert command == {"R1.motor": 2, "R2.motor": 6}
    assert engine.instance("Team/R2").state == 3
    assert {n.path for n in engine.record().nodes} == {"Team", "Team/R1", "Team/R2"}


def test_without_scopes_the_shared_effector_is_refused_at_build() -> None:
    with pytest.raises(HierarchyError, match="both command effector 'motor'"):
        Hierarchy(team("R1", "R2", scoped=False), sensors=["x"])


def test_scopes_nest() -> None:
    league = Module("League", actions=(Invoke(team("R1", "R2"), scope="blue"),))
    command = Engine(Hierarchy(league, sensors=["x"])).tick({"blue.R1.x": 5, "blue.R2.x": 1})
    assert command == {"blue.R1.motor": 10, "blue.R2.motor": 2}


def test_a_missing_scoped_sensor_is_named_with_its_scope() -> None:
    engine = Engine(Hierarchy(team("R1", "R2"), sensors=["x"]))
    with pytest.raises(ExecutionError, match=r"R2\.x"):
        engine.tick({"R1.x": 1})


def test_one_child_instance_in_two_scopes_is_refused() -> None:
    body = robot()
    twice = Module(
        "Twice",
        inputs=("x",),
        actions=(Invoke(body, scope="a"), Invoke(body, scope="b")),
        policy=lambda x: None,
    )
    with pytest.raises(HierarchyError, match="in two scopes"):
        Hierarchy(twice, sensors=["x"])


def test_a_scope_with_a_slash_is_refused() -> None:
    with pytest.raises(TypeError, match="scope"):
        Invoke(robot(), scope="a/b")
