"""The Nao's kick: keyframes for a forward kick with either foot, built from foot positions.

A kick is a keyframe list (:mod:`~taskhier.domains.soccer.nao.keyframes`). It is timed and
shaped after rUNSWift 2010's forward kick (the SlowWalk kick of ``SlowWalkGenerator.cpp``, the
one used in competition; docs/soccer.md, "Motions and their sources"), and built from *foot
positions* relative to the pelvis, turned into joint angles by
:func:`~taskhier.domains.soccer.nao.kinematics.leg_ik`, so that it respects the body model
(:mod:`~taskhier.domains.soccer.nao.support`, :mod:`taskhier.domains.soccer.sim.body`):

1. *shift* (0.8 s): both feet move sideways together under the hips, putting the pelvis (and
   the centre of pressure) over the support foot, still in double support;
2. *lift* (0.5 s): the kicking leg is shortened by :data:`KICK_LIFT`, so the support leg is
   the longer one and bears all the weight; from here until the foot comes down, moving the
   kicking leg does not move the pelvis, so the COP stays over the support sole;
3. *draw back* (0.14 s): the kicking foot goes back to :data:`KICK_BACK`;
4. *strike*: it swings forward to :data:`KICK_REACH` in the source's kick period less its
   draw-back and return, 0.9 − 0.5 × power − 0.28 s (:func:`strike_time`);
5. *hold* (0.1 s), *return* (0.14 s) under the hip, *down* (0.6 s), and *shift back* (1.2 s).

Where a phase is quicker than the hip and knee servos
(:data:`~taskhier.domains.soccer.nao.joints.MAX_SPEED`) can follow, it is lengthened to the
shortest they can, in whole 10 ms ticks: at full power the strike takes 0.19 s (the
source's 0.12 s would need about 9 rad/s of the hip) and the return 0.24 s, so the whole kick
lasts 3.77 s (the source's: 3.6 s at full power, 4.1 s at the softest; ours 4.2 s there).
The ankle pitch, which keeps the sole flat and which the body model ignores, may lag. From
lift-off (keyframe :data:`KICK_LIFTED`) to touch-down (:data:`KICK_LANDED`) the kicking leg is
kept at least :data:`KICK_CLEARANCE` shorter than the support leg, along the interpolation too
(checked when the motion is built), well beyond the body's 5 mm load-sharing band; the support
foot does not move relative to the pelvis then.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Final

from taskhier.domains.soccer.nao.gait import STAND_HEIGHT
from taskhier.domains.soccer.nao.joints import MAX_SPEED
from taskhier.domains.soccer.nao.keyframes import Keyframes, interpolate
from taskhier.domains.soccer.nao.kinematics import HIP_OFFSET_Y, Leg, foot_position, leg_ik

#: Sideways shift of both feet (m) that puts the pelvis over the support foot's sole centre.
KICK_SHIFT: Final = HIP_OFFSET_Y + 0.005
#: How much shorter (m) the kicking leg is made when it leaves the ground.
KICK_LIFT: Final = 0.04
#: Ankle position (m, forward of the pelvis) at the end of the draw-back and of the strike.
#: The source swings the foot from −80 to +80 mm, its toe about 0.1 m ahead of the ankle; the
#: world's foot is a 4 cm circle around the ankle, so ours swings further forward to meet a
#: ball at the teams' kick spot (0.14 m ahead) at speed.
KICK_BACK: Final = -0.06
KICK_REACH: Final = 0.12
#: The least height difference (m) between the support and the kicking leg while it swings.
KICK_CLEARANCE: Final = 0.01
#: The source's phase durations (s): shift, lift, draw back, hold, return, down, shift back.
KICK_PHASES: Final = {
    "shift": 0.8,
    "lift": 0.5,
    "draw back": 0.14,
    "hold": 0.1,
    "return": 0.14,
    "down": 0.6,
    "shift back": 1.2,
}

#: Indices of the kick's keyframes where the kicking foot is first and last off the ground.
KICK_LIFTED: Final = 2
KICK_LANDED: Final = 6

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


def strike_time(power: float) -> float:
    """The source's strike duration (s) at ``power`` (0–1]: its kick period 0.9 − 0.5 × power
    less the 0.28 s of draw-back and return (0.12 s at full power, 0.62 s at the softest)."""
    if not 0.0 < power <= 1.0:
        raise ValueError(f"kick power must be in (0, 1], got {power!r}")
    return 0.9 - 0.5 * power - 0.28


def _followable(p0: Mapping[str, float], p1: Mapping[str, float], wanted: float) -> float:
    """``wanted`` (s), or the shortest time the hip and knee servos can follow a half-cosine
    from ``p0`` to ``p1`` in, if that is longer (the ankles keep the sole flat and may lag);
    rounded up to whole 10 ms control ticks."""
    moves = [abs(p1[n] - p0[n]) for n in p1 if n.endswith(("HipPitch", "HipRoll", "KneePitch"))]
    least = max(wanted, 0.5 * math.pi * max(moves, default=0.0) / MAX_SPEED)
    return math.ceil(round(least * 100.0, 6)) / 100.0


def kick_motion(leg: Leg = "R", *, power: float = 1.0, height: float = STAND_HEIGHT) -> Keyframes:
    """The kick with ``leg`` (the other leg supports) at ``power`` (0–1], from and back to the
    stand pose.

    Only leg joints are in the keyframes; arms and head are left to their own effectors.
    Raises ``ValueError`` for a bad leg or power, or if the kicking leg would come within
    :data:`KICK_CLEARANCE` of the support leg's length while it is off the ground (it never
    does for the defaults).
    """
    if leg not in ("L", "R"):
        raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")
    strike = strike_time(power)
    h = height
    # Feet shift away from the support side: the pelvis goes over the support foot.
    side = -KICK_SHIFT if leg == "R" else KICK_SHIFT
    up = h - KICK_LIFT
    phase = KICK_PHASES
    swing: list[tuple[float, FootSpot]] = [
        (0.0, (0.0, 0.0, h)),  # stand
        (phase["shift"], (0.0, side, h)),  # shift (double support)
        (phase["lift"], (-0.01, side, up)),  # lift
        (phase["draw back"], (KICK_BACK, side, up)),
        (strike, (KICK_REACH, side, up)),  # strike
        (phase["hold"], (KICK_REACH, side, up)),
        (phase["return"], (0.0, side, up)),  # back under the hip
        (phase["down"], (0.0, side, h)),
        (phase["shift back"], (0.0, 0.0, h)),
    ]
    frames: Keyframes = []
    ticks = 0
    for wanted, (x, y, z) in swing:
        support: FootSpot = (0.0, y, h)
        kicker: FootSpot = (x, y, z)
        pose = legs_pose(support, kicker) if leg == "R" else legs_pose(kicker, support)
        if frames:
            ticks += round(_followable(frames[-1][1], pose, wanted) * 100.0)
        frames.append((ticks / 100.0, pose))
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


#: The full-power kick with the right foot (standing on the left) and with the left foot.
KICK_RIGHT: Final[Keyframes] = kick_motion("R")
KICK_LEFT: Final[Keyframes] = kick_motion("L")
