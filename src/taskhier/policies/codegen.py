"""Python source generated from a decision tree, for the hot path.

Each condition's checked AST is rewritten (variables become reads of the state, constants
become literals) and unparsed; the branches become nested `if`/`return` statements. The
source is compiled with only abs/min/max as builtins, and the leaves' results are bound as
closure variables, so a decision is a handful of comparisons and one return.
"""

from __future__ import annotations

import ast
import copy
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Literal

from taskhier.policies.expr import FUNCTIONS, Expression
from taskhier.policies.nodes import Branch, Leaf, Node, walk

Kind = Literal["attrs", "mapping", "positional"]
Returns = Literal["action", "leaf", "state"]
KINDS: tuple[Kind, ...] = ("attrs", "mapping", "positional")
RETURNS: tuple[Returns, ...] = ("action", "leaf", "state")
_BUILTINS = {"abs": abs, "min": min, "max": max}


class _Program:
    """The source of one compiled tree and the values its closure variables take."""

    def __init__(self, kind: Kind, constants: Mapping[str, Any], returns: Returns) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown compile kind {kind!r}; expected one of {KINDS}")
        if returns not in RETURNS:
            raise ValueError(f"unknown compile result {returns!r}; expected one of {RETURNS}")
        self.kind = kind
        self.returns = returns
        self.constants = constants
        self.bound: dict[str, Any] = {}
        self.lines: list[str] = []

    def bind(self, prefix: str, value: Any) -> str:
        name = f"__{prefix}{len(self.bound)}"
        self.bound[name] = value
        return name

    def read(self, name: str) -> ast.expr:
        if name in self.constants:
            value = self.constants[name]
            if type(value) in (bool, int, str, type(None)) or (
                type(value) is float and math.isfinite(value)
            ):
                return ast.Constant(value)
            return ast.Name(self.bind("k", value), ast.Load())
        if self.kind == "attrs":
            return ast.Attribute(ast.Name("state", ast.Load()), name, ast.Load())
        if self.kind == "mapping":
            return ast.Subscript(ast.Name("state", ast.Load()), ast.Constant(name), ast.Load())
        return ast.Name(name, ast.Load())

    def test(self, condition: Expression, negate: bool) -> str:
        program = self

        class Rewrite(ast.NodeTransformer):
            def visit_Name(self, node: ast.Name) -> ast.expr:
                return node if node.id in FUNCTIONS else program.read(node.id)

        node = Rewrite().visit(copy.deepcopy(condition.node))
        return ast.unparse(ast.UnaryOp(ast.Not(), node) if negate else node)

    def result(self, leaf: Leaf) -> str:
        value = {"action": leaf.action, "leaf": leaf, "state": leaf.state}[self.returns]
        return self.bind("r", value)

    def emit(self, node: Node, level: int, sizes: Mapping[int, int]) -> None:
        """Statements that return the result of `node`; the smaller side of each branch is
        nested so that indentation grows at most with the logarithm of the number of leaves."""
        pad = "    " * level
        while isinstance(node, Branch):
            negate = sizes[id(node.if_true)] > sizes[id(node.if_false)]
            nested, following = (
                (node.if_false, node.if_true) if negate else (node.if_true, node.if_false)
            )
            self.lines.append(f"{pad}if {self.test(node.condition, negate)}:")
            self.emit(nested, level + 1, sizes)
            node = following
        self.lines.append(f"{pad}return {self.result(node)}")


def tree_source(
    root: Node,
    constants: Mapping[str, Any],
    variables: Sequence[str],
    kind: Kind,
    returns: Returns,
) -> tuple[str, dict[str, Any]]:
    """The source of a module defining `__build(closure values...)`, which returns the
    decision function, and the values to pass to it by name."""
    program = _Program(kind, constants, returns)
    program.emit(root, 2, _leaf_counts(root))
    parameters = ", ".join(variables) if kind == "positional" else "state"
    header = [
        f"def __build({', '.join(program.bound)}):",
        f"    def decide({parameters}):",
    ]
    source = "\n".join([*header, *program.lines, "    return decide", ""])
    return source, program.bound


def compile_tree(
    root: Node,
    constants: Mapping[str, Any],
    variables: Sequence[str],
    kind: Kind,
    returns: Returns,
) -> Callable[..., Any]:
    """The decision function generated from the tree."""
    source, bound = tree_source(root, constants, variables, kind, returns)
    namespace: dict[str, Any] = {"__builtins__": dict(_BUILTINS)}
    exec(compile(source, "<taskhier decision tree>", "exec"), namespace)
    function: Callable[..., Any] = namespace["__build"](**bound)
    return function


def _leaf_counts(root: Node) -> dict[int, int]:
    """The number of leaves under every node, keyed by the node's id."""
    counts: dict[int, int] = {}
    for node in reversed(list(walk(root))):
        if isinstance(node, Branch):
            counts[id(node)] = counts[id(node.if_true)] + counts[id(node.if_false)]
        else:
            counts[id(node)] = 1
    return counts
