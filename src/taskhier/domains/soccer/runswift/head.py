"""The rUNSWift head modules: track the ball (sweeping when it is lost), or sweep for the
goal posts with the eye off the ball."""

from __future__ import annotations

from typing import NamedTuple

from taskhier.core.actions import Concurrent
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.head import head_targets, scan_targets
from taskhier.domains.soccer.nao.joints import HEAD_JOINTS
from taskhier.domains.soccer.runswift.motors import motors
from taskhier.domains.soccer.runswift.perception import Ball
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD


class HeadState(NamedTuple):
    """Where the head looks this tick and whether it is tracking the ball."""

    tracking: bool
    head: dict[str, float]

    def __repr__(self) -> str:
        return f"HeadState({'tracking' if self.tracking else 'sweeping'})"


def head_track_module(ball: Module) -> Module:
    """``HeadTrack``: the head follows the ``ball`` tracker's ball, and sweeps when it is lost."""
    track = Concurrent(*motors(HEAD_JOINTS, "head"), name="track")
    sweep = Concurrent(*motors(HEAD_JOINTS, "head"), name="sweep")

    def head_observe(b: Ball, now: float) -> HeadState:
        estimate = b.estimate
        if estimate.block == "lost":
            return HeadState(False, scan_targets(now))
        return HeadState(True, head_targets(estimate.distance, estimate.bearing))

    return Module(
        "HeadTrack",
        inputs=(ball, "time"),
        observe=head_observe,
        actions=(track, sweep),
        policy=lambda s: track if s.tracking else sweep,
        period=BEHAVIOUR_PERIOD,
        doc="the head follows the ball; sweeps when it is lost",
    )


def look_around_module() -> Module:
    """``LookAround``: the head sweeps for goal posts (the eye is off the ball)."""
    return Module(
        "LookAround",
        inputs=("time",),
        observe=lambda now: HeadState(False, scan_targets(now)),
        actions=(Concurrent(*motors(HEAD_JOINTS, "head"), name="sweep"),),
        doc="the head sweeps for goal posts (the eye is off the ball)",
    )
