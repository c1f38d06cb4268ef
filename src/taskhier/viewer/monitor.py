"""The viewer live: a page and a stream of its frames served on localhost (stdlib only).

`Hub` serves one page at ``/`` and Server-Sent Events at ``/events``: every message
published so far, then each new one as it comes (a browser that reconnects resumes after
the last one it had). Two feeds publish to it:

* `MatchFeed` is where a match record goes (the ``record`` of `match.play_match` or of
  `runtime.play_match_processes`): it reads the lines the runner writes and streams them as
  the soccer page's frames. It only reads: a lockstep match with a monitor attached is the
  same match. ``speed`` paces the stream (and so the match) to wall time.
* `watch(engine)` monitors any `Engine` in a user's program through its listener API:
  each tick's execution tree and command are streamed to a page with the task graph::

      from taskhier.viewer import monitor
      live = monitor.watch(engine, port=8000)   # open live.url in a browser
      ...                                        # tick the engine as usual
      live.close()
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import TYPE_CHECKING, Any

from taskhier.viewer.page import asset, page
from taskhier.viewer.trees import TreeTable, task_graph

if TYPE_CHECKING:
    from taskhier.execution.engine import Engine
    from taskhier.execution.trace import TickRecord

#: Served on the loopback interface only: the monitor is for the machine it runs on.
LOCALHOST = "127.0.0.1"
#: How long ``GET /`` waits for the page (a match's page exists once its header is known).
PAGE_WAIT = 60.0


class Hub:
    """A page and a message stream on ``http://host:port/`` (port 0: any free one), served
    from daemon threads until `close`."""

    def __init__(self, host: str = LOCALHOST, port: int = 0) -> None:
        self._messages: list[str] = []
        self._page: str | None = None
        self._closed = False
        self._ready = threading.Condition()
        self._server = ThreadingHTTPServer((host, port), _handler(self))
        self._server.daemon_threads = True
        self._thread = threading.Thread(
            target=self._server.serve_forever, name="taskhier-monitor", daemon=True
        )
        self._thread.start()

    @property
    def url(self) -> str:
        """Where the page is."""
        host, port = self._server.server_address[:2]
        return f"http://{host!s}:{port}/"

    @property
    def published(self) -> int:
        """How many messages were published."""
        return len(self._messages)

    def set_page(self, html: str) -> None:
        """The page served at ``/``."""
        with self._ready:
            self._page = html
            self._ready.notify_all()

    def publish(self, message: Mapping[str, Any]) -> None:
        """Send `message` (JSON-able) to every browser, now and when they connect."""
        text = json.dumps(message, separators=(",", ":"), allow_nan=False)
        with self._ready:
            self._messages.append(text)
            self._ready.notify_all()

    def close(self) -> None:
        """Stop serving (the streams end; browsers keep what they were sent)."""
        with self._ready:
            self._closed = True
            self._ready.notify_all()
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(timeout=5)

    def __enter__(self) -> Hub:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    # ---------------------------------------------------------------- for the handler
    def wait_page(self, timeout: float) -> str | None:
        with self._ready:
            self._ready.wait_for(lambda: self._page is not None or self._closed, timeout)
            return self._page

    def wait_messages(self, start: int, timeout: float) -> tuple[list[str], bool]:
        """The messages from number `start` on (waiting up to `timeout` s for one), and
        whether the hub is closed."""
        with self._ready:
            self._ready.wait_for(lambda: len(self._messages) > start or self._closed, timeout)
            return self._messages[start:], self._closed


def _handler(hub: Hub) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def log_message(self, format: str, *args: Any) -> None:  # quiet: not a web server log
            return

        def do_GET(self) -> None:
            path = self.path.split("?", 1)[0]
            if path == "/":
                self._page()
            elif path == "/events":
                self._events()
            elif path == "/favicon.ico":  # browsers ask; there is none
                self.send_response(204)
                self.end_headers()
            else:
                self.send_error(404, "the monitor serves / and /events")

        def _page(self) -> None:
            html = hub.wait_page(PAGE_WAIT)
            if html is None:
                self.send_error(503, "no page yet")
                return
            body = html.encode("utf-8")
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _events(self) -> None:
            last = self.headers.get("Last-Event-ID")
            sent = int(last) + 1 if last is not None and last.isdigit() else 0
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            try:
                while True:
                    batch, closed = hub.wait_messages(sent, timeout=1.0)
                    if batch:
                        chunk = "".join(
                            f"id: {sent + k}\ndata: {text}\n\n" for k, text in enumerate(batch)
                        )
                        self.wfile.write(chunk.encode("utf-8"))
                        self.wfile.flush()
                        sent += len(batch)
                    elif closed:
                        return
                    else:
                        self.wfile.write(b": keep-alive\n\n")
                        self.wfile.flush()
            except (BrokenPipeError, ConnectionResetError):
                return

    return Handler


class MatchFeed:
    """Where a match record is written to stream it live: write the runner's lines here
    (or through `Tee` beside a file). The page is made from the header; each state row
    becomes a frame, each event or game change an event. With ``speed`` > 0 a state row
    waits until ``t / speed`` wall seconds after the first one (1: real time), which paces
    the match without changing it; `tree` streams an execution tree for the last frame."""

    def __init__(self, hub: Hub, *, speed: float = 1.0, traced: Sequence[str] = ()) -> None:
        from taskhier.domains.soccer.record import LineReader

        self.hub = hub
        self.speed = speed
        self.traced = tuple(traced)
        self.frames = 0
        self._reader = LineReader("<live record>")
        self._pending = ""
        self._names: list[str] = []
        self._start: float | None = None

    def write(self, text: str) -> int:
        """Take the runner's text; each whole line is handled as it completes."""
        self._pending += text
        *lines, self._pending = self._pending.split("\n")
        for line in lines:
            self._line(line)
        return len(text)

    def flush(self) -> None:
        """Nothing is buffered but a partial line."""

    def _line(self, line: str) -> None:
        from taskhier.domains.soccer.record import EventRow, GameRow, Header, StateRow
        from taskhier.viewer import soccer

        item = self._reader.feed(line)
        if isinstance(item, Header):
            self._names = [r.name for r in item.robots]
            data = soccer.header_data(item)
            graphs = soccer.graphs(item, self.traced)
            data.update(frames=[], events=[], live=True)
            data["trees"] = {"table": {"nodes": [], "trees": []}, "robots": {}, "graphs": graphs}
            title = f"live: {item.teams.get('A', 'A')} v {item.teams.get('B', 'B')}"
            self.hub.set_page(page(title, [*soccer.scripts(), asset("live.js")], data))
        elif isinstance(item, StateRow):
            self._pace(item.t)
            self.hub.publish({"kind": "frame", "frame": soccer.frame(item, self._names)})
            self.frames += 1
        elif isinstance(item, EventRow | GameRow):
            self.hub.publish({"kind": "event", "event": [round(item.t, 2), item.text]})

    def _pace(self, t: float) -> None:
        if self.speed <= 0:
            return
        now = time.monotonic()
        if self._start is None:
            self._start = now - t / self.speed
        wait = self._start + t / self.speed - now
        if wait > 0:
            time.sleep(wait)

    def tree(self, robot: str, record: TickRecord) -> None:
        """Stream `robot`'s execution tree, shown from the last frame on."""
        table = TreeTable()
        table.add(record)
        self.hub.publish({"kind": "tree", "robot": robot, "table": table.data()})

    def end(self) -> None:
        """Tell the browsers that the match is over."""
        self.hub.publish({"kind": "end"})


