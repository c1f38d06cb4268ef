"""Compiled trees make the same decisions as the interpreter (property test), for every kind."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from taskhier.policies import Branch, DecisionTree, Leaf, Node, role_tree

CONSTANTS = {"K": 0.5, "N": -2, "INF": math.inf, "NAME": "a", "BOX": (1, 2)}

numbers = st.recursive(
    st.sampled_from(["x", "y", "K", "N", "INF", "0", "1", "-3", "2.5", "1e-3"]),
    lambda inner: st.one_of(
        st.tuples(inner, st.sampled_from(["+", "-", "*", "/"]), inner).map(
            lambda t: f"({t[0]} {t[1]} {t[2]})"
        ),
        inner.map(lambda a: f"-{a}"),
        inner.map(lambda a: f"abs({a})"),
        st.lists(inner, min_size=2, max_size=3).flatmap(
            lambda args: st.sampled_from(["min", "max"]).map(lambda f: f"{f}({', '.join(args)})")
        ),
    ),
    max_leaves=4,
)
comparisons = st.sampled_from(["<", "<=", ">", ">=", "==", "!="])
conditions = st.recursive(
    st.one_of(
        st.tuples(numbers, comparisons, numbers).map(" ".join),
        st.tuples(numbers, comparisons, numbers, comparisons, numbers).map(" ".join),
        st.sampled_from(
            ["r is None", "r is not None", "r == 'a'", "r != NAME", "r == 'b' or x > K"]
        ),
    ),
    lambda inner: st.one_of(
        inner.map(lambda a: f"not ({a})"),
        st.tuples(inner, st.sampled_from(["and", "or"]), inner).map(
            lambda t: f"({t[0]}) {t[1]} ({t[2]})"
        ),
    ),
    max_leaves=3,
)
leaves = st.builds(Leaf, st.sampled_from(["a", "b", "c"]), st.sampled_from([None, "s1", "s2"]))
trees: st.SearchStrategy[Node] = st.recursive(
    leaves, lambda inner: st.builds(Branch, conditions, inner, inner), max_leaves=8
)
values = st.fixed_dictionaries(
    {
        "x": st.one_of(st.integers(-3, 3), st.floats(-5, 5)),
        "y": st.one_of(st.integers(-3, 3), st.floats(allow_nan=True)),
        "r": st.sampled_from([None, "a", "b"]),
    }
)


def outcome(decide: Any, *args: Any) -> Any:
    """The leaf chosen, or the type of the error raised (e.g. a division by zero)."""
    try:
        return decide(*args)
    except Exception as err:
        return type(err)


@given(trees, values)
def test_compiled_functions_agree_with_the_interpreter(root: Node, point: dict[str, Any]) -> None:
    tree = DecisionTree(root, CONSTANTS)
    expected = outcome(tree.leaf_for, point)
    ordered = [point[name] for name in tree.variables]
    assert outcome(tree.compile("mapping", returns="leaf"), point) is expected
    assert outcome(tree.compile("attrs", returns="leaf"), SimpleNamespace(**point)) is expected
    assert outcome(tree.compile("positional", returns="leaf"), *ordered) is expected
    if isinstance(expected, Leaf):
        assert tree.compile("mapping")(point) == expected.action
        assert tree.compile("mapping", returns="state")(point) == expected.state


@given(trees)
def test_text_round_trips(root: Node) -> None:
    tree = DecisionTree(root, CONSTANTS)
    assert DecisionTree.parse(str(tree), CONSTANTS) == tree


def test_constants_are_inlined_when_they_are_literals() -> None:
    source = role_tree().source("positional")
    assert "def decide(ball_dist, last_role, other_dist, role):" in source
    assert "other_dist + 0.5" in source and "T1" not in source
    odd = DecisionTree(Branch("x < INF and r == BOX", Leaf("a"), Leaf("b")), CONSTANTS)
    assert "INF" not in odd.source() and "__k" in odd.source()
    assert odd.compile()(SimpleNamespace(x=1, r=(1, 2))) == "a"
    assert "state['x']" in odd.source("mapping")


def test_the_generated_code_sees_only_abs_min_max() -> None:
    tree = DecisionTree(Branch("abs(x) > 1", Leaf("a"), Leaf("b")))
    function = tree.compile("positional")
    assert set(function.__globals__["__builtins__"]) == {"abs", "min", "max"}
    assert function(-2) == "a"


@pytest.mark.parametrize("big_side_first", [False, True])
def test_long_chains_compile_with_shallow_nesting(big_side_first: bool) -> None:
    root: Node = Leaf("last")
    for i in reversed(range(300)):
        small = Leaf(f"below {i}")
        root = (
            Branch(f"x >= {i}", root, small) if big_side_first else Branch(f"x < {i}", small, root)
        )
    tree = DecisionTree(root)
    source = tree.source("positional")
    assert max(len(line) - len(line.lstrip()) for line in source.splitlines()) <= 12
    assert ("if not x >= 0:" in source) is big_side_first
    assert tree.compile("positional")(150.5) == tree.decide({"x": 150.5}) == "below 151"


def test_unknown_kinds_are_refused() -> None:
    with pytest.raises(ValueError, match="unknown compile kind 'dict'"):
        role_tree().compile("dict")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="unknown compile result 'label'"):
        role_tree().compile(returns="label")  # type: ignore[arg-type]
