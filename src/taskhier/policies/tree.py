"""`DecisionTree`: a policy as data (paper §II-E), interpreted, printed, drawn and compiled.

The tree partitions the values of named variables into module states (its leaves), each
with its action. `decide` interprets it (the reference semantics); `compile` generates a
Python function that agrees with `decide` and is what a module should run every tick.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from types import MappingProxyType
from typing import Any

from taskhier.policies import codegen, render, text
from taskhier.policies.codegen import Kind, Returns
from taskhier.policies.expr import check_name, check_names
from taskhier.policies.nodes import Branch, Leaf, Node, action_label, depth, map_leaves, walk


class DecisionTree:
    """An immutable decision tree over named variables and named constants.

    Every name a condition reads is a constant if `constants` has it, else a variable. With
    `variables` declared, a name that is neither raises ValueError naming the condition.
    """

    __slots__ = ("_constants", "_root", "_variables")

    _constants: Mapping[str, Any]
    _root: Node
    _variables: tuple[str, ...]

    def __init__(
        self,
        root: Node,
        constants: Mapping[str, Any] | None = None,
        *,
        variables: Iterable[str] | None = None,
    ) -> None:
        if not isinstance(root, Branch | Leaf):
            raise TypeError(f"a decision tree's root is a Branch or a Leaf, got {root!r}")
        given = dict(constants or {})
        for name in given:
            check_name(name, "constant")
        declared = _declared(variables, given)
        names: set[str] = set()
        for node in walk(root):
            if isinstance(node, Branch):
                check_names(node.condition, given, declared)
                names |= node.condition.names
        self._root = root
        self._constants = MappingProxyType(given)
        self._variables = tuple(sorted(names - given.keys()))

    @classmethod
    def parse(
        cls,
        source: str,
        constants: Mapping[str, Any] | None = None,
        *,
        variables: Iterable[str] | None = None,
    ) -> DecisionTree:
        """Read the indented if/elif/else text form (grammar in `taskhier.policies.text`);
        leaf actions are strings, to be replaced with `bind`. Errors name the line."""
        given = dict(constants or {})
        root = text.parse_tree(source, given, _declared(variables, given))
        return cls(root, given, variables=variables)

    # ------------------------------------------------------------------ structure
    @property
    def root(self) -> Node:
        """The root node."""
        return self._root

    @property
    def constants(self) -> Mapping[str, Any]:
        """The named constants, read-only."""
        return self._constants

    @property
    def variables(self) -> tuple[str, ...]:
        """The variables the conditions read, sorted (the order of `compile("positional")`)."""
        return self._variables

    @property
    def leaves(self) -> tuple[Leaf, ...]:
        """The leaves in text order."""
        return tuple(n for n in walk(self._root) if isinstance(n, Leaf))

    @property
    def depth(self) -> int:
        """The number of decisions on the longest path (0 for a single leaf)."""
        return depth(self._root)

    @property
    def n_leaves(self) -> int:
        """The number of leaves, i.e. of module states the tree distinguishes."""
        return len(self.leaves)

    # ------------------------------------------------------------------ deciding
    def leaf_for(self, values: Mapping[str, Any]) -> Leaf:
        """The leaf the values reach, interpreting each condition on the way."""
        node = self._root
        constants = self._constants
        while isinstance(node, Branch):
            node = node.if_true if node.condition.evaluate(values, constants) else node.if_false
        return node

    def decide(self, values: Mapping[str, Any]) -> Any:
        """The action of the leaf the values reach (the reference semantics of the tree)."""
        return self.leaf_for(values).action

    def bind(self, mapping: Mapping[Hashable, Any]) -> DecisionTree:
        """The same tree with each leaf action replaced by `mapping[action]` (e.g. a label
        by an Invoke); raises ValueError naming the labels the mapping lacks."""
        missing = list(
            dict.fromkeys(leaf.action for leaf in self.leaves if leaf.action not in mapping)
        )
        if missing:
            raise ValueError(
                f"bind: no action for {', '.join(repr(m) for m in missing)} "
                f"(the mapping has {', '.join(repr(k) for k in mapping) or 'nothing'})"
            )
        root = map_leaves(self._root, lambda leaf: Leaf(mapping[leaf.action], leaf.state))
        return DecisionTree(root, self._constants)

    # ------------------------------------------------------------------ compiling
    def source(self, kind: Kind = "attrs", *, returns: Returns = "action") -> str:
        """The Python source `compile` builds, for reading and debugging."""
        return codegen.tree_source(self._root, self._constants, self._variables, kind, returns)[0]

    def compile(self, kind: Kind = "attrs", *, returns: Returns = "action") -> Callable[..., Any]:
        """A generated Python function that makes the same decisions as `decide`.

        `kind` says how it reads the variables: "attrs" takes one state object and reads
        `state.<var>` (a NamedTuple, dataclass or slots object), "mapping" reads
        `state["var"]`, "positional" takes the variables as arguments in `variables` order.
        It returns the leaf's action, the Leaf itself, or its state name (`returns`).
        Constants are inlined, so later changes to the mapping given do not affect it.
        """
        return codegen.compile_tree(self._root, self._constants, self._variables, kind, returns)

    def as_policy(self) -> Callable[[Any], Any]:
        """state → action, reading the state's attributes: a module's `policy`."""
        policy: Callable[[Any], Any] = self.compile("attrs")
        return policy

    # ------------------------------------------------------------------ showing
    def rules(self) -> list[str]:
        """One readable IF … THEN rule per leaf."""
        return render.rules(self._root)

    def to_dot(self, name: str = "decision_tree") -> str:
        """Graphviz DOT source of the tree."""
        return render.to_dot(self._root, name)

    def __str__(self) -> str:
        return text.format_tree(self._root)

    def __repr__(self) -> str:
        actions = ", ".join(dict.fromkeys(action_label(leaf.action) for leaf in self.leaves))
        return (
            f"<DecisionTree {self.n_leaves} leaves, depth {self.depth}, "
            f"variables ({', '.join(self._variables)}), actions ({actions})>"
        )

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, DecisionTree)
            and other._root == self._root
            and dict(other._constants) == dict(self._constants)
        )

    def __hash__(self) -> int:
        return hash(self._root)


def _declared(
    variables: Iterable[str] | None, constants: Mapping[str, Any]
) -> frozenset[str] | None:
    if variables is None:
        return None
    declared = frozenset(variables)
    for name in declared:
        check_name(name, "variable")
    both = sorted(declared & constants.keys())
    if both:
        raise ValueError(f"{both[0]!r} is declared both as a variable and as a constant")
    return declared
