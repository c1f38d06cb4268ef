"""The player shell in a real browser: scrubber, keys, play and the tree panel."""

from __future__ import annotations

from pathlib import Path

from taskhier.viewer.page import write_page
from tests.viewer.conftest import Tab

#: A minimal domain: frame i is drawn as its number; entity "x" has a two-node tree.
DOMAIN = """
const d = Player.data();
const p = Player.create({
  title: "numbers", frames: d.n, time: (i) => i * 0.1,
  render(i, stage) { stage.textContent = "frame " + i; },
  state: (i) => ({ drawn: Number(p.stage.textContent.split(" ")[1]), i }),
  tree: (i, key) => [{path: "R", module: "R", action: "go", status: "running", block: null},
                     {path: "R/C", module: "C", action: String(i), status: "running", block: "b"}],
  graph: (key) => [{path: "R", module: "R"}, {path: "R/C", module: "C"},
                   {path: "R/D", module: "D"}],
});
"""


def test_scrubber_keys_and_tree(tab: Tab, tmp_path: Path) -> None:
    page = tab.open(write_page(tmp_path / "p.html", "numbers", [DOMAIN], {"n": 50}))
    assert tab.viewer("tick()") == 0
    page.keyboard.press("ArrowRight")
    page.keyboard.press("Shift+ArrowRight")
    assert tab.viewer("tick()") == 11
    assert tab.viewer("state()")["drawn"] == 11
    page.keyboard.press("End")
    assert tab.viewer("tick()") == 49
    page.fill("#th-scrubber", "7")
    assert tab.viewer("tick()") == 7
    assert page.text_content("#th-tick").startswith("8/50")
    tab.viewer("select('x')")
    assert page.text_content("#th-tree li:nth-child(2)") == "C 7 running b"
    active = page.eval_on_selector_all("#th-graph li.th-active", "ns => ns.map(n => n.textContent)")
    assert active == ["R", "C"]
    page.keyboard.press(" ")
    page.wait_for_function("window.taskhierViewer.tick() > 8")
    assert tab.viewer("playing()")
    assert tab.errors == []
