"""The Nao's joint servos: speed-limited position control of the 21 joints.

:class:`JointState` is the robot's motor layer. A controller calls :meth:`JointState.command`
with targets (a mapping from joint names, or an array in
:data:`~taskhier.domains.soccer.nao.joints.JOINTS` order); targets outside a joint's range
(:data:`~taskhier.domains.soccer.nao.joints.LIMITS`) are clipped to it and counted in
:attr:`JointState.clipped`. Each :meth:`JointState.advance` moves every measured angle towards
its target by at most :attr:`JointState.max_speed` × ``dt``: a first-order servo with a
velocity limit, by default the Nao's
:data:`~taskhier.domains.soccer.nao.joints.MAX_SPEED`.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from taskhier.domains.soccer.nao.joints import (
    HIGH,
    INDEX,
    JOINTS,
    LOW,
    MAX_SPEED,
    N_JOINTS,
    FloatArray,
    joint_index,
)
from taskhier.domains.soccer.nao.kinematics import JointReadings, Stance, stance_of

#: Each joint's index and limits as plain floats, by name: a mapping's targets are checked
#: one by one, and numpy scalars would cost more than the comparison.
_RANGES: dict[str, tuple[int, float, float]] = {
    name: (INDEX[name], lo, hi)
    for name, lo, hi in zip(JOINTS, LOW.tolist(), HIGH.tolist(), strict=True)
}


class JointState:
    """Measured joint angles that follow commanded targets at a limited speed.

    ``angles`` and ``targets`` are float64 arrays of length 21 in :data:`JOINTS` order (copies:
    change them only through :meth:`command`, :meth:`advance` and :meth:`set`). The servos
    themselves work on lists of floats: 21 values are cheaper to step one by one in Python
    than through numpy's per-call dispatch, with the same IEEE arithmetic. A joint that is
    never commanded keeps its last target.
    """

    __slots__ = ("_angles", "_stance", "_targets", "clipped", "max_speed")

    def __init__(
        self,
        initial: Mapping[str, float] | npt.ArrayLike | None = None,
        *,
        max_speed: float = MAX_SPEED,
    ) -> None:
        if not (max_speed > 0.0 and math.isfinite(max_speed)):
            raise ValueError(f"max_speed must be a positive finite number, got {max_speed!r}")
        self.max_speed = float(max_speed)
        self.clipped: Counter[str] = Counter()
        self._angles: list[float] = np.clip(np.zeros(N_JOINTS), LOW, HIGH).tolist()
        self._targets: list[float] = list(self._angles)
        self._stance: Stance | None = None
        if initial is not None:
            self.set(initial)

    @property
    def angles(self) -> FloatArray:
        """The measured angles (a new array)."""
        return np.array(self._angles, dtype=np.float64)

    @property
    def targets(self) -> FloatArray:
        """The targets the servos follow (a new array)."""
        return np.array(self._targets, dtype=np.float64)

    def set(self, pose: Mapping[str, float] | npt.ArrayLike) -> None:
        """Put the joints at ``pose`` at once (targets too), clipped to limits, uncounted.

        Meant for initial conditions; joints not named in a mapping keep their angles.
        """
        values = self._as_array(pose, base=self.angles)
        np.clip(values, LOW, HIGH, out=values)
        self._angles = values.tolist()
        self._targets = values.tolist()
        self._stance = None

    def command(self, targets: Mapping[str, float] | npt.ArrayLike) -> None:
        """Set targets (a name → angle mapping, or 21 angles in :data:`JOINTS` order).

        Targets beyond a joint's limits are clipped to the limit and counted once per call in
        :attr:`clipped` under the joint's name. Unknown names and non-finite values raise
        :class:`ValueError`. Joints missing from a mapping keep their previous targets.
        """
        if isinstance(targets, Mapping):
            tgt = self._targets
            ranges = _RANGES
            for name, value in targets.items():
                entry = ranges.get(name)
                if entry is None:
                    raise ValueError(f"unknown joint {name!r}")
                i, lo, hi = entry
                v = float(value)
                if not lo <= v <= hi:  # out of range, or not a number at all
                    if not math.isfinite(v):
                        raise ValueError(f"joint {name!r}: target {value!r} is not finite")
                    v = lo if v < lo else hi
                    self.clipped[name] += 1
                tgt[i] = v
            return
        arr = np.asarray(targets, dtype=np.float64)
        if arr.shape != (N_JOINTS,):
            raise ValueError(f"expected {N_JOINTS} joint targets, got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            bad = JOINTS[int(np.flatnonzero(~np.isfinite(arr))[0])]
            raise ValueError(f"joint {bad!r}: target is not finite")
        clipped = np.clip(arr, LOW, HIGH)
        if not np.array_equal(arr, clipped):
            for j in np.flatnonzero(arr != clipped).tolist():
                self.clipped[JOINTS[j]] += 1
        self._targets = clipped.tolist()

    def advance(self, dt: float) -> None:
        """Move every angle towards its target by at most ``max_speed * dt``."""
        m = self.max_speed * dt
        lo = -m
        # A new list: the readings of the previous tick may still hold the old one.
        self._angles = [
            a + (lo if t - a < lo else (m if t - a > m else t - a))
            for a, t in zip(self._angles, self._targets, strict=True)
        ]
        self._stance = None

    def angle_list(self) -> list[float]:
        """The measured angles as floats in :data:`JOINTS` order (the body and the sensor
        frame read the same list; do not change it)."""
        return self._angles

    def stance(self) -> Stance:
        """The legs' forward kinematics of the measured angles, worked out once per change
        (see :func:`~taskhier.domains.soccer.nao.kinematics.stance_of`)."""
        stance = self._stance
        if stance is None:
            stance = self._stance = stance_of(self._angles)
        return stance

    def readings(self) -> JointReadings:
        """The measured angles as a sensor frame carries them: by name, with their leg
        kinematics if the body already worked them out this tick."""
        return JointReadings(self._angles, self._stance)

    def angle(self, name: str) -> float:
        """The measured angle of joint ``name``."""
        return self._angles[joint_index(name)]

    def as_dict(self) -> dict[str, float]:
        """Measured angles by joint name."""
        return dict(zip(JOINTS, self._angles, strict=True))

    @staticmethod
    def _as_array(pose: Mapping[str, float] | npt.ArrayLike, base: FloatArray) -> FloatArray:
        if isinstance(pose, Mapping):
            out = base.copy()
            for name, value in pose.items():
                out[joint_index(name)] = float(value)
        else:
            out = np.array(pose, dtype=np.float64)
            if out.shape != (N_JOINTS,):
                raise ValueError(f"expected {N_JOINTS} joint angles, got shape {out.shape}")
        if not np.all(np.isfinite(out)):
            raise ValueError("joint angles must be finite")
        return out
