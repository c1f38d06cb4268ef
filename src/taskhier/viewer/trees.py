"""Execution trees and task graphs as a viewer page carries them, small enough to inline.

A trace keeps whole module states (head angles, filter samples); the page shows a tree's
shape, actions, statuses and blocks only, and most ticks repeat an earlier tick's tree, so
`TreeTable` keeps each distinct tree once and a page refers to it by number. `task_graph`
is the static hierarchy unrolled into instance paths, the same paths the trees use, so the
player can highlight the active path in it.
"""

from __future__ import annotations

import json
from typing import Any

from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.execution.trace import TickRecord

#: A block is shown cut to this many characters.
BLOCK_TEXT = 80
#: The unrolled task graph stops at this depth (a guard against a very deep hierarchy).
GRAPH_DEPTH = 24


def _short(value: Any) -> str | None:
    """A block as short text (None stays None)."""
    if value is None:
        return None
    text = value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))
    return text if len(text) <= BLOCK_TEXT else text[: BLOCK_TEXT - 1] + "…"


class TreeTable:
    """Distinct execution trees, each a list of nodes ``{path, module, action, status,
    block}`` in pre-order (the player's ``tree(i, key)`` shape); `add` returns a tree's
    number in `trees`."""

    def __init__(self) -> None:
        self.trees: list[list[dict[str, Any]]] = []
        self._index: dict[str, int] = {}

    def add(self, record: TickRecord) -> int:
        """The number of `record`'s tree in `trees` (added if not seen before)."""
        nodes = [
            {
                "path": node.path,
                "module": node.module,
                "action": node.action,
                "status": node.status,
                "block": _short(node.block),
            }
            for node in record.nodes
        ]
        key = json.dumps(nodes, separators=(",", ":"))
        found = self._index.get(key)
        if found is None:
            found = self._index[key] = len(self.trees)
            self.trees.append(nodes)
        return found


def task_graph(hierarchy: Hierarchy) -> list[dict[str, str]]:
    """The hierarchy unrolled from its root into instance paths, pre-order: one
    ``{path, module}`` per instance a tree can hold (perception modules, which run
    outside the tree, and primitives left out)."""
    out: list[dict[str, str]] = []

    def visit(module: Module, path: str, depth: int) -> None:
        out.append({"path": path, "module": module.name})
        if depth >= GRAPH_DEPTH:
            return
        for instance, child in hierarchy.children(module).items():
            if not child.is_perception:
                visit(child, f"{path}/{instance}", depth + 1)

    visit(hierarchy.root, hierarchy.root.name, 0)
    return out
