"""One Nao's body, moved only by its joints: leg kinematics, stance, sway, foot sensors, falls.

The body is kinematic, not a physics engine. Every tick :meth:`RobotBody.step` advances the
joint servos (:meth:`JointState.advance`) and then works out where the legs have put the body.

**Legs.** Where the joints put the feet is the Nao's leg kinematics
(:mod:`~taskhier.domains.soccer.nao.kinematics`): planar sagittal chains hung beside the
pelvis, swung sideways by hip roll and yawed by the shared ``LHipYawPitch``; ankle pitch and
roll keep the soles flat, the torso stays upright, and the pelvis is lower when the legs are
bent.

**Stance.** The longer leg bears the weight; both legs do when their vertical extents differ
by less than 5 mm (:func:`~taskhier.domains.soccer.nao.support.load_share`). A weight-bearing
foot is meant to stay where it is on the ground, so when its position relative to the pelvis
changes, the pelvis moves the other way
(:func:`~taskhier.domains.soccer.nao.support.support_motion`): bending the stance hip walks
the body forward, its hip roll side-steps it, the yaw-pitch joint turns it. Two bearing feet
contribute in proportion to their load, so feet that slide against each other with the weight
shared (a shuffle) cancel out: **a leg motion that never lifts a foot moves the body almost
nowhere.** The feet do not grip perfectly: the body gets only ``slip`` (by default
:data:`~taskhier.domains.soccer.nao.sway.SLIP`, 0.9) of the motion a perfectly planted foot
would give, the rest is the foot sliding; rUNSWift's odometry was about 0.9 of the commanded
step for the same reason.

**Sway.** The centre of pressure (COP) on the ground is a damped second-order follower of the
pelvis's ground point (in both ground axes, in the world frame): a phenomenological stand-in
for the upper body rocking on compliant joints over the feet. Its natural period,
:data:`~taskhier.domains.soccer.nao.sway.SWAY_PERIOD` = 0.76 s, is one full left–right rock,
i.e. two steps of the rUNSWift 0.38 s step cycle, so hip-roll rocking in time with the walk is
resonantly amplified (×1/(2ζ) with damping ζ =
:data:`~taskhier.domains.soccer.nao.sway.SWAY_DAMPING`) and lags the pelvis by a quarter
rock; the walk is tuned to these numbers. Quasi-static motion leaves the COP under the pelvis.
Pushes and collisions below their fall thresholds kick the COP's velocity.

**Foot sensors.** The robot's weight (:data:`MASS` × g) is split between the bearing feet by
where the COP lies between them (all on the one foot in single support), and within a foot by
bilinear interpolation of the COP (in the foot's frame, clamped to the sensor rectangle) over
the four force sensors FL, FR, RL, RR; each reading is clamped to 0–:data:`FSR_MAX` N.

**Falls.** The robot falls when the COP is more than :data:`FALL_MARGIN` outside the support
polygon: the bearing foot's sole (:data:`SOLE_LENGTH` × :data:`SOLE_WIDTH`, centred
:data:`SOLE_CENTRE` from the ankle), or in double support the hull of both soles (computed
exactly for parallel feet, with the feet's mean yaw otherwise). It also falls when
:meth:`RobotBody.push` pushes with at least :data:`PUSH_FALL_FORCE` or :meth:`RobotBody.collide`
hits at :data:`COLLIDE_FALL_SPEED` or more. Which way it lands: after a COP fall, to the front
if the COP was ahead of the support's centre, else to the back; after a push or collision, to
the front if the push had a forward component relative to the heading, else to the back (a
robot knocked sideways is taken to roll onto one or the other). A fallen robot's ``fallen`` is
``"front"`` or ``"back"``; it no longer moves, whatever its joints do; its foot sensors read 0;
its IMU tilts to ±90° pitch over :data:`FALL_TIME`.

**Getting up.** The Nao's get-ups are keyframed joint trajectories
(:mod:`~taskhier.domains.soccer.nao.getup`). After landing, the body checks the *measured*
joint angles against the keyframes of the trajectory matching its fall, in order: keyframe k
counts as reached on the first tick when every joint except the two head joints (free for
looking around) is within :data:`GETUP_TOLERANCE` of it, and only after keyframe k − 1. Once
all are reached, the robot stands again (``fallen`` becomes ``None``) on the first tick when
(a) the joints are still within tolerance of the final keyframe and (b) at least
:data:`GETUP_MIN_FRACTION` of the trajectory's time from keyframe 1 to the last has passed
since keyframe 1 was reached. So only the matching trajectory, played through to its end,
stands the robot up, and never much sooner than the trajectory lasts; played so fast that the
servos (:data:`~taskhier.domains.soccer.nao.joints.MAX_SPEED`) lag its keyframes, or stopped
halfway, it does not. The robot stands where it fell. A walk generator in use before the fall
should be reset before walking again.
"""

