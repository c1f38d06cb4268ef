"""Ctrl-C during training, deferred to the end of the episode it arrives in.

A learner's state is whole only between episodes: mid-episode, open invocations, pending
updates and the environment's own state would all have to be saved. So a first Ctrl-C
(SIGINT) during an episode only marks the run as interrupted; the episode ends (it is
bounded by the environment's time limit) and the interruption is raised there, where a
checkpoint loses nothing. A second Ctrl-C in the same episode interrupts at once, and the
state is then torn (not to be saved). Outside episodes, in an evaluation for instance,
Ctrl-C interrupts at once: a learner does not change while it is evaluated.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType, TracebackType


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during training: `moment` says where it came ("episode", "evaluation" or
    "first evaluation"), `saved` whether a checkpoint was written, `steps` the learner's."""

    def __init__(self, moment: str, saved: bool, steps: int) -> None:
        super().__init__(moment)
        self.moment = moment
        self.saved = saved
        self.steps = steps


class EpisodeGuard:
    """Defers a SIGINT arriving inside `episode()` to its end (see the module doc).

    It takes over SIGINT only where Python's default handler is in place, in the main
    thread (worker processes that ignore Ctrl-C keep ignoring it), and only when `enabled`.
    `torn` says that a second Ctrl-C broke into an episode.
    """

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self.installed = False
        self.armed = False
        self.pending = False
        self.torn = False

    def __enter__(self) -> EpisodeGuard:
        if (
            self.enabled
            and threading.current_thread() is threading.main_thread()
            and signal.getsignal(signal.SIGINT) is signal.default_int_handler
        ):
            signal.signal(signal.SIGINT, self._handle)
            self.installed = True
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if self.installed:
            signal.signal(signal.SIGINT, signal.default_int_handler)
            self.installed = False

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.armed and not self.pending:
            self.pending = True
            return
        if self.armed:
            self.torn = True
        raise KeyboardInterrupt

    @contextmanager
    def episode(self) -> Iterator[None]:
        """Run one episode; a Ctrl-C that came during it is raised when it ends."""
        self.armed = True
        try:
            yield
        finally:
            self.armed = False
        if self.pending:
            self.pending = False
            raise KeyboardInterrupt
