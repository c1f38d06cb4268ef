"""DecisionTree: construction checks, deciding, binding actions, and use as a module policy."""

from collections.abc import Hashable
from dataclasses import FrozenInstanceError

import pytest

from taskhier import Engine, Hierarchy, Invoke, Module, Primitive
from taskhier.policies import Branch, DecisionTree, Leaf, RoleState, role_tree


def test_names_split_into_constants_and_variables() -> None:
    tree = DecisionTree(Branch("x > y + T", Leaf("a"), Leaf("b")), {"T": 1, "unused": 2})
    assert tree.variables == ("x", "y")
    assert dict(tree.constants) == {"T": 1, "unused": 2}
    with pytest.raises(TypeError):
        tree.constants["T"] = 3  # type: ignore[index]


def test_the_constructor_checks_names() -> None:
    root = Branch("x > T", Leaf("a"), Leaf("b"))
    with pytest.raises(ValueError, match="unknown name 'x' in condition 'x > T'"):
        DecisionTree(root, {"T": 1}, variables=["y"])
    with pytest.raises(ValueError, match="declared both as a variable and as a constant"):
        DecisionTree(root, {"T": 1}, variables=["x", "T"])
    with pytest.raises(ValueError, match="constant name 'max' is reserved"):
        DecisionTree(root, {"max": 1})
    with pytest.raises(ValueError, match="constant name 'a b' is not an identifier"):
        DecisionTree(root, {"a b": 1})
    with pytest.raises(TypeError, match="root is a Branch or a Leaf"):
        DecisionTree("x > 1")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="children are Branch or Leaf"):
        Branch("x > 1", Leaf("a"), "b")  # type: ignore[arg-type]


def test_nodes_and_trees_are_immutable_values() -> None:
    leaf = Leaf("a", "s")
    with pytest.raises(FrozenInstanceError):
        leaf.action = "b"  # type: ignore[misc]
    with pytest.raises(FrozenInstanceError):
        Branch("x > 1", leaf, leaf).if_true = leaf  # type: ignore[misc]
    assert role_tree() == role_tree() and hash(role_tree()) == hash(role_tree())
    assert role_tree() != role_tree({"T1": 1.0, "T2": 0.2})
    assert repr(role_tree()).startswith("<DecisionTree 5 leaves, depth 3")


def test_decide_reads_only_the_variables_on_the_path() -> None:
    tree = role_tree()
    assert tree.decide({"role": None}) == "striker"
    with pytest.raises(KeyError, match="'last_role'"):
        tree.decide({"role": "striker"})


def test_bind_replaces_labels_and_names_the_missing_ones() -> None:
    tree = role_tree()
    bound = tree.bind({"striker": 1, "supporter": 2, "goalie": 3})
    assert [leaf.action for leaf in bound.leaves] == [1, 2, 1, 1, 2]
    assert [leaf.state for leaf in bound.leaves] == [leaf.state for leaf in tree.leaves]
    assert bound.constants == tree.constants
    with pytest.raises(
        ValueError, match="bind: no action for 'supporter' \\(the mapping has 'striker'\\)"
    ):
        tree.bind({"striker": 1})


def test_a_bound_tree_is_a_module_policy() -> None:
    """Algorithm 1 choosing between two child modules, ticked by the engine."""
    striker = Module("Striker", actions=(Primitive("walk", "to ball"),))
    supporter = Module("Supporter", actions=(Primitive("walk", "to cover"),))
    calls: dict[Hashable, Invoke] = {"striker": Invoke(striker), "supporter": Invoke(supporter)}
    role = Module(
        "Role",
        inputs=("role", "last_role", "ball_dist", "other_dist"),
        observe=RoleState,
        actions=tuple(calls.values()),
        policy=role_tree().bind(calls).as_policy(),
    )
    engine = Engine(Hierarchy(role, sensors=["role", "last_role", "ball_dist", "other_dist"]))
    near = {"role": "striker", "last_role": "striker", "ball_dist": 1.0, "other_dist": 2.0}
    assert engine.tick(near) == {"walk": "to ball"}
    assert engine.tick({**near, "ball_dist": 3.0}) == {"walk": "to cover"}
    assert engine.tick({**near, "role": None, "ball_dist": 3.0}) == {"walk": "to ball"}
