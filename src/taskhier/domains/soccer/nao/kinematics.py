"""The Nao's legs: forward kinematics (where the joints put the feet) and inverse kinematics
(the joints that put a foot somewhere), as the controllers and the simulated body share them.

Each leg is a planar sagittal chain (thigh :data:`THIGH`, tibia :data:`TIBIA`, ankle joint
:data:`ANKLE_HEIGHT` above the sole) with hip, knee and ankle pitch, hung :data:`HIP_OFFSET_Y`
to the side of the pelvis centre. Hip roll swings that plane sideways (the ankle moves by its
vertical extent × sin(roll)). ``LHipYawPitch`` (the one motor both hips share) yaws the whole
leg about the vertical through the hip; a positive angle turns both toes inwards: the left
foot by −angle, the right by +angle. Simplifications: the yaw-pitch axis is treated as a pure
yaw axis with gain 1 (the real axis is tilted 45°, so a real foot yaws by about 0.7 of the
angle and pitches a little); the torso stays upright; ankle pitch and ankle roll are taken to
keep the sole flat on the ground, so they do not change where a foot is (:func:`foot_position`
ignores them). The pelvis is lower when the legs are bent.

:func:`leg_ik` inverts :func:`foot_position`; :func:`planar_ik` is its sagittal core (hip,
knee and ankle pitch for an ankle position, sole kept flat).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Final, Literal

import numpy.typing as npt

from taskhier.domains.soccer.nao.joints import INDEX, JOINTS, joint_angles

Leg = Literal["L", "R"]

THIGH: Final = 0.100
TIBIA: Final = 0.1029
ANKLE_HEIGHT: Final = 0.04519
HIP_OFFSET_Y: Final = 0.05
#: Vertical hip-to-sole extent of a straight leg.
LEG_LENGTH: Final = THIGH + TIBIA + ANKLE_HEIGHT

_I_HYP: Final = INDEX["LHipYawPitch"]
_I_LROLL: Final = INDEX["LHipRoll"]
_I_LPITCH: Final = INDEX["LHipPitch"]
_I_LKNEE: Final = INDEX["LKneePitch"]
_I_RROLL: Final = INDEX["RHipRoll"]
_I_RPITCH: Final = INDEX["RHipPitch"]
_I_RKNEE: Final = INDEX["RKneePitch"]

_REACH: Final = THIGH + TIBIA

# --- forward kinematics -------------------------------------------------------------------


def _leg_fk(
    hip_y: float, yaw: float, roll: float, hip: float, knee: float
) -> tuple[float, float, float]:
    """(forward, left, height) of the ankle's ground point relative to the pelvis point."""
    a2 = hip + knee
    fwd = -(THIGH * math.sin(hip) + TIBIA * math.sin(a2))
    ext = THIGH * math.cos(hip) + TIBIA * math.cos(a2)
    lat = ext * math.sin(roll)
    c = math.cos(yaw)
    s = math.sin(yaw)
    return c * fwd - s * lat, hip_y + s * fwd + c * lat, ext * math.cos(roll) + ANKLE_HEIGHT


def foot_position(
    leg: Leg, joints: Mapping[str, float] | npt.ArrayLike
) -> tuple[float, float, float, float]:
    """Forward kinematics: ``(forward, left, height, yaw)`` of a foot relative to the pelvis.

    ``forward``/``left`` locate the ankle's ground point relative to the pelvis's ground point
    in the body frame, ``height`` is the leg's vertical extent from the hip to the sole (the
    pelvis height when this leg bears the weight), ``yaw`` the foot's heading relative to the
    body. ``joints`` may be a name → angle mapping (missing joints count as 0) or 21 angles in
    :data:`~taskhier.domains.soccer.nao.joints.JOINTS` order (e.g. measured ones).
    """
    if type(joints) is JointReadings:
        st = joints.stance
        if leg == "L":
            return st[0], st[1], st[6], st[2]
        if leg == "R":
            return st[3], st[4], st[7], st[5]
        raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")
    a = joint_angles(joints)
    hyp = a[_I_HYP]
    if leg == "L":
        x, y, h = _leg_fk(HIP_OFFSET_Y, -hyp, a[_I_LROLL], a[_I_LPITCH], a[_I_LKNEE])
        return x, y, h, -hyp
    if leg == "R":
        x, y, h = _leg_fk(-HIP_OFFSET_Y, hyp, a[_I_RROLL], a[_I_RPITCH], a[_I_RKNEE])
        return x, y, h, hyp
    raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")


#: Both feet's ``(forward, left, yaw)`` relative to the pelvis, then the two legs' heights.
Stance = tuple[float, float, float, float, float, float, float, float]


