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
from taskhier.execution.trace import TickRecord, jsonable

#: A block is shown cut to this many characters, its numbers to this many decimals.
BLOCK_TEXT = 80
DECIMALS = 1
#: The unrolled task graph stops at this depth (a guard against a very deep hierarchy).
GRAPH_DEPTH = 24


def _rounded(value: Any) -> Any:
    if isinstance(value, float):
        return round(value, DECIMALS)
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return value


def _short(value: Any) -> str | None:
    """A block as short text (None stays None), its numbers rounded."""
    if value is None:
        return None
    if isinstance(value, str):
        text = value
    else:
        text = json.dumps(_rounded(jsonable(value)), separators=(",", ":"), default=str)
    return text if len(text) <= BLOCK_TEXT else text[: BLOCK_TEXT - 1] + "…"


class TreeTable:
    """Distinct execution trees made of distinct nodes, as a page carries them: `nodes`
    holds each distinct node once as ``[path, module, action, status, block]`` and `trees`
    each distinct tree once as the list of its nodes' numbers, in pre-order. `add` returns
    a tree's number; ``Player.tree(table, number)`` in player.js turns it back into the
    ``{path, module, action, status, block}`` nodes the player shows. `data` is the
    JSON-able ``{"nodes": ..., "trees": ...}``."""

    def __init__(self) -> None:
        self.nodes: list[list[Any]] = []
        self.trees: list[list[int]] = []
        self._nodes: dict[tuple[Any, ...], int] = {}
        self._trees: dict[tuple[int, ...], int] = {}

    def add(self, record: TickRecord) -> int:
        """The number of `record`'s tree in `trees` (added if not seen before)."""
        ids = []
        for node in record.nodes:
            key = (node.path, node.module, node.action, node.status, _short(node.block))
            found = self._nodes.get(key)
            if found is None:
                found = self._nodes[key] = len(self.nodes)
                self.nodes.append(list(key))
            ids.append(found)
        shape = tuple(ids)
        number = self._trees.get(shape)
        if number is None:
            number = self._trees[shape] = len(self.trees)
            self.trees.append(ids)
        return number

    def data(self) -> dict[str, Any]:
        """The table as a page carries it."""
        return {"nodes": self.nodes, "trees": self.trees}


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
