"""The soccer replay page in a real browser: what is drawn at a tick is what the record
holds, the controls move the tick, a robot's tree shows on a click, and nothing is fetched."""

from __future__ import annotations

import json
import math
import os
import re
import time
from pathlib import Path

from taskhier.domains.soccer.record import read_record
from taskhier.viewer.soccer import match_page
from tests.viewer.conftest import IMAGES, Tab
from tests.viewer.test_page import REMOTE

#: The machine is shared: the 2 s a page may take to open is stretched by the load per core.
LOAD_SLACK = max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))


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


def _full_length_record(path: Path, seconds: float = 1300.0, rate: float = 10.0) -> Path:
    """A record as long as a whole 2 x 600 s match at `rate` (READY, SET and half-time
    included), robots wandering, three of them believing: written directly, not played."""
    names = [f"{team}{p}" for team in "AB" for p in (1, 2, 3)]
    header = {
        "format": "taskhier-match-record",
        "version": 2,
        "tick": 0.01,
        "rate": rate,
        "teams": {"A": "runswift2010", "B": "simple"},
        "rules": {"halves": 2, "half_seconds": 600.0},
        "robots": [
            {"name": n, "team": n[0], "team_number": 1 + (n[0] == "B"), "player": int(n[1])}
            for n in names
        ],
        "fields": {},
    }
    lines = [json.dumps(header)]
    for k in range(round(seconds * rate)):
        t = round(k / rate, 2)
        robots = {
            n: {
                "x": round(2.5 * math.sin(t / 7 + i), 3),
                "y": round(1.5 * math.cos(t / 5 + i), 3),
                "theta": round((t + i) % 6.283 - 3.1415, 3),
                "status": "up" if (k + i) % 300 > 20 else "fallen",
            }
            for i, n in enumerate(names)
        }
        beliefs = {
            n: {
                "x": robots[n]["x"] + 0.05,
                "y": robots[n]["y"],
                "theta": robots[n]["theta"],
                "localiser": "localised",
                "ball": [round(math.sin(t / 3), 3), 0.1],
            }
            for n in names[:3]
        }
        game = {
            "state": "PLAYING",
            "half": 1 + (t > 650),
            "secs_remaining": round(600 - t % 650, 2),
            "score": {"A": int(t // 300), "B": 0},
            "attack": {"A": 1, "B": -1},
        }
        ball = {"x": round(math.sin(t / 3), 3), "y": 0.1, "vx": 0.0, "vy": 0.0}
        row = {"kind": "state", "t": t, "ball": ball, "robots": robots, "game": game}
        lines.append(json.dumps({**row, "beliefs": beliefs}))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_whole_match_at_10_hz_makes_a_small_page_that_opens_quickly(
    tab: Tab, tmp_path: Path
) -> None:
    record = _full_length_record(tmp_path / "full.jsonl")
    out = tmp_path / "full.html"
    out.write_text(match_page(record), encoding="utf-8")
    size = out.stat().st_size
    assert size < 4_500_000, f"{size / 1e6:.1f} MB for 13 000 frames"
    started = time.perf_counter()
    tab.open(out)
    tab.page.wait_for_function("window.taskhierViewer.frames() === 13000")
    opened = time.perf_counter() - started
    assert opened < 2.0 * LOAD_SLACK, f"opened in {opened:.2f} s"
    tab.viewer("setTick(12999)")
    assert tab.viewer("state()")["drawn"]["robots"]["A1"]["belief"] is True
    assert tab.errors == []
