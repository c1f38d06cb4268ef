"""Keyframe motions for the simulated Nao: a kick, and a player for any keyframe list.

A motion is a list of ``(time in s, {joint: angle in rad})`` keyframes, the format of
:func:`~taskhier.domains.soccer.sim.body.getup_trajectory`; between keyframes the joints move
as :func:`~taskhier.domains.soccer.sim.body.interpolate` says (a half-cosine per interval).

**The kick** (:func:`kick_motion`, :data:`KICK_RIGHT`, :data:`KICK_LEFT`) is built from *foot
positions* relative to the pelvis, turned into joint angles by
:func:`~taskhier.domains.soccer.sim.gait.leg_ik`, so that it respects the body model of
:mod:`taskhier.domains.soccer.sim.body`:

1. *shift*: both feet move sideways together under the hips, putting the pelvis (and, after the
   sway settles, the centre of pressure) over the support foot, still in double support;
2. *lift*: the kicking leg is shortened by :data:`KICK_LIFT`, so the support leg is the longer
   one and bears all the weight; from here until the foot comes down, moving the kicking leg
   does not move the pelvis, so the COP stays over the support sole;
3. *wind up*: the kicking foot goes back by :data:`KICK_BACK`;
4. *strike*: it swings forward to :data:`KICK_REACH` in :data:`STRIKE_TIME`; played on the
   body model's 6 rad/s servos the ankle peaks at about 1.5 m/s a few centimetres ahead of the
   hip, and is over 1 m/s from 3 cm behind to 9 cm ahead of it (a ball about 0.14 m ahead of
   the pelvis is met near the peak). Hip and knee stay within the servo speed; the ankle
   pitch, which keeps the sole flat and which the body model ignores, lags behind;
5. *return*: the foot comes back under its hip, is put down, and the feet shift back.

The whole kick lasts 3.4 s. From lift-off (keyframe :data:`KICK_LIFTED`) to touch-down
(:data:`KICK_LANDED`) the kicking leg is kept at least :data:`KICK_CLEARANCE` shorter than the
support leg, along the interpolation too (checked when the motion is built), well beyond the
body's 5 mm load-sharing band; the support foot does not move relative to the pelvis then.

:class:`MotionPlayer` plays a keyframe list against a clock: start it at a time, ask for the
targets at later times, and whether it has finished.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Final, Literal

from taskhier.domains.soccer.sim.body import (
    HIP_OFFSET_Y,
    Keyframes,
    foot_position,
    interpolate,
)
from taskhier.domains.soccer.sim.gait import STAND_HEIGHT, leg_ik

Leg = Literal["L", "R"]

#: Sideways shift of both feet (m) that puts the pelvis over the support foot's sole centre.
KICK_SHIFT: Final = HIP_OFFSET_Y + 0.005
#: How much shorter (m) the kicking leg is made when it leaves the ground.
KICK_LIFT: Final = 0.04
#: Ankle position (m, forward of the pelvis) at the end of the wind-up and of the strike.
KICK_BACK: Final = -0.06
KICK_REACH: Final = 0.12
#: Duration (s) of the forward swing.
STRIKE_TIME: Final = 0.2
#: The least height difference (m) between the support and the kicking leg while it swings.
KICK_CLEARANCE: Final = 0.01

#: Indices of the kick's keyframes where the kicking foot is first and last off the ground.
KICK_LIFTED: Final = 3
KICK_LANDED: Final = 7

FootSpot = tuple[float, float, float]
"""``(forward, left offset from under the hip, height)`` of one ankle relative to the pelvis."""


def legs_pose(left: FootSpot, right: FootSpot) -> dict[str, float]:
    """Leg joint targets putting both feet at the given spots (feet parallel to the body).

    A spot is ``(forward, sideways offset from under its hip, hip-to-sole height)``.
    """
    pose = leg_ik("L", left[0], HIP_OFFSET_Y + left[1], left[2])
    pose.update(leg_ik("R", right[0], -HIP_OFFSET_Y + right[1], right[2]))
    pose["LHipYawPitch"] = 0.0
    return pose


def kick_motion(leg: Leg = "R", *, height: float = STAND_HEIGHT) -> Keyframes:
    """The kick with ``leg`` (the other leg supports), from and back to the stand pose.

    Only leg joints are in the keyframes; arms and head are left to their own effectors.
    Raises ``ValueError`` if the kicking leg would come within :data:`KICK_CLEARANCE` of the
    support leg's length while it is off the ground (it never does for the defaults).
    """
    if leg not in ("L", "R"):
        raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")
    h = height
    # Feet shift away from the support side: the pelvis goes over the support foot.
    side = -KICK_SHIFT if leg == "R" else KICK_SHIFT
    up = h - KICK_LIFT
    swing: list[tuple[float, FootSpot]] = [
        (0.0, (0.0, 0.0, h)),  # stand
        (0.55, (0.0, side, h)),  # shift (double support)
        (0.95, (0.0, side, h)),  # let the sway settle over the support sole
        (1.20, (-0.01, side, up)),  # lift
        (1.50, (KICK_BACK, side, up)),  # wind up
        (1.50 + STRIKE_TIME, (KICK_REACH, side, up)),  # strike
        (1.85 + STRIKE_TIME, (KICK_REACH, side, up)),  # follow through
        (2.20 + STRIKE_TIME, (0.0, side, up)),  # back under the hip
        (2.45 + STRIKE_TIME, (0.0, side, h)),  # down
        (2.65 + STRIKE_TIME, (0.0, side, h)),
        (3.20 + STRIKE_TIME, (0.0, 0.0, h)),  # shift back
    ]
    frames: Keyframes = []
    for t, (x, y, z) in swing:
        support: FootSpot = (0.0, y, h)
        kicker: FootSpot = (x, y, z)
        pose = legs_pose(support, kicker) if leg == "R" else legs_pose(kicker, support)
        frames.append((t, pose))
    _check_clearance(frames[KICK_LIFTED : KICK_LANDED + 1], leg)
    return frames


def _check_clearance(frames: Keyframes, leg: Leg) -> None:
    """Raise if, along ``frames`` (the airborne part), the kicking leg nears the support's."""
    support: Leg = "L" if leg == "R" else "R"
    t0, t1 = frames[0][0], frames[-1][0]
    n = max(1, round((t1 - t0) / 0.005))
    for i in range(n + 1):
        t = t0 + (t1 - t0) * i / n
        pose = interpolate(frames, t)
        gap = foot_position(support, pose)[2] - foot_position(leg, pose)[2]
        if gap < KICK_CLEARANCE:
            raise ValueError(
                f"kick: at {t:.3f} s the kicking leg is only {gap * 1000:.1f} mm shorter than "
                "the support leg"
            )


#: The kick with the right foot (standing on the left) and with the left foot.
KICK_RIGHT: Final[Keyframes] = kick_motion("R")
KICK_LEFT: Final[Keyframes] = kick_motion("L")


def duration(frames: Sequence[tuple[float, Mapping[str, float]]]) -> float:
    """How long a keyframe list lasts: the time of its last keyframe (0 if empty)."""
    return frames[-1][0] if frames else 0.0


def peak_joint_speed(frames: Sequence[tuple[float, Mapping[str, float]]]) -> float:
    """The fastest any joint moves (rad/s) when the keyframes are played as interpolated.

    A half-cosine from a to b over T peaks at π/2 · |b − a| / T; compare with the servos'
    :data:`~taskhier.domains.soccer.sim.joints.MAX_SPEED` to see whether they can follow.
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
        return self.started is None or now - self.started >= self.duration

    def stop(self) -> None:
        """Forget the motion."""
        self.frames = []
        self.started = None
        self.duration = 0.0
