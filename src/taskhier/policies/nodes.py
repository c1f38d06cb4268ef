"""The nodes of a decision tree: a `Branch` tests a condition, a `Leaf` is a module state with
its action. Nodes are immutable values, compared by content."""

from __future__ import annotations

import re
from collections.abc import Callable, Hashable, Iterator
from dataclasses import dataclass

from taskhier.policies.expr import Expression

_STATE_FORBIDDEN = re.compile(r"[\[\]\n]")


@dataclass(frozen=True, slots=True)
class Leaf:
    """A leaf: `action` (any hashable value, e.g. a label or a taskhier Action) and the name
    of the module state the leaf stands for, if any."""

    action: Hashable
    state: str | None = None

    def __post_init__(self) -> None:
        if self.state is not None and (
            not isinstance(self.state, str)
            or not self.state.strip()
            or _STATE_FORBIDDEN.search(self.state)
            or self.state != self.state.strip()
        ):
            raise ValueError(
                f"a leaf's state name must be a non-empty string without brackets, newlines "
                f"or surrounding spaces, got {self.state!r}"
            )


@dataclass(frozen=True, slots=True, init=False)
class Branch:
    """A decision: go to `if_true` when `condition` holds, else to `if_false`.

    The condition may be given as text; it is parsed and checked into an `Expression`.
    """

    condition: Expression
    if_true: Node
    if_false: Node

    def __init__(self, condition: Expression | str, if_true: Node, if_false: Node) -> None:
        if not isinstance(condition, Expression):
            condition = Expression(condition)
        for child in (if_true, if_false):
            if not isinstance(child, Branch | Leaf):
                raise TypeError(f"a branch's children are Branch or Leaf nodes, got {child!r}")
        object.__setattr__(self, "condition", condition)
        object.__setattr__(self, "if_true", if_true)
        object.__setattr__(self, "if_false", if_false)


Node = Branch | Leaf


def walk(root: Node) -> Iterator[Node]:
    """Every node, in the order the text form lists them (the true side first)."""
    pending: list[Node] = [root]
    while pending:
        node = pending.pop()
        yield node
        if isinstance(node, Branch):
            pending.append(node.if_false)
            pending.append(node.if_true)


def map_leaves(root: Node, change: Callable[[Leaf], Leaf]) -> Node:
    """The same tree with every leaf replaced by `change(leaf)`."""
    if isinstance(root, Leaf):
        return change(root)
    return Branch(
        root.condition, map_leaves(root.if_true, change), map_leaves(root.if_false, change)
    )


def depth(root: Node) -> int:
    """The number of branches on the longest path from the root to a leaf."""
    deepest = 0
    pending: list[tuple[Node, int]] = [(root, 0)]
    while pending:
        node, level = pending.pop()
        if isinstance(node, Branch):
            pending.append((node.if_true, level + 1))
            pending.append((node.if_false, level + 1))
        else:
            deepest = max(deepest, level)
    return deepest


def action_label(action: Hashable) -> str:
    """How an action is shown in text, rules and pictures: a string as itself, a taskhier
    Action (or anything with a string `name`) by its name, other values by repr."""
    if isinstance(action, str):
        return action
    name = getattr(action, "name", None)
    return name if isinstance(name, str) else repr(action)