def stance_of(angles: Sequence[float]) -> Stance:
    """:func:`leg_stance` of 21 angles already in
    :data:`~taskhier.domains.soccer.nao.joints.JOINTS` order (the body's per-tick fast path:
    :func:`_leg_fk` written out for both legs)."""
    hyp = angles[_I_HYP]
    sin = math.sin
    cos = math.cos
    # The left leg is yawed by -hyp, the right by +hyp.
    c = cos(-hyp)
    s = sin(-hyp)
    hip = angles[_I_LPITCH]
    roll = angles[_I_LROLL]
    a2 = hip + angles[_I_LKNEE]
    fwd = -(THIGH * sin(hip) + TIBIA * sin(a2))
    ext = THIGH * cos(hip) + TIBIA * cos(a2)
    lat = ext * sin(roll)
    lx = c * fwd - s * lat
    ly = HIP_OFFSET_Y + s * fwd + c * lat
    lh = ext * cos(roll) + ANKLE_HEIGHT
    c = cos(hyp)
    s = sin(hyp)
    hip = angles[_I_RPITCH]
    roll = angles[_I_RROLL]
    a2 = hip + angles[_I_RKNEE]
    fwd = -(THIGH * sin(hip) + TIBIA * sin(a2))
    ext = THIGH * cos(hip) + TIBIA * cos(a2)
    lat = ext * sin(roll)
    rx = c * fwd - s * lat
    ry = -HIP_OFFSET_Y + s * fwd + c * lat
    rh = ext * cos(roll) + ANKLE_HEIGHT
    return lx, ly, -hyp, rx, ry, hyp, lh, rh


def leg_stance(joints: Mapping[str, float] | npt.ArrayLike) -> Stance:
    """Forward kinematics of both legs at once: each foot's ``(forward, left, yaw)`` relative
    to the pelvis, then the left and right legs' vertical extents (see :func:`foot_position`)."""
    if type(joints) is JointReadings:
        return joints.stance
    return stance_of(joint_angles(joints))


class JointReadings(dict[str, float]):
    """Measured angles by joint name, as a sensor frame carries them, that also keep the
    angles in :data:`~taskhier.domains.soccer.nao.joints.JOINTS` order and their
    :func:`stance_of`, worked out at most once however many of the robot's modules ask
    (the simulator passes on what its body computed from the same angles). Read-only."""

    __slots__ = ("_stance", "angles")

    def __init__(self, angles: Sequence[float], stance: Stance | None = None) -> None:
        super().__init__(zip(JOINTS, angles, strict=True))
        self.angles = angles
        self._stance = stance

    @property
    def stance(self) -> Stance:
        """Both legs' forward kinematics (see :func:`leg_stance`)."""
        stance = self._stance
        if stance is None:
            stance = self._stance = stance_of(self.angles)
        return stance

    def __reduce__(self) -> tuple[Any, ...]:
        return JointReadings, (list(self.angles), self._stance)


# --- inverse kinematics -------------------------------------------------------------------


