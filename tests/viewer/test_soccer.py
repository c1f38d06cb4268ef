"""The soccer replay page in a real browser: what is drawn at a tick is what the record
holds, the controls move the tick, a robot's tree shows on a click, and nothing is fetched."""

from __future__ import annotations

import math
import re
from pathlib import Path

from taskhier.domains.soccer.record import read_record
from taskhier.viewer.soccer import match_page
from tests.viewer.conftest import IMAGES, Tab
from tests.viewer.test_page import REMOTE


def _page(tmp_path: Path, match: tuple[Path, Path], trace: bool = True) -> Path:
    record, trees = match
    out = tmp_path / "match.html"
    out.write_text(match_page(record, trees if trace else None), encoding="utf-8")
    return out


def test_the_page_is_self_contained(tmp_path: Path, tiny_match: tuple[Path, Path]) -> None:
    text = _page(tmp_path, tiny_match).read_text(encoding="utf-8")
    assert not REMOTE.search(text), "no src= or href= to a server"
    assert not re.search(r"<link\b|@import|url\(", text), "no stylesheet or font fetched"


def test_what_is_drawn_at_a_tick_is_what_the_record_holds(
    tab: Tab, tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    states = read_record(tiny_match[0]).states()
    page = tab.open(_page(tmp_path, tiny_match))
    assert tab.viewer("frames()") == len(states)
    for tick in (0, len(states) // 2, len(states) - 1):
        tab.viewer(f"setTick({tick})")
        drawn = tab.viewer("state()")["drawn"]
        row = states[tick]
        assert math.isclose(drawn["ball"]["x"], row.ball.x, abs_tol=1e-3)
        assert math.isclose(drawn["ball"]["y"], row.ball.y, abs_tol=1e-3)
        for name, pose in row.robots.items():
            shown = drawn["robots"][name]
            assert math.isclose(shown["x"], pose.x, abs_tol=1e-3), (tick, name)
            assert math.isclose(shown["y"], pose.y, abs_tol=1e-3), (tick, name)
            turn = (shown["theta"] - pose.theta + math.pi) % (2 * math.pi) - math.pi
            assert abs(turn) < 2e-3, (tick, name)
            expected = {"up": "", "getting_up": "getting up"}.get(pose.status, pose.status)
            assert shown["mark"] == expected
            assert shown["belief"] == (name in row.beliefs), "beliefs drawn for who has them"
    game = states[-1].game
    assert game is not None
    status = page.text_content("#th-status")
    assert game.state in status and f"{game.score['A']} : {game.score['B']}" in status
    assert tab.errors == []


def test_the_scrubber_keys_and_the_belief_toggle(
    tab: Tab, tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    page = tab.open(_page(tmp_path, tiny_match))
    page.fill("#th-scrubber", "20")
    assert tab.viewer("tick()") == 20
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("Shift+ArrowRight")
    assert tab.viewer("tick()") == 29
    page.keyboard.press("Home")
    assert tab.viewer("tick()") == 0
    page.keyboard.press("End")
    last = tab.viewer("tick()")
    assert last == tab.viewer("frames()") - 1
    believers = [n for n, r in tab.viewer("state()")["drawn"]["robots"].items() if r["belief"]]
    assert believers == ["A1", "A2", "A3"]
    page.click("#th-beliefs")
    drawn = tab.viewer("state()")["drawn"]["robots"]
    assert not any(r["belief"] for r in drawn.values()), "the toggle hides the beliefs"
    assert tab.errors == []


def test_clicking_a_robot_shows_its_tree_and_the_active_path(
    tab: Tab, tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    page = tab.open(_page(tmp_path, tiny_match))
    tick = tab.viewer("frames()") - 5
    tab.viewer(f"setTick({tick})")
    page.click('[data-robot="A2"]')
    assert tab.viewer("selected()") == "A2"
    tree = tab.viewer("shownTree()")
    assert tree[0]["path"] == "GameController" and tree[1]["path"] == "GameController/Player2"
    shown = page.eval_on_selector_all("#th-tree li", "ns => ns.map(n => n.dataset.path)")
    assert shown == [n["path"] for n in tree]
    active = page.eval_on_selector_all(
        "#th-graph li.th-active", "ns => ns.map(n => n.dataset.path)"
    )
    modules = {n["path"] for n in tree if n["module"] != "primitive"}
    assert set(active) == modules, "the graph highlights the tree's instances, no others"
    IMAGES.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMAGES / "replay.png"))
    page.click('[data-robot="B2"]')
    assert tab.viewer("shownTree()") is None, "the simple team keeps no tree"
    assert "no tree at this tick" in page.text_content("#th-tree-box")
    assert tab.errors == []


def test_playing_moves_the_tick_at_the_chosen_speed(
    tab: Tab, tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    page = tab.open(_page(tmp_path, tiny_match, trace=False))
    page.select_option("#th-speed", "8")
    page.click("#th-play")
    page.wait_for_function("window.taskhierViewer.tick() >= 20")
    assert tab.viewer("speed()") == 8
    page.keyboard.press(" ")
    assert not tab.viewer("playing()")
    assert tab.errors == []
