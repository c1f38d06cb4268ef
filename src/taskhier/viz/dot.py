"""Graphviz DOT of a static hierarchy: modules, ⊕ / ⊗ actions, and output→input links."""

from __future__ import annotations

from taskhier.core.actions import (
    Action,
    Concurrent,
    Invoke,
    Null,
    Primitive,
    Sequential,
    param_text,
)
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module


def _quote(text: str) -> str:
    return '"' + text.replace('"', '\\"') + '"'


def hierarchy_to_dot(hierarchy: Hierarchy, title: str | None = None) -> str:
    """DOT text: boxes are modules, diamonds mark ⊕ (sequential) and ⊗ (concurrent) actions,
    solid edges invoke children (labelled with goals), dashed edges carry blocks upward."""
    lines = [
        f"digraph {_quote(title or hierarchy.root.name)} {{",
        "  rankdir=TB;",
        '  node [fontname="Helvetica", fontsize=11];',
        '  edge [fontname="Helvetica", fontsize=9];',
    ]
    for name in sorted(hierarchy.modules):
        module = hierarchy.modules[name]
        lines.append(f"  {_quote(name)} [shape=box, label={_quote(_module_label(module))}];")
    for name in sorted(hierarchy.modules):
        module = hierarchy.modules[name]
        for index, action in enumerate(module.actions):
            lines.extend(_action_edges(hierarchy, module, action, index))
        for inp in module.inputs:
            source = inp if isinstance(inp, str) else inp.name
            if source in hierarchy.children(module):
                child = hierarchy.children(module)[source].name
                lines.append(
                    f"  {_quote(child)} -> {_quote(name)} "
                    '[style=dashed, color=gray40, label="block", constraint=false];'
                )
    if hierarchy.sensors:
        lines.append(
            "  sensors [shape=note, label="
            + _quote("sensors\\n" + ", ".join(sorted(hierarchy.sensors)))
            + "];"
        )
        for name in sorted(hierarchy.modules):
            read = [i for i in hierarchy.modules[name].inputs if i in hierarchy.sensors]
            if read:
                lines.append(
                    f"  sensors -> {_quote(name)} [style=dotted, color=gray40, "
                    f"label={_quote(', '.join(map(str, read)))}];"
                )
    lines.append("}")
    return "\n".join(lines) + "\n"


def _module_label(module: Module) -> str:
    leaves = [a.name for a in module.actions if isinstance(a, Primitive | Null)]
    label = module.name
    if module.is_perception:
        label += "\\n(perception)"
    if leaves:
        label += "\\n" + " | ".join(leaves)
    return label


def _action_edges(hierarchy: Hierarchy, module: Module, action: Action, index: int) -> list[str]:
    owner = _quote(module.name)
    if isinstance(action, Invoke):
        child = hierarchy.resolve(action).name
        return [f"  {owner} -> {_quote(child)} [label={_quote(_goal_label(action))}];"]
    if isinstance(action, Sequential | Concurrent):
        node = _quote(f"{module.name}#{index}")
        symbol = "⊕" if isinstance(action, Sequential) else "⊗ " + action.scheme.value
        out = [
            f"  {node} [shape=diamond, label={_quote(symbol)}, tooltip={_quote(action.name)}];",
            f"  {owner} -> {node};",
        ]
        for number, part in enumerate(action.parts):
            if isinstance(part, Invoke):
                child = _quote(hierarchy.resolve(part).name)
                out.append(f"  {node} -> {child} [label={_quote(_goal_label(part))}];")
            elif isinstance(part, Primitive):
                leaf = _quote(f"{module.name}#{index}.{number}")
                out.append(f"  {leaf} [shape=plaintext, fontsize=9, label={_quote(part.name)}];")
                out.append(f"  {node} -> {leaf} [arrowhead=none, color=gray60];")
        return out
    return []


def _goal_label(invoke: Invoke) -> str:
    goal = invoke.goal
    bits = []
    if invoke.instance != invoke.module_name:
        bits.append(invoke.instance)
    if goal is not None:
        when = getattr(goal.when, "__name__", "pred") if callable(goal.when) else repr(goal.when)
        bits.append(when if goal.action is None else f"{when}, {goal.action.name}")
    bits += [f"{k}={param_text(v)}" for k, v in invoke.params.items()]
    return "; ".join(bits)
