"""Ctrl-C held back while the simulator sends multipart messages to its robot processes.

A ROUTER message to a robot is two parts, the robot's name and the payload, sent one after
the other. A KeyboardInterrupt raised between them leaves the name queued, and the socket
glues it to the next message it sends: the shutdown's "stop" to another robot then reaches
the first one as a message whose first part is a robot's name, which it reads as its sensor
frame and fails on. Inside `whole_messages()` a SIGINT is noted and delivered again once
the block is over, so every message leaves whole and Ctrl-C still stops the match.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType


@contextlib.contextmanager
def whole_messages() -> Iterator[None]:
    """Hold SIGINT until the block ends, then raise it again (to the handler that was in
    place, so Ctrl-C stops the match as it would have). Signals belong to the main thread;
    elsewhere this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []

    def note(signum: int, frame: FrameType | None) -> None:
        caught.append(signum)

    previous = signal.signal(signal.SIGINT, note)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught:
            signal.raise_signal(signal.SIGINT)