from __future__ import annotations

import math
from typing import Final, Literal

import numpy as np

from taskhier.domains.soccer.nao.fall import FallSide
from taskhier.domains.soccer.nao.getup import GETUP_BACK, GETUP_FRONT
from taskhier.domains.soccer.nao.joints import HIGH, JOINTS, LOW, FloatArray
from taskhier.domains.soccer.nao.keyframes import Keyframes
from taskhier.domains.soccer.nao.kinematics import HIP_OFFSET_Y, LEG_LENGTH, Leg
from taskhier.domains.soccer.nao.support import load_share, support_motion
from taskhier.domains.soccer.nao.sway import SLIP, SWAY_DAMPING, SWAY_OMEGA
from taskhier.domains.soccer.sim.joints import JointState

# --- geometry -----------------------------------------------------------------------------

SOLE_LENGTH: Final = 0.16
SOLE_WIDTH: Final = 0.088
#: Sole centre relative to the ankle, left foot (forward, outward); the right mirrors y.
SOLE_CENTRE: Final = (0.025, 0.006)

#: Force sensor positions in the left foot's ankle frame; the right foot mirrors y.
FSR_LEFT: Final[dict[str, tuple[float, float]]] = {
    "FL": (0.07025, 0.0299),
    "FR": (0.07025, -0.0231),
    "RL": (-0.03025, 0.0299),
    "RR": (-0.02965, -0.0191),
}
FSR_RIGHT: Final[dict[str, tuple[float, float]]] = {
    "FL": (0.07025, 0.0231),
    "FR": (0.07025, -0.0299),
    "RL": (-0.02965, 0.0191),
    "RR": (-0.03025, -0.0299),
}
FSR_NAMES: Final = ("FL", "FR", "RL", "RR")
FSR_MAX: Final = 25.0

# --- dynamics -----------------------------------------------------------------------------

G: Final = 9.81
MASS: Final = 4.5
WEIGHT: Final = MASS * G
FALL_MARGIN: Final = 0.005
FALL_TIME: Final = 0.5
PUSH_FALL_FORCE: Final = 25.0
#: COP velocity kick (m/s) of a push just below :data:`PUSH_FALL_FORCE`, scaled linearly.
PUSH_KICK: Final = 0.25
#: Closing speed (m/s, of the bodies' walking motion) from which a collision fells a robot:
#: two robots meeting head-on at full walking speed (0.13 m/s each) fall, one walking into
#: a standing robot does not.
COLLIDE_FALL_SPEED: Final = 0.22
#: COP velocity kick per m/s of collision speed below :data:`COLLIDE_FALL_SPEED`.
COLLIDE_KICK: Final = 0.5
GETUP_TOLERANCE: Final = 0.15
GETUP_MIN_FRACTION: Final = 0.8

#: World ``(x, y, yaw)`` of the left and the right foot.
FeetPoses = tuple[tuple[float, float, float], tuple[float, float, float]]

_W2: Final = SWAY_OMEGA * SWAY_OMEGA
_Z2W: Final = 2.0 * SWAY_DAMPING * SWAY_OMEGA
_NO_FORCE: Final = (0.0, 0.0, 0.0, 0.0)

_HALF_X: Final = SOLE_LENGTH / 2.0 + FALL_MARGIN
_HALF_Y: Final = SOLE_WIDTH / 2.0 + FALL_MARGIN


# --- get-up check ------------------------------------------------------------------------

#: The joints the get-up check looks at: all but HeadYaw and HeadPitch.
_GETUP_JOINTS: Final = slice(2, None)


