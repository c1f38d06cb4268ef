"""Action definitions: names, goal distribution from exit tuples, argument checks."""

import pytest

from taskhier import NULL, Concurrent, Exit, Invoke, Module, Null, Primitive, Scheme, Sequential


def leaf(name: str, effector: str) -> Module:
    return Module(name, actions=(Primitive(effector, 1),))


def test_primitive_names_and_values() -> None:
    assert Primitive("x", -1).name == "x=-1"
    assert Primitive("x", -1, name="left").name == "left"
    assert Primitive("knee", lambda s: s).name == "knee=<lambda>"
    with pytest.raises(TypeError, match="effector"):
        Primitive("", 1)


def test_null_is_a_named_action() -> None:
    assert isinstance(NULL, Null)
    assert NULL.name == "null"


def test_invoke_defaults_its_instance_name_to_the_module() -> None:
    a = leaf("A", "a")
    assert Invoke(a).instance == "A"
    assert Invoke(a, instance="left").instance == "left"
    assert Invoke("A").module_name == "A"
    call = Invoke(a, Exit(3, NULL), speed=2)
    assert call.name == "A(3, null, speed=2)"
    assert call.params == {"speed": 2}
    with pytest.raises(TypeError, match="goal must be an Exit"):
        Invoke(a, goal=3)  # type: ignore[arg-type]


def test_concurrent_exit_tuple_becomes_child_goals() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    up = Primitive("b", 1, name="up")
    both = Concurrent(a, b, exit=((2, NULL), (9, up)))
    goals = [p.goal for p in both.invokes()]
    assert [(g.when, g.action) for g in goals if g is not None] == [(2, NULL), (9, up)]
    assert both.scheme is Scheme.ALL
    assert Concurrent(a, b, scheme="any").scheme is Scheme.ANY


def test_concurrent_needs_two_parts_and_pairs() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    with pytest.raises(TypeError, match="at least two"):
        Concurrent(a)
    with pytest.raises(TypeError, match="pairs"):
        Concurrent(a, b, exit=(2, 3))  # type: ignore[arg-type]


def test_sequential_exit_gives_the_last_child_the_exit_action() -> None:
    a, b = leaf("A", "a"), leaf("B", "b")
    fin = Primitive("a", 0, name="fin")
    seq = Sequential(a, b, exit=(1, 2, fin))
    assert [(p.goal.when, p.goal.action) for p in seq.parts if p.goal] == [(1, None), (2, None)]
    assert [(p.goal.when, p.goal.action) for p in seq.last_parts if p.goal] == [
        (1, fin),
        (2, fin),
    ]


def test_exit_tests_values_and_predicates() -> None:
    assert Exit(3).test(3) and not Exit(3).test(4)
    assert Exit(lambda s: s > 2).test(5)
    assert repr(Exit(3, NULL)) == "Exit(3, null)"
