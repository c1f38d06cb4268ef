"""How long a viewer page takes to open: ``python -m tests.viewer.open_time PAGE.html [N]``
prints the median over N (default 5) fresh tabs of headless chromium, from navigation to the
last frame drawn (the figure docs/viewer.md states)."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

from tests.viewer.conftest import CHROMIUM


def open_times(page: Path, runs: int = 5) -> list[float]:
    """Seconds to open `page` and draw its last frame, once per fresh tab."""
    from playwright.sync_api import sync_playwright

    times = []
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), headless=True)
        for _ in range(runs):
            tab = browser.new_page(viewport={"width": 1280, "height": 720})
            started = time.perf_counter()
            tab.goto(page.resolve().as_uri())
            tab.wait_for_function("window.taskhierViewer && window.taskhierViewer.frames() > 0")
            tab.evaluate("window.taskhierViewer.setTick(window.taskhierViewer.frames() - 1)")
            times.append(time.perf_counter() - started)
            tab.close()
        browser.close()
    return times


if __name__ == "__main__":
    measured = open_times(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 5)
    shown = ", ".join(f"{t:.2f}" for t in measured)
    print(f"median {statistics.median(measured):.2f} s over {len(measured)} ({shown})")
