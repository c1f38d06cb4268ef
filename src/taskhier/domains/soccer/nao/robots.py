"""Robots seen lately, kept in the robot's own frame and moved with its odometry.

Vision tells a robot only by its jersey colour, so sightings cannot be matched by name: a new
sighting replaces the tracks within :data:`SAME_ROBOT` of it (the same robot, seen again), and
tracks not seen again within the memory are dropped. Vision also sees robots that are not there
(a referee's legs, a shadow), so a track counts only once it has been seen :data:`CONFIRM`
times; an unconfirmed one is forgotten after :data:`TENTATIVE_MEMORY`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Final, Protocol

#: Two sightings this close (m) are taken to be one robot.
SAME_ROBOT: Final = 0.4
#: Sightings that make a track count, and how long (s) a track seen fewer times is kept.
CONFIRM: Final = 2
TENTATIVE_MEMORY: Final = 0.5


class _Seen(Protocol):
    @property
    def kind(self) -> str: ...
    @property
    def distance(self) -> float: ...
    @property
    def bearing(self) -> float: ...


class SeenRobots:
    """Tracks ``[x, y, time seen, times seen]`` of robots seen in the last ``memory``
    seconds."""

    __slots__ = ("memory", "tracks")

    def __init__(self, memory: float) -> None:
        self.memory = float(memory)
        self.tracks: list[list[float]] = []

    def clear(self) -> None:
        """Forget every robot (e.g. after being carried elsewhere)."""
        self.tracks.clear()

    def move(self, forward: float, left: float, turn: float) -> None:
        """The robot moved by this odometry: re-express the tracks in its new frame."""
        c, s = math.cos(turn), math.sin(turn)
        for track in self.tracks:
            x, y = track[0] - forward, track[1] - left
            track[0], track[1] = c * x + s * y, -s * x + c * y

    def update(self, sightings: Iterable[_Seen], now: float) -> None:
        """Take the robot sightings of one image."""
        for seen in sightings:
            if seen.kind != "robot":
                continue
            x = seen.distance * math.cos(seen.bearing)
            y = seen.distance * math.sin(seen.bearing)
            kept, hits = [], 1.0
            for track in self.tracks:
                if math.hypot(track[0] - x, track[1] - y) > SAME_ROBOT:
                    kept.append(track)
                else:
                    hits = max(hits, track[3] + 1.0)
            self.tracks = [*kept, [x, y, now, hits]]

    def nearest(self, now: float) -> tuple[float, float] | None:
        """``(distance, bearing)`` of the nearest confirmed robot seen within the memory, or
        None."""
        if not self.tracks:
            return None
        self.tracks = [
            t
            for t in self.tracks
            if now - t[2] <= (self.memory if t[3] >= CONFIRM else TENTATIVE_MEMORY)
        ]
        best: tuple[float, float] | None = None
        for x, y, _, hits in self.tracks:
            if hits < CONFIRM:
                continue
            d = math.hypot(x, y)
            if best is None or d < best[0]:
                best = (d, math.atan2(y, x))
        return best
