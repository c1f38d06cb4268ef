"""The SVG drawing of a task-graph, made without Graphviz."""

import xml.etree.ElementTree as ET

from taskhier.core.actions import Concurrent, Sequential
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.domains.soccer.runswift import build_hierarchy
from taskhier.viz.svg import hierarchy_to_svg

SVG = "{http://www.w3.org/2000/svg}"


def test_every_module_is_a_box_and_every_compound_action_a_diamond() -> None:
    hierarchy = build_hierarchy()
    root = ET.fromstring(hierarchy_to_svg(hierarchy))
    texts = {t.text for t in root.iter(f"{SVG}text")}
    assert set(hierarchy.modules) <= texts
    assert len(list(root.iter(f"{SVG}rect"))) == len(hierarchy.modules)
    compound = sum(
        isinstance(a, Sequential | Concurrent)
        for m in hierarchy.modules.values()
        for a in m.actions
    )
    assert len(list(root.iter(f"{SVG}polygon"))) == compound
    assert "⊕" in texts and "⊗" in texts


def test_children_are_drawn_below_their_parents() -> None:
    root = ET.fromstring(hierarchy_to_svg(build_house()))
    heights = {
        t.text: float(t.attrib["y"]) for t in root.iter(f"{SVG}text") if t.text in ("House", "X")
    }
    assert heights["House"] < heights["X"]
