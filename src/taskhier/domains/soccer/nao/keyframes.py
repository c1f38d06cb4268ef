"""Keyframe motions: a motion is a list of ``(time in s, {joint: angle in rad})`` keyframes,
played by half-cosine interpolation between them (:func:`interpolate`), and
:class:`MotionPlayer` plays one against the caller's clock. Get-ups
(:mod:`~taskhier.domains.soccer.nao.getup`) and kicks (:mod:`~taskhier.domains.soccer.nao.kicks`)
are such lists.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

Keyframes = list[tuple[float, dict[str, float]]]


def interpolate(frames: Sequence[tuple[float, Mapping[str, float]]], t: float) -> dict[str, float]:
    """Joint targets at time ``t`` of a keyframe trajectory.

    Between keyframes each joint moves as start + (end − start)(1 − cos(π s))/2, s the fraction
    of the interval passed; before the first keyframe the first pose, after the last the last.
    Joints missing from one of the two keyframes keep the other's value.
    """
    if not frames:
        raise ValueError("empty trajectory")
    if t <= frames[0][0]:
        return dict(frames[0][1])
    for (t0, p0), (t1, p1) in itertools.pairwise(frames):
        if t < t1:
            s = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
            w = 0.5 - 0.5 * math.cos(math.pi * s)
            out = dict(p0)
            for name, v1 in p1.items():
                v0 = p0.get(name, v1)
                out[name] = v0 + (v1 - v0) * w
            return out
    return dict(frames[-1][1])


def duration(frames: Sequence[tuple[float, Mapping[str, float]]]) -> float:
    """How long a keyframe list lasts: the time of its last keyframe (0 if empty)."""
    return frames[-1][0] if frames else 0.0


def peak_joint_speed(frames: Sequence[tuple[float, Mapping[str, float]]]) -> float:
    """The fastest any joint moves (rad/s) when the keyframes are played as interpolated.

    A half-cosine from a to b over T peaks at π/2 · |b − a| / T; compare with the servos'
    :data:`~taskhier.domains.soccer.nao.joints.MAX_SPEED` to see whether they can follow.
    """
    fastest = 0.0
    for (t0, p0), (t1, p1) in itertools.pairwise(frames):
        if t1 <= t0:
            continue
        for name, v1 in p1.items():
            v0 = p0.get(name, v1)
            fastest = max(fastest, 0.5 * math.pi * abs(v1 - v0) / (t1 - t0))
    return fastest


class MotionPlayer:
    """Plays one keyframe list at a time against the caller's clock.

    ``start(frames, now)`` begins a motion; ``targets(now)`` gives the joint targets at that
    time (the first pose before the start, the last after the end); ``done(now)`` says whether
    it has played to its end; ``stop()`` forgets it.
    """

    __slots__ = ("duration", "frames", "started")

    def __init__(self) -> None:
        self.frames: Keyframes = []
        self.started: float | None = None
        self.duration = 0.0

    @property
    def playing(self) -> bool:
        """Whether a motion has been started (and not stopped)."""
        return self.started is not None

    def start(self, frames: Sequence[tuple[float, Mapping[str, float]]], now: float) -> None:
        """Begin playing ``frames`` at time ``now``; time 0 of the motion is ``now``."""
        if not frames:
            raise ValueError("empty motion")
        self.frames = [(t, dict(pose)) for t, pose in frames]
        self.started = float(now)
        self.duration = duration(self.frames)

    def elapsed(self, now: float) -> float:
        """Seconds since the start (0 when nothing is playing)."""
        return 0.0 if self.started is None else now - self.started

    def targets(self, now: float) -> dict[str, float]:
        """The joint targets of the motion at ``now``."""
        if self.started is None:
            raise RuntimeError("no motion is playing")
        return interpolate(self.frames, now - self.started)

    def done(self, now: float) -> bool:
        """True once the motion has played to its last keyframe (or none was started)."""
        # (a nanosecond of slack: 10.0 + 3.77 - 10.0 is a hair short of 3.77 in floating point)
        return self.started is None or now - self.started >= self.duration - 1e-9

    def stop(self) -> None:
        """Forget the motion."""
        self.frames = []
        self.started = None
        self.duration = 0.0
