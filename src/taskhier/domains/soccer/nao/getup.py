"""Getting up: the keyframed joint trajectories that stand a fallen Nao up again, one for lying
on its front and one for lying on its back (play them with
:class:`~taskhier.domains.soccer.nao.keyframes.MotionPlayer` or
:func:`~taskhier.domains.soccer.nao.keyframes.interpolate`). The simulated body stands up only
when its joints have followed the trajectory matching its fall to the end
(:mod:`~taskhier.domains.soccer.sim.body`, "Getting up").
"""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.nao.fall import FallSide
from taskhier.domains.soccer.nao.joints import JOINTS
from taskhier.domains.soccer.nao.keyframes import Keyframes


def _pose(
    *,
    head: tuple[float, float] = (0.0, 0.0),
    shoulder_pitch: float = 90.0,
    shoulder_roll: float = 10.0,
    elbow_yaw: float = 0.0,
    elbow_roll: float = -30.0,
    hyp: float = 0.0,
    hip_roll: float = 0.0,
    hip_pitch: float = 0.0,
    knee: float = 0.0,
    ankle_pitch: float = 0.0,
) -> dict[str, float]:
    """A left–right symmetric pose from left-side angles in degrees (right mirrors rolls/yaws)."""
    deg = {
        "HeadYaw": head[0],
        "HeadPitch": head[1],
        "LShoulderPitch": shoulder_pitch,
        "LShoulderRoll": shoulder_roll,
        "LElbowYaw": elbow_yaw,
        "LElbowRoll": elbow_roll,
        "LHipYawPitch": hyp,
        "LHipRoll": hip_roll,
        "LHipPitch": hip_pitch,
        "LKneePitch": knee,
        "LAnklePitch": ankle_pitch,
        "LAnkleRoll": -hip_roll,
        "RHipRoll": -hip_roll,
        "RHipPitch": hip_pitch,
        "RKneePitch": knee,
        "RAnklePitch": ankle_pitch,
        "RAnkleRoll": hip_roll,
        "RShoulderPitch": shoulder_pitch,
        "RShoulderRoll": -shoulder_roll,
        "RElbowYaw": -elbow_yaw,
        "RElbowRoll": -elbow_roll,
    }
    return {name: math.radians(deg[name]) for name in JOINTS}


_STAND_UP = _pose(hip_pitch=-25.0, knee=50.0, ankle_pitch=-25.0)

#: Getting up from lying face down, timed as rUNSWift 2010's getupFront.pos (4.2 s in all):
#: arms under the chest and legs folding in the first 1.2 s, pushing up onto the feet into a
#: squat over the next 2 s, rising to the stand in the last 1 s. The poses are ours.
GETUP_FRONT: Final[Keyframes] = [
    (0.0, _pose(shoulder_pitch=90.0, elbow_roll=-5.0)),
    (0.3, _pose(shoulder_pitch=90.0, elbow_roll=-5.0)),
    (0.8, _pose(shoulder_pitch=0.0, shoulder_roll=25.0, elbow_yaw=-90.0, elbow_roll=-85.0)),
    (1.5, _pose(shoulder_pitch=-20.0, shoulder_roll=15.0, elbow_yaw=-90.0, elbow_roll=-5.0,
                hip_pitch=-80.0, knee=115.0, ankle_pitch=-60.0)),
    (2.4, _pose(shoulder_pitch=35.0, shoulder_roll=30.0, elbow_roll=-5.0,
                hip_pitch=-85.0, knee=120.0, ankle_pitch=-65.0)),
    (3.2, _pose(shoulder_pitch=80.0, hip_pitch=-50.0, knee=100.0, ankle_pitch=-50.0)),
    (4.2, _STAND_UP),
]  # fmt: skip

#: Getting up from lying on the back: arms reach back, sit up, fold and spread the legs, push
#: onto the feet into a squat, rise. Timed as rUNSWift 2010's getupBack.pos (8.2 s): our six
#: phases end on its rows' boundaries at 0.7, 1.4, 2.8, 4.3, 6.2 and 8.2 s. The poses are ours.
GETUP_BACK: Final[Keyframes] = [
    (0.0, _pose(shoulder_pitch=90.0, elbow_roll=-5.0)),
    (0.7, _pose(shoulder_pitch=90.0, elbow_roll=-5.0)),
    (1.4, _pose(shoulder_pitch=119.0, shoulder_roll=5.0, elbow_roll=-5.0, hip_pitch=-50.0)),
    (2.8, _pose(head=(0.0, 25.0), shoulder_pitch=110.0, shoulder_roll=5.0, elbow_roll=-40.0,
                hip_pitch=-85.0)),
    (4.3, _pose(shoulder_pitch=115.0, shoulder_roll=5.0, elbow_roll=-5.0, hyp=-40.0,
                hip_roll=20.0, hip_pitch=-85.0, knee=120.0, ankle_pitch=-60.0)),
    (6.2, _pose(shoulder_pitch=60.0, hip_pitch=-80.0, knee=120.0, ankle_pitch=-65.0)),
    (8.2, _STAND_UP),
]  # fmt: skip


def getup_trajectory(kind: FallSide | str) -> Keyframes:
    """A copy of the get-up keyframes for lying on the ``"front"`` or the ``"back"``.

    Each keyframe is ``(time in s, {joint: angle in rad})`` covering all 21 joints; play them
    with :func:`~taskhier.domains.soccer.nao.keyframes.interpolate`.
    """
    if kind == "front":
        frames = GETUP_FRONT
    elif kind == "back":
        frames = GETUP_BACK
    else:
        raise ValueError(f"get-up kind must be 'front' or 'back', got {kind!r}")
    return [(t, dict(pose)) for t, pose in frames]
