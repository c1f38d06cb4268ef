"""Execution trees in the terminal: each tick's active instances as an indented rich tree."""

from __future__ import annotations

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


def _label(node: NodeRecord) -> Text:
    text = Text()
    text.append(node.path.rpartition("/")[2], style="bold")
    if node.module != node.path.rpartition("/")[2]:
        text.append(f" ({node.module})", style="dim")
    text.append(f"  s={node.state!r}")
    if node.block != node.state:
        text.append(f" b={node.block!r}", style="dim")
    if node.action is not None:
        text.append(f"  {node.action}", style="magenta")
    text.append(f"  [{node.status}]", style=STATUS_STYLE.get(node.status, ""))
    return text


def tick_tree(record: TickRecord) -> Tree:
    """A rich Tree of one tick: paths nest, ⊗ actions branch, interruptions in red."""
    header = Text(f"tick {record.tick}  t={record.time:.2f}s  command {record.command}")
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
