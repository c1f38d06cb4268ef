"""What every child process of a multi-process match does alike: it leaves Ctrl-C to the
simulator, which shuts the match down in order, and it exits once its parent is gone, so
that no process outlives the match."""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Iterator

import zmq

#: How often (ms) a waiting child checks that its parent still runs.
PARENT_CHECK_MS = 500
#: A child's send gives up after this long (ms) instead of blocking on a lost parent.
SEND_TIMEOUT_MS = 10_000


@contextlib.contextmanager
def interrupts_left_to_parent() -> Iterator[None]:
    """Processes started in this block ignore SIGINT from their first instruction on (an
    ignored signal stays ignored across exec). A Ctrl-C in the terminal reaches the whole
    process group, and the simulator process is the one that stops the match and its
    children. Signals belong to the main thread; elsewhere this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def connect_to_parent(
    context: zmq.Context[zmq.Socket[bytes]],
    kind: int,
    endpoint: str,
    identity: bytes | None = None,
) -> zmq.Socket[bytes]:
    """A socket of `kind` connected to the simulator at `endpoint`, with the timeouts that
    `receive` relies on; its last messages get a second to leave when it closes."""
    sock = context.socket(kind)
    if identity is not None:
        sock.setsockopt(zmq.IDENTITY, identity)
    sock.setsockopt(zmq.LINGER, 1000)
    sock.setsockopt(zmq.SNDTIMEO, SEND_TIMEOUT_MS)
    sock.setsockopt(zmq.RCVTIMEO, PARENT_CHECK_MS)
    sock.connect(endpoint)
    return sock


def receive(sock: zmq.Socket[bytes]) -> list[bytes] | None:
    """The next message's frames from the simulator (on a `connect_to_parent` socket), or
    None once the parent process is gone: an orphan has nobody to answer."""
    parent = multiprocessing.parent_process()
    while True:
        try:
            return sock.recv_multipart()
        except zmq.Again:
            if parent is not None and not parent.is_alive():
                return None


def inject(fault: tuple[float, str] | None, now: float) -> None:
    """A failure injected by tests: from its simulated time on, exit abruptly ("die") or
    stop answering ("stall")."""
    if fault is not None and now >= fault[0]:
        if fault[1] == "die":
            os._exit(3)
        time.sleep(3600)