class Tee:
    """Writes to several sinks at once (a record file and a `MatchFeed`)."""

    def __init__(self, *sinks: Any) -> None:
        self.sinks = sinks

    def write(self, text: str) -> int:
        """Write `text` to every sink."""
        for sink in self.sinks:
            sink.write(text)
        return len(text)

    def flush(self) -> None:
        """Flush every sink."""
        for sink in self.sinks:
            sink.flush()


class EngineMonitor:
    """A running `Engine` watched live (made by `watch`): `url` is the page; `close`
    detaches from the engine and stops serving."""

    def __init__(self, engine: Engine, hub: Hub, every: int, title: str) -> None:
        self.engine = engine
        self.hub = hub
        self.every = every
        self.ticks = 0
        self._was_tracing = engine.tracing
        engine.set_tracing(True)
        graph = task_graph(engine.hierarchy)
        data = {"title": title, "graph": graph, "frames": [], "live": True}
        hub.set_page(page(title, [asset("engine.js"), asset("live.js")], data))
        self._detach: Callable[[], None] = engine.add_listener(self._tick)

    @property
    def url(self) -> str:
        """Where the page is."""
        return self.hub.url

    def _tick(self, engine: Engine) -> None:
        self.ticks += 1
        if engine.tick_no % self.every:
            return
        table = TreeTable()
        table.add(engine.record())
        command = {key: _shown(value) for key, value in sorted(engine.command.items())}
        frame = {"tick": engine.tick_no, "time": round(engine.time, 6), "command": command}
        self.hub.publish({"kind": "tick", "frame": frame, "table": table.data()})

    def close(self) -> None:
        """Detach from the engine (tracing as it was before) and stop serving."""
        self._detach()
        self.engine.set_tracing(self._was_tracing)
        self.hub.publish({"kind": "end"})
        self.hub.close()

    def __enter__(self) -> EngineMonitor:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


def _shown(value: Any) -> Any:
    """A command value as the page shows it: numbers rounded, others as short text."""
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int | float):
        return round(float(value), 4) if value == value and abs(value) != float("inf") else None
    text = str(value)
    return text if len(text) <= 60 else text[:59] + "…"


def watch(
    engine: Engine,
    *,
    port: int = 0,
    host: str = LOCALHOST,
    every: int = 1,
    title: str | None = None,
) -> EngineMonitor:
    """Serve `engine`'s execution live at ``http://host:port/`` (port 0: a free one): every
    `every`-th tick's tree (with the task graph, active path highlighted) and command.
    Turns tracing on while watched; the engine's results do not change."""
    if every < 1:
        raise ValueError(f"every must be at least 1 tick, got {every}")
    name = title or f"live: {engine.hierarchy.root.name}"
    return EngineMonitor(engine, Hub(host, port), every, name)
