"""The four-room and taxi replays in a real browser: what is drawn at each step is the
record's, the scrubber and keys move through the steps, the tree panel shows the step's
tree, the heat map shows the checkpoint's values; screenshots go to docs/images/."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskhier.domains.episode_play import Learned
from taskhier.viewer.grid import episode_data, episode_page
from tests.viewer.conftest import IMAGES, Tab
from tests.viewer.test_grid import fourroom_record, taxi_record


def opened(tab: Tab, tmp_path: Path, record: Path, checkpoint: Path | None = None) -> Any:
    page = tmp_path / f"{record.stem}.html"
    page.write_text(episode_page(record, None, checkpoint), encoding="utf-8")
    return tab.open(page)


def tree_lines(page: Any) -> list[str]:
    return page.eval_on_selector_all("#th-tree li", "items => items.map(i => i.title)")


def test_fourroom_positions_scrubber_keys_and_trees(tab: Tab, tmp_path: Path) -> None:
    record = tmp_path / "house.jsonl"
    steps = fourroom_record(record, (8, 0), teleports={4: (6, 2)})
    page = opened(tab, tmp_path, record)
    assert tab.viewer("frames()") == len(steps)
    for row, step in enumerate(steps):
        tab.viewer(f"setTick({row})")
        drawn = tab.viewer("state()")
        assert tuple(drawn["agent"]) == step.cell, row
        assert drawn["action"] == step.action
        shown = tree_lines(page)
        assert shown == ([n.path for n in step.tree.nodes] if step.tree else []), row
    assert tuple(tab.viewer("state()")["agent"]) == (2, 10), "drawn above the exit, outside"
    page.fill("#th-scrubber", "3")
    assert tab.viewer("tick()") == 3 and tuple(tab.viewer("state()")["agent"]) == steps[3].cell
    page.keyboard.press("ArrowRight")
    assert tab.viewer("tick()") == 4
    assert tuple(tab.viewer("state()")["agent"]) == steps[4].cell
    assert steps[4].cell == (6, 2), "the teleport after step 4 is drawn as a jump"
    page.keyboard.press("Home")
    assert tab.viewer("tick()") == 0 and tab.viewer("selected()") == "robot"
    assert "step 0/" in page.text_content("#th-status")
    active = page.eval_on_selector_all("#th-graph li.th-active", "ns => ns.map(n => n.textContent)")
    assert active == ["House", "X", "Y"]
    assert tab.errors == []


def test_fourroom_learned_values_screenshot(tab: Tab, tmp_path: Path) -> None:
    checkpoint = tmp_path / "house.json"
    learned = Learned.train("fourroom", "concurrent-all", 20000, 0, checkpoint)
    record = tmp_path / "house.jsonl"
    from taskhier.domains.episode_play import header
    from taskhier.domains.episode_record import write_episode

    steps = learned.play(seed=0, start=(8, 1))
    write_episode(record, header("fourroom", "concurrent-all", learned.describe(), {}), steps)
    page = opened(tab, tmp_path, record, checkpoint)
    tab.viewer("setTick(3)")
    drawn = tab.viewer("state()")
    assert drawn["heat"] and tuple(drawn["agent"]) == steps[3].cell
    assert drawn["value"] == round(learned.value({"x": steps[3].x, "y": steps[3].y}), 1)
    IMAGES.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMAGES / "viewer-fourroom.png"))
    assert tab.errors == []


def test_taxi_passenger_destination_heat_map_and_toggle(tab: Tab, tmp_path: Path) -> None:
    checkpoint = tmp_path / "taxi.json"
    learned = Learned.train("taxi", "dry", 20000, 0, checkpoint)
    record = tmp_path / "taxi.jsonl"
    steps = taxi_record(record, learned, seed=3)
    heat = episode_data(record, None, checkpoint)["heat"]
    page = opened(tab, tmp_path, record, checkpoint)
    landmarks = {0: (0, 0), 1: (4, 0), 2: (0, 4), 3: (3, 4)}  # (x = col, y = row) of R G Y B
    for row, step in enumerate(steps):
        tab.viewer(f"setTick({row})")
        drawn = tab.viewer("state()")
        assert tuple(drawn["agent"]) == step.cell, row
        assert tuple(drawn["destination"]) == landmarks[step.destination]  # type: ignore[index]
        if step.passenger == 4:
            assert drawn["passenger"] == "in taxi"
        else:
            assert tuple(drawn["passenger"]) == landmarks[step.passenger]  # type: ignore[index]
        value = heat["maps"][heat["context"][row]][step.y][step.x]
        assert drawn["heat"] and abs(drawn["value"] - value) <= 0.05 + 1e-9
    pickup = next(row for row, s in enumerate(steps) if s.action == "pickup")
    page.fill("#th-scrubber", str(pickup))
    assert tab.viewer("tick()") == pickup
    actions = page.eval_on_selector_all(
        "#th-tree .th-action", "items => items.map(i => i.textContent)"
    )
    assert "pickup" in actions
    page.keyboard.press("ArrowLeft")
    assert tab.viewer("tick()") == pickup - 1
    IMAGES.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMAGES / "viewer-taxi.png"))
    page.click("#th-heat-toggle")
    assert tab.viewer("state()")["heat"] is False
    assert tab.errors == []