def _frames_array(frames: Keyframes) -> tuple[list[float], list[FloatArray]]:
    times = [t for t, _ in frames]
    poses = []
    for _, pose in frames:
        arr = np.array([pose[n] for n in JOINTS], dtype=np.float64)
        poses.append(np.clip(arr, LOW, HIGH)[_GETUP_JOINTS].copy())
    return times, poses


_GETUP_ARRAYS: Final = {"front": _frames_array(GETUP_FRONT), "back": _frames_array(GETUP_BACK)}


# --- the body -----------------------------------------------------------------------------


def _clip_slab(lo: float, hi: float, p: float, d: float, half: float) -> tuple[float, float]:
    """Narrow the parameter interval [lo, hi] of the segment p + t·d to where |p + t·d| lies
    within `half` (one axis of a segment–rectangle test); an empty interval has hi < lo."""
    if abs(d) < 1e-12:
        return (lo, hi) if abs(p) <= half else (lo, -1.0)
    a1, a2 = (p - half) / d, (p + half) / d
    if a1 > a2:
        a1, a2 = a2, a1
    return (a1 if a1 > lo else lo), (a2 if a2 < hi else hi)


def _fsr_grid(pos: dict[str, tuple[float, float]]) -> tuple[float, ...]:
    """The numbers :func:`_readings` interpolates with, for one foot's sensors:
    the rear row's x and the rows' spacing, then each row's right sensor's y and width."""
    fl, fr, rl, rr = pos["FL"], pos["FR"], pos["RL"], pos["RR"]
    x_front = 0.5 * (fl[0] + fr[0])
    x_rear = 0.5 * (rl[0] + rr[0])
    return x_rear, x_front - x_rear, fr[1], fl[1] - fr[1], rr[1], rl[1] - rr[1]


_FSR_GRID_LEFT: Final = _fsr_grid(FSR_LEFT)
_FSR_GRID_RIGHT: Final = _fsr_grid(FSR_RIGHT)


def _foot_trig(left_yaw: float, right_yaw: float) -> tuple[float, float, float, float]:
    """Cosine and sine of the left and the right foot's world yaw: the support test and the
    foot sensors turn into both feet's frames each tick."""
    return math.cos(left_yaw), math.sin(left_yaw), math.cos(right_yaw), math.sin(right_yaw)


def _readings(
    load: float, dx: float, dy: float, c: float, s: float, grid: tuple[float, ...]
) -> tuple[float, float, float, float]:
    """One foot's four force readings for ``load`` N with the COP ``(dx, dy)`` from its ankle
    in the world frame, the foot yawed by ``atan2(s, c)``: the COP in the foot's frame
    (clamped to the sensor rectangle) interpolated bilinearly over the sensors of ``grid``."""
    if load <= 0.0:
        return _NO_FORCE
    px = c * dx + s * dy
    py = -s * dx + c * dy
    x_rear, x_span, fr_y, front_span, rr_y, rear_span = grid
    u = (px - x_rear) / x_span
    u = u if u > 0.0 else 0.0
    u = u if u < 1.0 else 1.0
    vf = (py - fr_y) / front_span
    vf = vf if vf > 0.0 else 0.0
    vf = vf if vf < 1.0 else 1.0
    vr = (py - rr_y) / rear_span
    vr = vr if vr > 0.0 else 0.0
    vr = vr if vr < 1.0 else 1.0
    fl = load * (u * vf)
    fr = load * (u * (1.0 - vf))
    rl = load * ((1.0 - u) * vr)
    rr = load * ((1.0 - u) * (1.0 - vr))
    fl = fl if fl > 0.0 else 0.0
    fr = fr if fr > 0.0 else 0.0
    rl = rl if rl > 0.0 else 0.0
    rr = rr if rr > 0.0 else 0.0
    return (
        fl if fl < FSR_MAX else FSR_MAX,
        fr if fr < FSR_MAX else FSR_MAX,
        rl if rl < FSR_MAX else FSR_MAX,
        rr if rr < FSR_MAX else FSR_MAX,
    )


def _unit(v: float) -> float:
    """``min(1.0, max(0.0, v))`` without the two calls (the same result, NaN included)."""
    v = v if v > 0.0 else 0.0
    return v if v < 1.0 else 1.0


