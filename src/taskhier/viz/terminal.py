"""Execution trees in the terminal: each tick's active instances as an indented rich tree."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.text import Text
from rich.tree import Tree

from taskhier.execution.trace import NodeRecord, TickRecord

STATUS_STYLE = {
    "started": "bold green",
    "running": "green",
    "waiting": "yellow",
    "exited": "cyan",
    "interrupted": "bold red",
}


#: Containers longer than this are summarised ("{6 entries}") rather than printed whole.
SHORT_LIMIT = 6


def short(value: Any) -> str:
    """A value as a tree label shows it: floats to 3 significant digits, big containers
    summarised, so that a tree of joint-level modules stays readable."""
    if isinstance(value, float):
        return f"{value:.3g}"
    if isinstance(value, dict):
        if len(value) > SHORT_LIMIT:
            return f"{{{len(value)} entries}}"
        return "{" + ", ".join(f"{k!r}: {short(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple) and not hasattr(value, "_fields"):
        if len(value) > SHORT_LIMIT:
            return f"[{len(value)} items]"
        return "[" + ", ".join(short(v) for v in value) + "]"
    return repr(value)


def _label(node: NodeRecord) -> Text:
    text = Text()
    text.append(node.path.rpartition("/")[2], style="bold")
    if node.module != node.path.rpartition("/")[2]:
        text.append(f" ({node.module})", style="dim")
    text.append(f"  s={short(node.state)}")
    if node.block != node.state and node.block is not None:
        text.append(f" b={short(node.block)}", style="dim")
    if node.action is not None:
        text.append(f"  {node.action}", style="magenta")
    text.append(f"  [{node.status}]", style=STATUS_STYLE.get(node.status, ""))
    return text


def tick_tree(record: TickRecord) -> Tree:
    """A rich Tree of one tick: paths nest, ⊗ actions branch, interruptions in red."""
    header = Text(f"tick {record.tick}  t={record.time:.2f}s  command {short(record.command)}")
    tree = Tree(header, guide_style="dim")
    branches: dict[str, Tree] = {}
    for node in record.nodes:
        parent = node.parent_path
        holder = branches.get(parent, tree) if parent is not None else tree
        branch = holder.add(_label(node))
        branches.setdefault(node.path, branch)
    return tree


def print_tick(record: TickRecord, console: Console | None = None) -> None:
    """Print one tick's execution tree."""
    (console or Console()).print(tick_tree(record))
