"""The Nao's 21 joints as a controller knows them: names, ranges, top speed and groups.

:data:`JOINTS` lists the joints in rUNSWift's order (the order of the Nao H21 body). There is
no ``RHipYawPitch``: on the Nao the right hip yaw-pitch is driven by the same motor as
``LHipYawPitch``. :data:`LIMITS` holds each joint's range in radians, converted from the
degrees of the Nao V3.2 model. :data:`MAX_SPEED` = 6 rad/s is in the range of the Nao's joint
motors at no load (about 5–7 rad/s, depending on motor type and gear ratio); one limit serves
every joint, a simplification. Controllers plan their keyframes with these, and the
simulator's servos (:class:`~taskhier.domains.soccer.sim.joints.JointState`) obey them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Final

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

JOINTS: Final[tuple[str, ...]] = (
    "HeadYaw",
    "HeadPitch",
    "LShoulderPitch",
    "LShoulderRoll",
    "LElbowYaw",
    "LElbowRoll",
    "LHipYawPitch",
    "LHipRoll",
    "LHipPitch",
    "LKneePitch",
    "LAnklePitch",
    "LAnkleRoll",
    "RHipRoll",
    "RHipPitch",
    "RKneePitch",
    "RAnklePitch",
    "RAnkleRoll",
    "RShoulderPitch",
    "RShoulderRoll",
    "RElbowYaw",
    "RElbowRoll",
)

#: Number of joints.
N_JOINTS: Final = len(JOINTS)

#: Joint name → index into :data:`JOINTS`.
INDEX: Final[dict[str, int]] = {name: i for i, name in enumerate(JOINTS)}

#: The joints of the head, the arms and each leg, in :data:`JOINTS` order; the left leg holds
#: the hip yaw-pitch motor both legs share.
HEAD_JOINTS: Final = JOINTS[0:2]
ARM_JOINTS: Final = JOINTS[2:6] + JOINTS[17:21]
LEFT_LEG_JOINTS: Final = JOINTS[6:12]
RIGHT_LEG_JOINTS: Final = JOINTS[12:17]
#: The eleven leg joints, in :data:`JOINTS` order (the shared hip yaw-pitch first).
LEG_JOINTS: Final = LEFT_LEG_JOINTS + RIGHT_LEG_JOINTS

_LIMITS_DEG: Final[dict[str, tuple[float, float]]] = {
    "HeadYaw": (-119.5, 119.5),
    "HeadPitch": (-38.5, 29.5),
    "LShoulderPitch": (-119.5, 119.5),
    "LShoulderRoll": (0.5, 94.5),
    "LElbowYaw": (-119.5, 119.5),
    "LElbowRoll": (-89.5, -0.5),
    "LHipYawPitch": (-65.62, 42.44),
    "LHipRoll": (-21.74, 45.29),
    "LHipPitch": (-88.0, 27.73),
    "LKneePitch": (-5.29, 121.04),
    "LAnklePitch": (-68.15, 52.86),
    "LAnkleRoll": (-22.79, 44.06),
    "RHipRoll": (-45.29, 21.74),
    "RHipPitch": (-88.0, 27.73),
    "RKneePitch": (-5.29, 121.04),
    "RAnklePitch": (-67.97, 53.40),
    "RAnkleRoll": (-44.06, 22.79),
    "RShoulderPitch": (-119.5, 119.5),
    "RShoulderRoll": (-94.5, -0.5),
    "RElbowYaw": (-119.5, 119.5),
    "RElbowRoll": (0.5, 89.5),
}

#: Joint name → (low, high) in radians.
LIMITS: Final[dict[str, tuple[float, float]]] = {
    name: (math.radians(_LIMITS_DEG[name][0]), math.radians(_LIMITS_DEG[name][1]))
    for name in JOINTS
}

#: Lower and upper limits as arrays in :data:`JOINTS` order.
LOW: Final[FloatArray] = np.array([LIMITS[n][0] for n in JOINTS], dtype=np.float64)
HIGH: Final[FloatArray] = np.array([LIMITS[n][1] for n in JOINTS], dtype=np.float64)
LOW.setflags(write=False)
HIGH.setflags(write=False)

#: The joints' top speed (rad/s), the same for every joint.
MAX_SPEED: Final = 6.0


def joint_index(name: str) -> int:
    """The index of joint ``name`` in :data:`JOINTS`; :class:`ValueError` naming it if unknown."""
    try:
        return INDEX[name]
    except KeyError:
        raise ValueError(f"unknown joint {name!r}") from None


def joint_angles(joints: Mapping[str, float] | npt.ArrayLike) -> list[float]:
    """All 21 angles in :data:`JOINTS` order from a name → angle mapping (missing joints count
    as 0) or from 21 angles in that order; :class:`ValueError` for an unknown name or shape."""
    if isinstance(joints, Mapping):
        out = [0.0] * len(JOINTS)
        for name, v in joints.items():
            if name not in INDEX:
                raise ValueError(f"unknown joint {name!r}")
            out[INDEX[name]] = float(v)
        return out
    arr = np.asarray(joints, dtype=np.float64)
    if arr.shape != (len(JOINTS),):
        raise ValueError(f"expected {len(JOINTS)} joint angles, got shape {arr.shape}")
    values: list[float] = arr.tolist()
    return values
