"""A decision tree for people: one IF … THEN rule per leaf, and a Graphviz DOT picture."""

from __future__ import annotations

import ast

from taskhier.policies.expr import Expression
from taskhier.policies.nodes import Branch, Leaf, Node, action_label


def rules(root: Node) -> list[str]:
    """One rule per leaf, in text order: the conditions on its path joined by AND (a false
    condition written as its negation), then the leaf's action and state."""
    found: list[str] = []
    pending: list[tuple[Node, tuple[Expression, ...]]] = [(root, ())]
    while pending:
        node, path = pending.pop()
        if isinstance(node, Branch):
            pending.append((node.if_false, (*path, node.condition.negated())))
            pending.append((node.if_true, (*path, node.condition)))
            continue
        outcome = _leaf_text(node)
        if path:
            found.append(f"IF {' AND '.join(map(_rule_part, path))} THEN {outcome}")
        else:
            found.append(f"ALWAYS {outcome}")
    return found


def to_dot(root: Node, name: str = "decision_tree") -> str:
    """DOT source: conditions in boxes with yes/no edges, leaves as ellipses showing the
    action and, under it, the state name."""
    lines = [
        f"digraph {_quote(name)} {{",
        '  node [fontname="Helvetica", fontsize=11];',
        '  edge [fontname="Helvetica", fontsize=9];',
    ]
    count = 1
    pending: list[tuple[Node, str]] = [(root, "n0")]
    while pending:
        node, here = pending.pop()
        if isinstance(node, Leaf):
            label = action_label(node.action)
            if node.state is not None:
                label += f"\n[{node.state}]"
            lines.append(f"  {here} [shape=ellipse, label={_quote(label)}];")
            continue
        yes, no = f"n{count}", f"n{count + 1}"
        count += 2
        lines.append(f"  {here} [shape=box, label={_quote(node.condition.text)}];")
        lines.append(f'  {here} -> {yes} [label="yes"];')
        lines.append(f'  {here} -> {no} [label="no", style=dashed];')
        pending.append((node.if_false, no))
        pending.append((node.if_true, yes))
    lines.append("}")
    return "\n".join(lines) + "\n"


def _leaf_text(leaf: Leaf) -> str:
    label = action_label(leaf.action)
    return label if leaf.state is None else f"{label} [{leaf.state}]"


def _rule_part(condition: Expression) -> str:
    return f"({condition.text})" if isinstance(condition.node, ast.BoolOp) else condition.text


def _quote(text: str) -> str:
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'
