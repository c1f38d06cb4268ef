"""SVG of a static hierarchy without Graphviz: modules in layers by depth, ⊕ / ⊗ actions as
diamonds, primitive leaves counted in their module's box, perception modules dashed."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

from taskhier.core.actions import Concurrent, Invoke, Primitive, Sequential
from taskhier.core.hierarchy import Hierarchy

BOX_W, BOX_H, GAP_X, GAP_Y, DIAMOND = 132, 38, 16, 46, 15


@dataclass
class _Node:
    """A drawn node: a module box or an action diamond."""

    key: str
    label: str
    kind: str  # "module", "perception" or "action"
    detail: str = ""
    parents: list[str] = field(default_factory=list)
    depth: int = 0
    x: float = 0.0


def _nodes(hierarchy: Hierarchy) -> dict[str, _Node]:
    nodes: dict[str, _Node] = {}
    for name, module in hierarchy.modules.items():
        motors = sum(
            isinstance(p, Primitive)
            for a in module.actions
            for p in (a.parts if isinstance(a, Concurrent) else (a,))
        )
        kind = "perception" if module.is_perception else "module"
        nodes[name] = _Node(name, name, kind, f"{motors} primitives" if motors else "")
    for name, module in hierarchy.modules.items():
        for index, action in enumerate(module.actions):
            if isinstance(action, Invoke):
                nodes[hierarchy.resolve(action).name].parents.append(name)
            elif isinstance(action, Sequential | Concurrent):
                key = f"{name}#{index}"
                symbol = "⊕" if isinstance(action, Sequential) else "⊗"
                nodes[key] = _Node(key, symbol, "action", action.name, [name])
                for part in action.parts:
                    if isinstance(part, Invoke):
                        nodes[hierarchy.resolve(part).name].parents.append(key)
        for source in module.perception_inputs():
            nodes[source.name].parents.append(name)
    return nodes


def _layout(nodes: dict[str, _Node], root: str) -> dict[int, list[_Node]]:
    """Depth = the longest path from the root; within a layer, ordered by the mean x of the
    parents (one downward sweep), then spaced evenly."""
    for _ in range(len(nodes)):
        changed = False
        for node in nodes.values():
            depth = max((nodes[p].depth + 1 for p in node.parents), default=0)
            if node.key != root and depth != node.depth:
                node.depth, changed = depth, True
        if not changed:
            break
    layers: dict[int, list[_Node]] = defaultdict(list)
    for node in sorted(nodes.values(), key=lambda n: n.key):
        layers[node.depth].append(node)
    for depth in sorted(layers):
        row = layers[depth]
        row.sort(key=lambda n: sum(nodes[p].x for p in n.parents) / max(1, len(n.parents)))
        for i, node in enumerate(row):
            node.x = i * (BOX_W + GAP_X) + BOX_W / 2
    return layers


def hierarchy_to_svg(hierarchy: Hierarchy) -> str:
    """An SVG drawing of the task-graph, top (root) to bottom (the deepest modules)."""
    nodes = _nodes(hierarchy)
    layers = _layout(nodes, hierarchy.root.name)
    width = max(len(r) for r in layers.values()) * (BOX_W + GAP_X) + GAP_X
    height = (max(layers) + 1) * (BOX_H + GAP_Y) + GAP_Y
    offset = {d: (width - len(r) * (BOX_W + GAP_X)) / 2 for d, r in layers.items()}

    def centre(node: _Node) -> tuple[float, float]:
        return offset[node.depth] + node.x + GAP_X / 2, GAP_Y + node.depth * (BOX_H + GAP_Y)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        'font-family="Helvetica, Arial, sans-serif" font-size="11">',
        f"<title>{escape(hierarchy.root.name)}</title>",
    ]
    for node in nodes.values():
        x, y = centre(node)
        for parent in node.parents:
            px, py = centre(nodes[parent])
            dashed = ' stroke-dasharray="4 3"' if node.kind == "perception" else ""
            top, bottom = py + BOX_H / 2, y - BOX_H / 2
            out.append(
                f'<line x1="{px:.1f}" y1="{top:.1f}" x2="{x:.1f}" y2="{bottom:.1f}" '
                f'stroke="#555"{dashed}/>'
            )
    for node in nodes.values():
        x, y = centre(node)
        if node.kind == "action":
            d = DIAMOND
            points = f"{x},{y - d} {x + d},{y} {x},{y + d} {x - d},{y}"
            out.append(
                f'<polygon points="{points}" fill="#fde9c9" stroke="#a86b00">'
                f"<title>{escape(node.detail)}</title></polygon>"
            )
            out.append(f'<text x="{x}" y="{y + 4}" text-anchor="middle">{node.label}</text>')
            continue
        dashed = ' stroke-dasharray="4 3"' if node.kind == "perception" else ""
        out.append(
            f'<rect x="{x - BOX_W / 2:.1f}" y="{y - BOX_H / 2:.1f}" width="{BOX_W}" '
            f'height="{BOX_H}" rx="4" fill="#eef3fb" stroke="#2b4c7e"{dashed}/>'
        )
        line = y + (-2 if node.detail else 4)
        out.append(f'<text x="{x}" y="{line}" text-anchor="middle">{escape(node.label)}</text>')
        if node.detail:
            out.append(
                f'<text x="{x}" y="{y + 12}" text-anchor="middle" font-size="9" fill="#555">'
                f"{escape(node.detail)}</text>"
            )
    out.append("</svg>")
    return "\n".join(out) + "\n"
