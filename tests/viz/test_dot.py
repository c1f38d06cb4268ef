"""DOT export of the static hierarchy."""

from taskhier import Concurrent, Hierarchy, Module, Primitive, Sequential
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.viz.dot import hierarchy_to_dot


def test_the_house_graph_marks_concurrent_actions_and_block_links() -> None:
    text = hierarchy_to_dot(build_house("continue"))
    assert text.startswith('digraph "House" {') and text.rstrip().endswith("}")
    assert text.count('label="⊗ continue"') == 4
    assert '"House#3" -> "X" [label="2, null"];' in text
    assert '"X" -> "House" [style=dashed' in text
    assert 'sensors -> "Y"' in text


def test_sequential_actions_are_marked_with_oplus() -> None:
    a = Module("A", actions=(Primitive("a", 1),))
    b = Module("B", actions=(Primitive("b", 1),))
    root = Module("Root", actions=(Sequential(a, b), Concurrent(a, b)), policy=lambda s: None)
    text = hierarchy_to_dot(Hierarchy(root))
    assert 'label="⊕"' in text and 'label="⊗ all"' in text
    assert '"A" [shape=box, label="A\\na=1"];' in text


def test_the_runswift_graph_reaches_the_joint_motors_and_names_functions_not_addresses() -> None:
    from taskhier.domains.soccer.runswift import build_hierarchy

    text = hierarchy_to_dot(build_hierarchy())
    assert 'label="LKneePitch"' in text and 'label="RAnklePitch"' in text
    assert "0x" not in text, "a function parameter printed with its memory address"
    assert "forward=<lambda>" in text
