"""Hierarchy validation: every error names the modules at fault."""

import pytest

from taskhier import (
    NULL,
    Concurrent,
    Exit,
    Hierarchy,
    HierarchyError,
    Invoke,
    Module,
    Primitive,
    Sequential,
)
from taskhier.domains.fourroom.hierarchy import build_house


def leaf(name: str, effector: str, *inputs: str) -> Module:
    return Module(name, inputs=inputs, actions=(Primitive(effector, 1),))


def test_a_cycle_is_printed() -> None:
    a = Module("A", actions=(Invoke("B"),))
    b = Module("B", actions=(Invoke("C"),))
    c = Module("C", actions=(Invoke("A"),))
    with pytest.raises(HierarchyError, match="cycle in the task-hierarchy: A → B → C → A"):
        Hierarchy(a, modules=[b, c])


def test_an_unknown_child_is_named() -> None:
    root = Module("Root", actions=(Invoke("Ghost"),))
    with pytest.raises(HierarchyError, match="'Root' invokes unknown child 'Ghost'"):
        Hierarchy(root)


def test_concurrent_exit_arity_must_match_children() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    act = Concurrent(a, b, exit=((1, NULL), (2, NULL), (3, NULL)))
    root = Module("Root", actions=(act,))
    with pytest.raises(HierarchyError, match=r"'Root'.*2 child invocations.*lists 3"):
        Hierarchy(root)


def test_sequential_exit_arity_must_match_children() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    root = Module("Root", actions=(Sequential(a, b, exit=(1, NULL)),))
    with pytest.raises(HierarchyError, match=r"'Root'.*2 children.*got 2 entries"):
        Hierarchy(root)


def test_concurrent_branches_may_not_share_an_effector() -> None:
    a, b = leaf("A", "arm"), leaf("B", "arm")
    root = Module("Root", actions=(Concurrent(a, b),))
    with pytest.raises(HierarchyError, match="branches A and B that both command effector 'arm'"):
        Hierarchy(root)


def test_shared_effectors_through_deeper_modules_are_found() -> None:
    deep = leaf("Deep", "head")
    mid = Module("Mid", actions=(Invoke(deep),))
    other = leaf("Other", "head")
    root = Module("Root", actions=(Concurrent(mid, other),))
    with pytest.raises(HierarchyError, match="effector 'head'"):
        Hierarchy(root)
    Hierarchy(root, allow_shared_effectors=True)


def test_goal_actions_count_as_branch_effectors() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    on_a = Primitive("a", 0)
    root = Module("Root", actions=(Concurrent(a, b, exit=((1, NULL), (1, on_a))),))
    with pytest.raises(HierarchyError, match="effector 'a'"):
        Hierarchy(root)


def test_an_unprovided_input_is_named() -> None:
    child = leaf("Child", "e", "speed")
    root = Module("Root", inputs=("Child", "altitude"), actions=(Invoke(child),))
    with pytest.raises(HierarchyError, match="'Child' reads input 'speed'"):
        Hierarchy(root, sensors=["altitude"])
    with pytest.raises(HierarchyError, match="'Root' reads input 'altitude'"):
        Hierarchy(root, sensors=["speed"])
    Hierarchy(root, sensors=["speed", "altitude"])


def test_two_definitions_with_one_name_are_rejected() -> None:
    root = Module(
        "Root", actions=(Concurrent(leaf("A", "a"), Invoke(leaf("A", "b"), instance="a2")),)
    )
    with pytest.raises(HierarchyError, match="both named 'A'"):
        Hierarchy(root)


def test_one_instance_name_for_two_children_is_rejected() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    root = Module(
        "Root",
        actions=(Invoke(a, instance="kid"), Invoke(b, instance="kid")),
        policy=lambda s: None,
    )
    with pytest.raises(HierarchyError, match="two different children 'A' and 'B'"):
        Hierarchy(root)


def test_several_actions_need_a_policy() -> None:
    root = Module("Root", actions=(Primitive("a", 1), Primitive("a", 2)))
    with pytest.raises(HierarchyError, match="'Root' has 2 actions but no policy"):
        Hierarchy(root)


def test_policy_tables_must_use_declared_actions() -> None:
    stray = Primitive("a", 3)
    root = Module("Root", actions=(Primitive("a", 1), NULL), policy={0: stray})
    with pytest.raises(HierarchyError, match="maps state 0 to 'a=3'"):
        Hierarchy(root)


def test_perception_modules_are_read_not_invoked() -> None:
    ball = Module("Ball", inputs=("camera",))
    root = Module("Root", actions=(Invoke(ball),))
    with pytest.raises(HierarchyError, match="invokes 'Ball', which has no actions"):
        Hierarchy(root, sensors=["camera"])


def test_goal_actions_must_be_executable_by_the_child() -> None:
    grandchild = leaf("G", "g")
    child = leaf("C", "c")
    root = Module("Root", actions=(Invoke(child, Exit(1, Invoke(grandchild))),))
    with pytest.raises(HierarchyError, match="goal action G, which 'C' does not declare"):
        Hierarchy(root)


def test_perception_inputs_are_instantiated_under_their_reader() -> None:
    ball = Module("Ball", inputs=("camera",), observe=lambda c: c * 2)
    root = Module("Root", inputs=(ball,), actions=(Primitive("a", 1),))
    h = Hierarchy(root, sensors=["camera"])
    assert h.children(root) == {"Ball": ball}
    assert h.describe()["modules"]["Ball"]["inputs"] == ["camera"]


def test_the_four_room_house_is_valid() -> None:
    h = build_house()
    assert set(h.modules) == {"House", "X", "Y"}
    assert h.effectors(h.root) == {"x", "y"}
    assert h.describe()["modules"]["House"]["children"] == ["X", "Y"]
