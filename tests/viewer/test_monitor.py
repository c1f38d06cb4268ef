"""The live monitor: its server (real HTTP on loopback), a user's Engine watched through the
listener API (unchanged results), and a browser that sees the ticks as they come."""

from __future__ import annotations

import json
import re
import urllib.error
import urllib.request
from typing import Any

import pytest

from taskhier import Engine, Hierarchy, Invoke, Module, Primitive
from taskhier.viewer import monitor
from tests.cli.helpers import INTERRUPTED, interrupt
from tests.viewer.conftest import IMAGES, Tab
from tests.viewer.test_page import REMOTE


def _engine() -> Engine:
    leg = Module("Leg", inputs=("t",), actions=(Primitive("knee", lambda t: 0.5 * t),))
    walk = Module("Walk", actions=(Invoke(leg),))
    root = Module("Robot", actions=(Invoke(walk),))
    return Engine(Hierarchy(root, sensors=["t"]))


def _events(url: str, count: int, last: int | None = None) -> list[tuple[int, Any]]:
    """The first `count` messages of the stream at `url` (after id `last`)."""
    headers = {} if last is None else {"Last-Event-ID": str(last)}
    request = urllib.request.Request(url + "events", headers=headers)
    got: list[tuple[int, Any]] = []
    with urllib.request.urlopen(request, timeout=10) as stream:
        ident = -1
        for raw in stream:
            line = raw.decode().rstrip("\n")
            if line.startswith("id: "):
                ident = int(line[4:])
            elif line.startswith("data: "):
                got.append((ident, json.loads(line[6:])))
                if len(got) == count:
                    return got
    return got


def test_the_hub_serves_the_page_and_streams_every_message_then_resumes() -> None:
    with monitor.Hub() as hub:
        assert hub.url.startswith("http://127.0.0.1:")
        hub.set_page("<!DOCTYPE html><p>hello</p>")
        for n in range(3):
            hub.publish({"kind": "n", "n": n})
        with urllib.request.urlopen(hub.url, timeout=10) as answer:
            assert answer.read().decode() == "<!DOCTYPE html><p>hello</p>"
        assert _events(hub.url, 3) == [(n, {"kind": "n", "n": n}) for n in range(3)]
        assert _events(hub.url, 1, last=1) == [(2, {"kind": "n", "n": 2})]
        with pytest.raises(urllib.error.HTTPError, match="404"):
            urllib.request.urlopen(hub.url + "other", timeout=10)


def test_a_watched_engine_commands_what_it_would_unwatched() -> None:
    plain, watched = _engine(), _engine()
    live = monitor.watch(watched, every=2)
    try:
        for t in range(1, 7):
            assert plain.tick({"t": t}) == watched.tick({"t": t})
        assert live.hub.published == 3, "every second tick"
        ((_, message),) = _events(live.url, 1)
        assert message["kind"] == "tick"
        assert message["frame"]["tick"] == 2 and message["frame"]["command"] == {"knee": 1.0}
        paths = [node[0] for node in message["table"]["nodes"]]
        assert paths[:3] == ["Robot", "Robot/Walk", "Robot/Walk/Leg"]
    finally:
        live.close()
    assert not watched.tracing, "tracing back as it was"
    with pytest.raises(ValueError, match="every must be at least 1"):
        monitor.watch(plain, every=0)


def test_the_browser_shows_a_watched_engine_live(tab: Tab) -> None:
    engine = _engine()
    with monitor.watch(engine, title="three modules") as live:
        with urllib.request.urlopen(live.url, timeout=10) as answer:
            assert not REMOTE.search(answer.read().decode()), "the live page fetches nothing"
        page = tab.open_url(live.url)
        for t in range(1, 4):
            engine.tick({"t": t})
        page.wait_for_function("window.taskhierViewer.frames() === 3")
        for t in range(4, 6):
            engine.tick({"t": t})
        page.wait_for_function("window.taskhierViewer.frames() === 5")
        assert tab.viewer("tick()") == 4, "following the last tick"
        assert page.text_content("#th-engine h2").startswith("tick 5")
        assert tab.viewer("shownTree()")[2]["path"] == "Robot/Walk/Leg"
        active = page.eval_on_selector_all("#th-graph li.th-active", "ns => ns.length")
        assert active == 3
        IMAGES.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(IMAGES / "monitor-engine.png"))
    page.wait_for_function("window.taskhierViewer.ended()")
    assert tab.errors == []


def test_the_browser_shows_a_monitored_match_live(tab: Tab) -> None:
    seen: dict[str, Any] = {}

    def watch(output: str) -> bool:
        found = re.search(r"monitor: (http://\S+)", output)
        if found is None:
            return False
        page = tab.open_url(found.group(1))
        page.wait_for_function("window.taskhierViewer.frames() >= 5", timeout=30000)
        first = tab.viewer("frames()")
        page.wait_for_function(f"window.taskhierViewer.frames() >= {first + 5}", timeout=30000)
        seen["following"] = tab.viewer("tick()") >= first
        page.click('[data-robot="A3"]')
        page.wait_for_function("window.taskhierViewer.shownTree() !== null", timeout=10000)
        seen["tree"] = tab.viewer("shownTree()")[1]["path"]
        seen["beliefs"] = tab.viewer("state()")["robots"]["A3"]["belief"] is not None
        page.screenshot(path=str(IMAGES / "monitor.png"))
        return True

    IMAGES.mkdir(parents=True, exist_ok=True)
    args = ["monitor", "--half-seconds", "30", "--ready-seconds", "1", "--set-seconds", "0.5"]
    done, _ = interrupt(*args, "--port", "0", "--speed", "4", when=watch)
    assert done.returncode == INTERRUPTED
    assert seen == {"following": True, "tree": "GameController/Player3", "beliefs": True}
    assert tab.errors == []