class RobotBody:
    """A Nao's body on the field at ``(x, y)`` with heading ``theta`` (world frame).

    Drive it with :meth:`step` once per tick (10 ms in the simulator). Public state, to read:
    ``x``, ``y``, ``theta`` (pelvis ground point and heading), ``height`` (pelvis height),
    ``fallen`` (``None``, ``"front"`` or ``"back"``), ``fall_cause`` (``"cop"``, ``"push"``,
    ``"collision"``, ``"forced"`` or ``None``), ``load_left`` (share of the weight on the left
    foot by leg length, 0–1), ``time`` (s of simulated time).
    """

    __slots__ = (
        "_acc_x",
        "_acc_y",
        "_cop_vx",
        "_cop_vy",
        "_fall_t",
        "_feet",
        "_feet_key",
        "_foot_trig",
        "_getup_k",
        "_getup_t1",
        "_prev",
        "cop_x",
        "cop_y",
        "fall_cause",
        "fallen",
        "height",
        "load_left",
        "slip",
        "theta",
        "time",
        "x",
        "y",
    )

    def __init__(self, x: float = 0.0, y: float = 0.0, theta: float = 0.0, *, slip: float = SLIP):
        if not 0.0 <= slip <= 1.0:
            raise ValueError(f"slip must be in [0, 1], got {slip!r}")
        self.slip = float(slip)
        self.time = 0.0
        self.x = 0.0
        self.y = 0.0
        self.theta = 0.0
        self.height = LEG_LENGTH
        self.fallen: FallSide | None = None
        self.fall_cause: str | None = None
        self.load_left = 0.5
        self.cop_x = 0.0
        self.cop_y = 0.0
        self._cop_vx = 0.0
        self._cop_vy = 0.0
        self._acc_x = 0.0
        self._acc_y = 0.0
        self._prev: tuple[float, float, float, float, float, float] | None = None
        self._feet: FeetPoses = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        self._feet_key: tuple[float, float, float, object] | None = None
        self._foot_trig = (1.0, 0.0, 1.0, 0.0)
        self._fall_t = 0.0
        self._getup_k = 0
        self._getup_t1 = 0.0
        self.place(x, y, theta)

    # -- placement and fault injection ----------------------------------------------------

    def place(self, x: float, y: float, theta: float) -> None:
        """Put the robot, standing and at rest, at ``(x, y, theta)`` (e.g. after a penalty)."""
        self.x = float(x)
        self.y = float(y)
        self.theta = float(theta)
        self.fallen = None
        self.fall_cause = None
        self._reset_sway()

    def slide(self, dx: float, dy: float) -> None:
        """Move the whole standing robot by ``(dx, dy)`` on the carpet, its centre of pressure
        with it (a contact pushing it aside, not a push that unbalances it)."""
        self.x += dx
        self.y += dy
        self.cop_x += dx
        self.cop_y += dy

    def carry(self, x: float, y: float, theta: float) -> None:
        """Lift the robot as it is and put it down at ``(x, y, theta)``: posture, balance
        and gait unchanged (its centre of pressure and sway carried along rigidly), as a
        referee moves a robot that was walking."""
        turn = float(theta) - self.theta
        c, s = math.cos(turn), math.sin(turn)
        rx, ry = self.cop_x - self.x, self.cop_y - self.y
        self.cop_x = float(x) + c * rx - s * ry
        self.cop_y = float(y) + s * rx + c * ry
        self._cop_vx, self._cop_vy = (
            c * self._cop_vx - s * self._cop_vy,
            s * self._cop_vx + c * self._cop_vy,
        )
        self.x, self.y, self.theta = float(x), float(y), math.remainder(float(theta), 2 * math.pi)

    def fall(self, side: FallSide, cause: str = "forced") -> None:
        """Knock the robot over to ``side`` at once (no effect if it is already down)."""
        if side not in ("front", "back"):
            raise ValueError(f"side must be 'front' or 'back', got {side!r}")
        if self.fallen is not None:
            return
        self.fallen = side
        self.fall_cause = cause
        self._fall_t = 0.0
        self._getup_k = 0
        self._getup_t1 = 0.0
        self._cop_vx = self._cop_vy = 0.0
        self._acc_x = self._acc_y = 0.0

    def push(self, force_newton: float, direction: float) -> bool:
        """Push with ``force_newton`` towards world angle ``direction`` (rad); True if it fell.

        At :data:`PUSH_FALL_FORCE` or more the robot falls: to the front when the push has a
        forward component relative to its heading, otherwise to the back. A weaker push kicks
        the COP (up to :data:`PUSH_KICK` m/s), which can still topple a robot on one foot.
        """
        return self._impact(
            float(force_newton) / PUSH_FALL_FORCE, PUSH_KICK, float(direction), "push"
        )

    def collide(self, relative_speed: float, direction: float | None = None) -> bool:
        """A collision at ``relative_speed`` (m/s) pushing towards world angle ``direction``.

        ``direction`` defaults to straight backwards (the robot ran into something). At
        :data:`COLLIDE_FALL_SPEED` or more the robot falls (front/back as for :meth:`push`);
        below, the COP is kicked by :data:`COLLIDE_KICK` × speed. True if it fell.
        """
        d = self.theta + math.pi if direction is None else float(direction)
        speed = abs(float(relative_speed))
        return self._impact(
            speed / COLLIDE_FALL_SPEED, COLLIDE_KICK * COLLIDE_FALL_SPEED, d, "collision"
        )

    def _impact(self, ratio: float, kick: float, direction: float, cause: str) -> bool:
        if self.fallen is not None:
            return False
        if ratio >= 1.0:
            forward = math.cos(direction - self.theta)
            self.fall("front" if forward > 1e-9 else "back", cause)
            return True
        if ratio > 0.0:
            self._cop_vx += ratio * kick * math.cos(direction)
            self._cop_vy += ratio * kick * math.sin(direction)
        return False

    # -- simulation -----------------------------------------------------------------------

    def step(self, dt: float, joints: JointState) -> None:
        """Advance ``joints`` by ``dt`` and move the body by what its legs did."""
        joints.advance(dt)
        self.time += dt
        if self.fallen is not None:
            self._step_fallen(dt, joints.angles)
            return
        stance = joints.stance()
        lx, ly, lyaw, rx, ry, ryaw, lh, rh = stance
        wl = load_share(lh, rh)
        self.load_left = wl
        self.height = wl * lh + (1.0 - wl) * rh

        th = self.theta
        prev = self._prev
        if prev is not None:
            fwd, left, dth = support_motion(prev, stance, wl)
            c = math.cos(th)
            s = math.sin(th)
            k = self.slip
            self.x += k * (c * fwd - s * left)
            self.y += k * (s * fwd + c * left)
            th += k * dth
            if th > math.pi:
                th -= 2.0 * math.pi
            elif th < -math.pi:
                th += 2.0 * math.pi
            self.theta = th
        prev = self._prev = stance[:6]
        # Where the feet are now: worked out here once, for the support test below and for
        # everything that asks later in the tick (the world, the ball, the foot sensors).
        x = self.x
        y = self.y
        c = math.cos(th)
        s = math.sin(th)
        left_foot = (x + c * lx - s * ly, y + s * lx + c * ly, th + lyaw)
        right_foot = (x + c * rx - s * ry, y + s * rx + c * ry, th + ryaw)
        self._feet = (left_foot, right_foot)
        self._feet_key = (x, y, th, prev)
        trig = self._foot_trig = _foot_trig(left_foot[2], right_foot[2])

        # COP: damped second-order follower of the pelvis ground point.
        ax = _W2 * (x - self.cop_x) - _Z2W * self._cop_vx
        ay = _W2 * (y - self.cop_y) - _Z2W * self._cop_vy
        self._cop_vx += ax * dt
        self._cop_vy += ay * dt
        self.cop_x += self._cop_vx * dt
        self.cop_y += self._cop_vy * dt
        self._acc_x = ax
        self._acc_y = ay

        side = self._outside_support(c, s, left_foot, right_foot, trig, wl)
        if side is not None:
            self.fall(side, "cop")

    def _outside_support(
        self,
        c: float,
        s: float,
        left_foot: tuple[float, float, float],
        right_foot: tuple[float, float, float],
        trig: tuple[float, float, float, float],
        wl: float,
    ) -> FallSide | None:
        """``None`` if the COP is inside the support polygon (+ margin), else the fall side;
        ``c``, ``s``: the heading's cosine and sine; ``trig``: the feet's (:func:`_foot_trig`)."""
        cx0, cy0 = SOLE_CENTRE
        cl, sl, cr, sr = trig
        if wl >= 1.0 or wl <= 0.0:
            # One sole: the segment below is a point, and the slab tests come down to this.
            if wl >= 1.0:
                px = self.cop_x - (left_foot[0] + cl * cx0 - sl * cy0)
                py = self.cop_y - (left_foot[1] + sl * cx0 + cl * cy0)
                cy_, sy_ = cl, sl
            else:
                px = self.cop_x - (right_foot[0] + cr * cx0 + sr * cy0)
                py = self.cop_y - (right_foot[1] + sr * cx0 - cr * cy0)
                cy_, sy_ = cr, sr
            u = cy_ * px + sy_ * py
            v = -sy_ * px + cy_ * py
            if abs(u) <= _HALF_X and abs(v) <= _HALF_Y:
                return None
            return "front" if u > 0.0 else "back"
        lcx = left_foot[0] + cl * cx0 - sl * cy0
        lcy = left_foot[1] + sl * cx0 + cl * cy0
        ax = right_foot[0] + cr * cx0 + sr * cy0
        ay = right_foot[1] + sr * cx0 - cr * cy0
        ex = lcx - ax
        ey = lcy - ay
        px = self.cop_x - ax
        py = self.cop_y - ay
        u = c * px + s * py
        v = -s * px + c * py
        du = c * ex + s * ey
        dv = -s * ex + c * ey
        # Is there a point of the segment [0, (du, dv)] within the (inflated) sole of the COP?
        lo, hi = _clip_slab(0.0, 1.0, u, du, _HALF_X)
        lo, hi = _clip_slab(lo, hi, v, dv, _HALF_Y)
        if lo <= hi:
            return None
        return "front" if u - 0.5 * du > 0.0 else "back"

    def _step_fallen(self, dt: float, angles: FloatArray) -> None:
        self._fall_t += dt
        if self._fall_t < FALL_TIME:
            return
        assert self.fallen is not None
        times, poses = _GETUP_ARRAYS[self.fallen]
        body = angles[_GETUP_JOINTS]
        k = self._getup_k
        if k < len(poses):
            if float(np.max(np.abs(body - poses[k]))) <= GETUP_TOLERANCE:
                if k == 1:
                    self._getup_t1 = self.time
                self._getup_k = k + 1
            return
        if float(np.max(np.abs(body - poses[-1]))) > GETUP_TOLERANCE:
            return
        if self.time - self._getup_t1 >= GETUP_MIN_FRACTION * (times[-1] - times[1]) - 1e-9:
            self.fallen = None
            self.fall_cause = None
            self._reset_sway()

    def _reset_sway(self) -> None:
        self._prev = None
        self.cop_x = self.x
        self.cop_y = self.y
        self._cop_vx = self._cop_vy = 0.0
        self._acc_x = self._acc_y = 0.0
        self._getup_k = 0

    # -- sensing --------------------------------------------------------------------------

    @property
    def getup_progress(self) -> int:
        """How many keyframes of the matching get-up trajectory have been reached (0 if up)."""
        return self._getup_k if self.fallen is not None else 0

    @property
    def support(self) -> Literal["L", "R", "both"] | None:
        """Which foot bears the weight (as of the last step); ``None`` when fallen."""
        if self.fallen is not None:
            return None
        if self.load_left >= 1.0:
            return "L"
        if self.load_left <= 0.0:
            return "R"
        return "both"

    @property
    def cop(self) -> tuple[float, float]:
        """The centre of pressure in the world frame."""
        return self.cop_x, self.cop_y

    def foot_pose(self, leg: Leg) -> tuple[float, float, float]:
        """World ``(x, y, yaw)`` of a foot's ankle ground point (as of the last step)."""
        if leg == "L":
            return self.feet()[0]
        if leg == "R":
            return self.feet()[1]
        raise ValueError(f"leg must be 'L' or 'R', got {leg!r}")

    def feet(self) -> FeetPoses:
        """:meth:`foot_pose` of the left and the right foot, worked out once per body pose
        and stance (the world, the ball and the foot sensors all ask each tick)."""
        x, y, theta, prev = self.x, self.y, self.theta, self._prev
        key = self._feet_key
        if key is not None and key[3] is prev and key[0] == x and key[1] == y and key[2] == theta:
            return self._feet
        if prev is None:
            prev = (0.0, HIP_OFFSET_Y, 0.0, 0.0, -HIP_OFFSET_Y, 0.0)
        c = math.cos(theta)
        s = math.sin(theta)
        lx, ly, lyaw, rx, ry, ryaw = prev
        feet = (
            (x + c * lx - s * ly, y + s * lx + c * ly, theta + lyaw),
            (x + c * rx - s * ry, y + s * rx + c * ry, theta + ryaw),
        )
        self._feet_key = (x, y, theta, self._prev)
        self._feet = feet
        self._foot_trig = _foot_trig(feet[0][2], feet[1][2])
        return feet

    def cop_relative(self, leg: Leg) -> tuple[float, float]:
        """The COP in a foot's ankle frame: ``(forward, left)``."""
        fx, fy, fyaw = self.foot_pose(leg)
        dx = self.cop_x - fx
        dy = self.cop_y - fy
        c = math.cos(fyaw)
        s = math.sin(fyaw)
        return c * dx + s * dy, -s * dx + c * dy

    def foot_loads(self) -> tuple[float, float]:
        """Weight (N) on the left and the right foot; (0, 0) when fallen."""
        if self.fallen is not None:
            return 0.0, 0.0
        wl = self.load_left
        if 0.0 < wl < 1.0:
            lx, ly, _ = self.foot_pose("L")
            rx, ry, _ = self.foot_pose("R")
            ex = lx - rx
            ey = ly - ry
            n = ex * ex + ey * ey
            lam = 0.5 if n <= 0.0 else ((self.cop_x - rx) * ex + (self.cop_y - ry) * ey) / n
            wl = _unit(lam)
        return WEIGHT * wl, WEIGHT * (1.0 - wl)

    def foot_sensors(self) -> dict[str, tuple[float, float, float, float]]:
        """Force sensor readings (N): ``{"L": (FL, FR, RL, RR), "R": (FL, FR, RL, RR)}``."""
        if self.fallen is not None:
            return {"L": _NO_FORCE, "R": _NO_FORCE}
        (lx, ly, _), (rx, ry, _) = self.feet()
        cl, sl, cr, sr = self._foot_trig
        cop_x = self.cop_x
        cop_y = self.cop_y
        wl = self.load_left
        if 0.0 < wl < 1.0:  # as foot_loads() splits the weight
            ex = lx - rx
            ey = ly - ry
            n = ex * ex + ey * ey
            lam = 0.5 if n <= 0.0 else ((cop_x - rx) * ex + (cop_y - ry) * ey) / n
            wl = _unit(lam)
        return {
            "L": _readings(WEIGHT * wl, cop_x - lx, cop_y - ly, cl, sl, _FSR_GRID_LEFT),
            "R": _readings(WEIGHT * (1.0 - wl), cop_x - rx, cop_y - ry, cr, sr, _FSR_GRID_RIGHT),
        }

    def imu(self) -> tuple[float, float, float, float, float]:
        """``(roll, pitch, acc_x, acc_y, acc_z)``: torso angles (rad) and accelerometer (m/s²).

        Pitch is positive leaning forwards, roll positive leaning right; the accelerometer
        reads specific force in the torso frame (upright and still: (0, 0, +g)). Upright, the
        torso does not tilt and the horizontal readings are the swaying mass's acceleration;
        falling, the pitch goes to ±π/2 over :data:`FALL_TIME` (face down: acc_x = −g).
        """
        if self.fallen is not None:
            f = min(1.0, self._fall_t / FALL_TIME)
            pitch = 0.5 * math.pi * f * f * (1.0 if self.fallen == "front" else -1.0)
            return 0.0, pitch, -G * math.sin(pitch), 0.0, G * math.cos(pitch)
        c = math.cos(self.theta)
        s = math.sin(self.theta)
        ax, ay = self._acc_x, self._acc_y
        return 0.0, 0.0, c * ax + s * ay, -s * ax + c * ay, G