_SHORTEST: Final = abs(THIGH - TIBIA) + 1e-9
_LONGEST: Final = _REACH - 1e-9
#: The law of cosines' constant terms, as :func:`planar_ik` has always computed them.
_THIGH2: Final = THIGH * THIGH
_TIBIA2: Final = TIBIA * TIBIA
_KNEE_DENOMINATOR: Final = 2.0 * THIGH * TIBIA
_TWO_THIGH: Final = 2.0 * THIGH
#: One leg's target names in the order :func:`leg_targets` lists them.
_LEG_TARGETS: Final = {
    leg: tuple(
        f"{leg}{joint}" for joint in ("HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
    )
    for leg in ("L", "R")
}


def _clamp(v: float, lo: float, hi: float) -> float:
    """``min(max(v, lo), hi)`` without the calls (the same result, NaN included)."""
    v = lo if lo > v else v
    return hi if hi < v else v


def _cosine(v: float) -> float:
    """``min(1.0, max(-1.0, v))`` without the calls (the same result, NaN included)."""
    v = v if v > -1.0 else -1.0
    return v if v < 1.0 else 1.0


def planar_ik(forward: float, extent: float) -> tuple[float, float, float]:
    """``(hip_pitch, knee_pitch, ankle_pitch)`` putting the ankle ``forward`` of and ``extent``
    below the hip in the leg's plane, with the sole parallel to the torso.

    Out-of-reach targets are moved onto the reachable ring along the hip–ankle line.
    """
    d = math.hypot(forward, extent)
    d = _clamp(d, _SHORTEST, _LONGEST)
    cos_knee = (d * d - _THIGH2 - _TIBIA2) / _KNEE_DENOMINATOR
    knee = math.acos(_cosine(cos_knee))
    cos_beta = (_THIGH2 + d * d - _TIBIA2) / (_TWO_THIGH * d)
    beta = math.acos(_cosine(cos_beta))
    hip = math.atan2(-forward, extent) - beta
    return hip, knee, -(hip + knee)


def leg_ik(
    leg: Leg, forward: float, left: float, height: float, yaw: float = 0.0
) -> dict[str, float]:
    """Joint angles putting a foot at ``(forward, left, height, yaw)`` relative to the pelvis.

    The inverse of :func:`foot_position`: ``forward`` and ``left`` locate the ankle's ground
    point relative to the pelvis's, ``height`` is the hip-to-sole vertical extent and ``yaw``
    the foot's heading relative to the body. Returns that leg's HipRoll, HipPitch, KneePitch,
    AnklePitch, AnkleRoll and the ``LHipYawPitch`` the yaw needs (−yaw for the left foot, +yaw
    for the right: the motor is shared, so both feet cannot be yawed independently).
    """
    if leg == "L":
        hip_y = HIP_OFFSET_Y
        hyp = -yaw
    elif leg == "R":
        hip_y = -HIP_OFFSET_Y
        hyp = yaw
    else:
        raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")
    roll, hip, knee, ankle = _leg_angles(forward, left - hip_y, height, yaw)
    return {
        "LHipYawPitch": hyp,
        f"{leg}HipRoll": roll,
        f"{leg}HipPitch": hip,
        f"{leg}KneePitch": knee,
        f"{leg}AnklePitch": ankle,
        f"{leg}AnkleRoll": -roll,
    }


def _leg_angles(
    dx: float, dy: float, height: float, yaw: float
) -> tuple[float, float, float, float]:
    """(roll, hip pitch, knee, ankle pitch) for an ankle offset from the hip point: the leg's
    plane, then :func:`planar_ik` written out (each robot asks for both legs every tick)."""
    c = math.cos(yaw)
    s = math.sin(yaw)
    f = c * dx + s * dy
    lat = -s * dx + c * dy
    hz = height - ANKLE_HEIGHT
    roll = math.atan2(lat, hz)
    e = math.hypot(lat, hz)
    d = math.hypot(f, e)
    d = _SHORTEST if d < _SHORTEST else d
    d = _LONGEST if d > _LONGEST else d
    v = (d * d - _THIGH2 - _TIBIA2) / _KNEE_DENOMINATOR
    v = v if v > -1.0 else -1.0
    knee = math.acos(v if v < 1.0 else 1.0)
    v = (_THIGH2 + d * d - _TIBIA2) / (_TWO_THIGH * d)
    v = v if v > -1.0 else -1.0
    hip = math.atan2(-f, e) - math.acos(v if v < 1.0 else 1.0)
    return roll, hip, knee, -(hip + knee)


def leg_targets(leg: Leg, dx: float, dy: float, height: float, hyp: float) -> dict[str, float]:
    """One leg's joint targets for its ankle at ``(dx, dy)`` from its hip point and ``height``
    below it, with the shared hip yaw-pitch at ``hyp``; the left leg also commands that motor
    (``LHipYawPitch``, which turns the left foot by −hyp and the right by +hyp)."""
    if leg == "L":
        roll, hip, knee, ankle = _leg_angles(dx, dy, height, -hyp)
        n_roll, n_hip, n_knee, n_ankle, n_ankle_roll = _LEG_TARGETS["L"]
        return {
            n_roll: roll,
            n_hip: hip,
            n_knee: knee,
            n_ankle: ankle,
            n_ankle_roll: -roll,
            "LHipYawPitch": hyp,
        }
    roll, hip, knee, ankle = _leg_angles(dx, dy, height, hyp)
    n_roll, n_hip, n_knee, n_ankle, n_ankle_roll = _LEG_TARGETS[leg]
    return {n_roll: roll, n_hip: hip, n_knee: knee, n_ankle: ankle, n_ankle_roll: -roll}


def legs_targets(
    lx: float,
    ly: float,
    lh: float,
    rx: float,
    ry: float,
    rh: float,
    hyp: float,
) -> dict[str, float]:
    """Both legs' joint targets for their ankles at ``(lx, ly)`` and ``(rx, ry)`` from their
    hip points, ``lh`` and ``rh`` below them, with the shared hip yaw-pitch at ``hyp``."""
    lroll, lhip, lknee, lank = _leg_angles(lx, ly, lh, -hyp)
    rroll, rhip, rknee, rank = _leg_angles(rx, ry, rh, hyp)
    return {
        "LHipYawPitch": hyp,
        "LHipRoll": lroll,
        "LHipPitch": lhip,
        "LKneePitch": lknee,
        "LAnklePitch": lank,
        "LAnkleRoll": -lroll,
        "RHipRoll": rroll,
        "RHipPitch": rhip,
        "RKneePitch": rknee,
        "RAnklePitch": rank,
        "RAnkleRoll": -rroll,
    }
