"""A Kalman filter over the ball in the robot frame: mean and covariance as a module's memory.

State ``(x, y, vx, vy)``: the ball's position relative to the robot (x ahead, y left) and its
ground velocity expressed in the robot's axes, with a 4 × 4 covariance ``P``.

* Rolling: constant velocity with rolling friction. The mean slows by a constant deceleration
  (``friction``, 0.4 m/s² like the simulated carpet) and stops exactly, never reversing. The
  covariance is propagated with the constant-velocity Jacobian. That is the exact Jacobian
  along the direction of motion (a constant deceleration does not depend on the speed) and
  errs on the large side across it. Process noise is white acceleration with spectral
  density ``acceleration_noise`` (m²/s³).
* Robot motion: the odometry ``(forward, left, turn)`` of the tick, scaled by ``slip``, moves
  the origin by ``(forward, left)`` and turns the axes by ``turn``:
  ``p' = R(-turn) (p - (forward, left))``, ``v' = R(-turn) v``. Odometry error adds position
  variance ``(odometry_noise[0] · step)²`` and a heading error of std
  ``odometry_noise[1] · |turn|``, propagated through the rotation.
* Sightings: ``(distance, bearing)`` become the point ``d (cos b, sin b)``, with covariance
  ``σ_d² = (distance_noise[0] + distance_noise[1] · d)²`` along the line of sight and
  ``(bearing_noise · d)²`` across it (polar noise linearised at the measurement). A sighting
  whose squared Mahalanobis distance from the prediction exceeds ``gate`` is rejected. After
  ``reinit_after`` rejections in a row the filter starts again from the sighting (the ball
  was kicked or moved). A sighting while the ball is lost also starts afresh.

The covariance is held as its ten distinct entries in plain floats, and the 4 × 4 algebra is
written out, so a predict costs a few microseconds (see ``benchmarks/perception_filters.py``).
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

__all__ = ["BallBlock", "BallEstimate", "BallTracker"]

BallBlock = Literal["lost", "far", "near", "kickable"]


class BallEstimate(NamedTuple):
    """An immutable snapshot of a tracker: a module state that a trace can keep."""

    x: float
    y: float
    vx: float
    vy: float
    variance: float
    age: float
    block: BallBlock

    @property
    def distance(self) -> float:
        """Distance to the ball (m)."""
        return math.hypot(self.x, self.y)

    @property
    def bearing(self) -> float:
        """Bearing of the ball (rad, left positive)."""
        return math.atan2(self.y, self.x)


_MIN_SIGMA = 1e-3
"""Floor (m) on each measurement sigma, so that a sighting at distance 0 stays invertible."""


class BallTracker:
    """Tracks one ball from noisy ``(distance, bearing)`` sightings and the robot's odometry.

    Call :meth:`predict` every tick and :meth:`update` for each ball sighting; read
    :attr:`position`, :attr:`velocity`, :attr:`variance` or the summary :meth:`block`.
    """

    __slots__ = (
        "_age",
        "_puu",
        "_puv",
        "_pvv",
        "_pxu",
        "_pxv",
        "_pxx",
        "_pxy",
        "_pyu",
        "_pyv",
        "_pyy",
        "_rejected",
        "_seen",
        "_vx",
        "_vy",
        "_x",
        "_y",
        "acceleration_noise",
        "bearing_noise",
        "distance_noise",
        "friction",
        "gate",
        "initial_speed",
        "lost_age",
        "lost_variance",
        "odometry_noise",
        "reinit_after",
    )

    def __init__(
        self,
        *,
        friction: float = 0.4,
        acceleration_noise: float = 0.1,
        distance_noise: tuple[float, float] = (0.02, 0.06),
        bearing_noise: float = math.radians(2.0),
        odometry_noise: tuple[float, float] = (0.05, 0.05),
        initial_speed: float = 1.0,
        gate: float = 13.8,
        reinit_after: int = 3,
        lost_variance: float = 0.5,
        lost_age: float = 3.0,
    ) -> None:
        """Set the model; the defaults match the simulator's vision noise and carpet.

        ``friction``: rolling deceleration (m/s²). ``acceleration_noise``: process noise
        density (m²/s³). ``distance_noise``: sigma = base + per metre × distance.
        ``bearing_noise``: sigma (rad). ``odometry_noise``: (fraction of the step, fraction of
        the turn) as sigmas. ``initial_speed``: velocity sigma (m/s) of a fresh track.
        ``gate``: chi-square bound (2 dof; 13.8 keeps 99.9 % of true sightings).
        ``reinit_after``: rejections in a row that restart the track. ``lost_variance`` (m²,
        trace of the position covariance) and ``lost_age`` (s since the last accepted
        sighting): beyond either, the ball is lost.
        """
        if friction < 0.0 or acceleration_noise < 0.0 or initial_speed < 0.0:
            raise ValueError("friction, acceleration_noise and initial_speed must be >= 0")
        if gate <= 0.0 or reinit_after < 1 or lost_variance <= 0.0 or lost_age <= 0.0:
            raise ValueError("gate, reinit_after, lost_variance and lost_age must be positive")
        self.friction = float(friction)
        self.acceleration_noise = float(acceleration_noise)
        self.distance_noise = (float(distance_noise[0]), float(distance_noise[1]))
        self.bearing_noise = float(bearing_noise)
        self.odometry_noise = (float(odometry_noise[0]), float(odometry_noise[1]))
        self.initial_speed = float(initial_speed)
        self.gate = float(gate)
        self.reinit_after = int(reinit_after)
        self.lost_variance = float(lost_variance)
        self.lost_age = float(lost_age)
        self.reset()

    def reset(self) -> None:
        """Forget the ball: never seen, no estimate."""
        self._seen = False
        self._age = math.inf
        self._rejected = 0
        self._x = self._y = self._vx = self._vy = 0.0
        self._pxx = self._pxy = self._pyy = 0.0
        self._pxu = self._pxv = self._pyu = self._pyv = 0.0
        self._puu = self._puv = self._pvv = 0.0

    # ------------------------------------------------------------------ prediction
    def predict(
        self,
        dt: float,
        odometry: tuple[float, float, float] = (0.0, 0.0, 0.0),
        slip: float = 0.9,
    ) -> None:
        """Roll the ball on for ``dt`` s, then move the frame by ``slip`` × ``odometry``."""
        if not self._seen:
            return
        self._age += dt
        self._roll(dt)
        forward, left, turn = odometry
        if forward or left or turn:
            self._move(forward * slip, left * slip, turn * slip)

    def _roll(self, dt: float) -> None:
        vx, vy = self._vx, self._vy
        speed = math.hypot(vx, vy)
        if speed > 0.0:
            a = self.friction
            if a * dt >= speed:
                scale = 0.5 * speed / a
                self._vx = self._vy = 0.0
            else:
                scale = dt - 0.5 * a * dt * dt / speed
                slow = 1.0 - a * dt / speed
                self._vx = vx * slow
                self._vy = vy * slow
            self._x += vx * scale
            self._y += vy * scale
        puv = self._puv
        pxu, pyv = self._pxu, self._pyv
        self._pxx += dt * (2.0 * pxu + dt * self._puu)
        self._pyy += dt * (2.0 * pyv + dt * self._pvv)
        self._pxy += dt * (self._pxv + self._pyu + dt * puv)
        self._pxu = pxu + dt * self._puu
        self._pxv += dt * puv
        self._pyu += dt * puv
        self._pyv = pyv + dt * self._pvv
        q = self.acceleration_noise
        if q:
            q1 = q * dt
            q2 = 0.5 * q1 * dt
            q3 = q2 * dt / 1.5
            self._pxx += q3
            self._pyy += q3
            self._pxu += q2
            self._pyv += q2
            self._puu += q1
            self._pvv += q1

    def _move(self, forward: float, left: float, turn: float) -> None:
        """Re-express the state in the robot's new frame, adding the odometry's error."""
        self._x -= forward
        self._y -= left
        step_sigma = self.odometry_noise[0] * math.hypot(forward, left)
        step_var = step_sigma * step_sigma
        self._pxx += step_var
        self._pyy += step_var
        if not turn:
            return
        c = math.cos(turn)
        s = math.sin(turn)
        x, y, vx, vy = self._x, self._y, self._vx, self._vy
        x, y = c * x + s * y, c * y - s * x
        vx, vy = c * vx + s * vy, c * vy - s * vx
        self._x, self._y, self._vx, self._vy = x, y, vx, vy
        self._pxx, self._pxy, self._pyy = _rotate_symmetric(c, s, self._pxx, self._pxy, self._pyy)
        self._puu, self._puv, self._pvv = _rotate_symmetric(c, s, self._puu, self._puv, self._pvv)
        self._pxu, self._pxv, self._pyu, self._pyv = _rotate_block(
            c, s, self._pxu, self._pxv, self._pyu, self._pyv
        )
        turn_sigma = self.odometry_noise[1] * turn
        tv = turn_sigma * turn_sigma
        if tv:
            # The derivative of the rotated state with respect to the turn: (y, -x, vy, -vx).
            self._pxx += tv * y * y
            self._pxy -= tv * y * x
            self._pyy += tv * x * x
            self._pxu += tv * y * vy
            self._pxv -= tv * y * vx
            self._pyu -= tv * x * vy
            self._pyv += tv * x * vx
            self._puu += tv * vy * vy
            self._puv -= tv * vy * vx
            self._pvv += tv * vx * vx

    # ------------------------------------------------------------------ correction
    def update(self, distance: float, bearing: float) -> bool:
        """Fuse one sighting; False if the outlier gate rejected it."""
        c = math.cos(bearing)
        s = math.sin(bearing)
        zx = distance * c
        zy = distance * s
        base, per_metre = self.distance_noise
        radial = max(base + per_metre * distance, _MIN_SIGMA)
        lateral = max(self.bearing_noise * distance, _MIN_SIGMA)
        rr = radial * radial
        ll = lateral * lateral
        r00 = c * c * rr + s * s * ll
        r01 = c * s * (rr - ll)
        r11 = s * s * rr + c * c * ll
        if self.lost:
            self._start(zx, zy, r00, r01, r11)
            return True
        ex = zx - self._x
        ey = zy - self._y
        pxx, pxy, pyy = self._pxx, self._pxy, self._pyy
        s00 = pxx + r00
        s01 = pxy + r01
        s11 = pyy + r11
        det = s00 * s11 - s01 * s01
        w00 = s11 / det
        w01 = -s01 / det
        w11 = s00 / det
        if ex * (w00 * ex + w01 * ey) + ey * (w01 * ex + w11 * ey) > self.gate:
            self._rejected += 1
            if self._rejected >= self.reinit_after:
                self._start(zx, zy, r00, r01, r11)
            return False
        self._rejected = 0
        self._age = 0.0
        # Columns of P against the measured (x, y): a_i = P[i, x], b_i = P[i, y].
        pxu, pxv, pyu, pyv = self._pxu, self._pxv, self._pyu, self._pyv
        ax, ay, au, av = pxx, pxy, pxu, pxv
        bx, by, bu, bv = pxy, pyy, pyu, pyv
        # Gain rows K[i] = (a_i, b_i) S⁻¹.
        kx0, kx1 = w00 * ax + w01 * bx, w01 * ax + w11 * bx
        ky0, ky1 = w00 * ay + w01 * by, w01 * ay + w11 * by
        ku0, ku1 = w00 * au + w01 * bu, w01 * au + w11 * bu
        kv0, kv1 = w00 * av + w01 * bv, w01 * av + w11 * bv
        self._x += kx0 * ex + kx1 * ey
        self._y += ky0 * ex + ky1 * ey
        self._vx += ku0 * ex + ku1 * ey
        self._vy += kv0 * ex + kv1 * ey
        # P -= K (a, b)ᵀ, entry by entry.
        self._pxx = pxx - (kx0 * ax + kx1 * bx)
        self._pxy = pxy - (kx0 * ay + kx1 * by)
        self._pyy = pyy - (ky0 * ay + ky1 * by)
        self._pxu = pxu - (kx0 * au + kx1 * bu)
        self._pxv = pxv - (kx0 * av + kx1 * bv)
        self._pyu = pyu - (ky0 * au + ky1 * bu)
        self._pyv = pyv - (ky0 * av + ky1 * bv)
        self._puu -= ku0 * au + ku1 * bu
        self._puv -= ku0 * av + ku1 * bv
        self._pvv -= kv0 * av + kv1 * bv
        return True

    def _start(self, x: float, y: float, r00: float, r01: float, r11: float) -> None:
        """Begin a fresh track at a sighting, at rest with an uncertain velocity."""
        self._seen = True
        self._age = 0.0
        self._rejected = 0
        self._x, self._y, self._vx, self._vy = x, y, 0.0, 0.0
        self._pxx, self._pxy, self._pyy = r00, r01, r11
        self._pxu = self._pxv = self._pyu = self._pyv = 0.0
        speed_var = self.initial_speed * self.initial_speed
        self._puu = self._pvv = speed_var
        self._puv = 0.0

    # ------------------------------------------------------------------ views
    @property
    def seen(self) -> bool:
        """Whether any sighting was ever accepted (since the last reset)."""
        return self._seen

    @property
    def position(self) -> tuple[float, float]:
        """Estimated ball position (m) in the robot frame: (ahead, left)."""
        return (self._x, self._y)

    @property
    def velocity(self) -> tuple[float, float]:
        """Estimated ball ground velocity (m/s) in the robot's axes."""
        return (self._vx, self._vy)

    @property
    def variance(self) -> float:
        """Trace of the position covariance (m²); infinite before the first sighting."""
        return self._pxx + self._pyy if self._seen else math.inf

    @property
    def covariance(self) -> tuple[tuple[float, float, float, float], ...]:
        """The full 4 × 4 covariance over (x, y, vx, vy)."""
        return (
            (self._pxx, self._pxy, self._pxu, self._pxv),
            (self._pxy, self._pyy, self._pyu, self._pyv),
            (self._pxu, self._pyu, self._puu, self._puv),
            (self._pxv, self._pyv, self._puv, self._pvv),
        )

    @property
    def distance(self) -> float:
        """Estimated distance to the ball (m)."""
        return math.hypot(self._x, self._y)

    @property
    def bearing(self) -> float:
        """Estimated bearing of the ball (rad, left positive)."""
        return math.atan2(self._y, self._x)

    @property
    def age(self) -> float:
        """Seconds since the last accepted sighting (infinite if none)."""
        return self._age

    @property
    def lost(self) -> bool:
        """Never seen, not seen for ``lost_age`` s, or too uncertain (``lost_variance``)."""
        return (
            not self._seen
            or self._age >= self.lost_age
            or self._pxx + self._pyy >= self.lost_variance
        )

    def block(self, kick_distance: float = 0.25, near: float = 1.0) -> BallBlock:
        """The module's output: lost, far, near (within ``near`` m) or kickable (within
        ``kick_distance`` m and ahead of the robot)."""
        if self.lost:
            return "lost"
        distance = self.distance
        if distance <= kick_distance and self._x > 0.0:
            return "kickable"
        return "near" if distance <= near else "far"

    def estimate(self, kick_distance: float = 0.25, near: float = 1.0) -> BallEstimate:
        """A snapshot of the estimate and its :meth:`block`."""
        return BallEstimate(
            self._x,
            self._y,
            self._vx,
            self._vy,
            self.variance,
            self._age,
            self.block(kick_distance, near),
        )

    def __repr__(self) -> str:
        if not self._seen:
            return "<BallTracker unseen>"
        return (
            f"<BallTracker at ({self._x:.2f}, {self._y:.2f}) m moving ({self._vx:.2f}, "
            f"{self._vy:.2f}) m/s, variance {self.variance:.3g} m², age {self._age:.2f} s>"
        )


def _rotate_symmetric(c: float, s: float, a: float, b: float, d: float) -> tuple[float, ...]:
    """R [[a, b], [b, d]] Rᵀ for R = [[c, s], [-s, c]]: the entries (00, 01, 11)."""
    cc, ss, cs = c * c, s * s, c * s
    return (
        cc * a + 2.0 * cs * b + ss * d,
        cs * (d - a) + (cc - ss) * b,
        ss * a - 2.0 * cs * b + cc * d,
    )


def _rotate_block(
    c: float, s: float, m00: float, m01: float, m10: float, m11: float
) -> tuple[float, ...]:
    """R M Rᵀ for a general 2 × 2 M (the position-velocity cross covariance)."""
    a = c * m00 + s * m10
    b = c * m01 + s * m11
    e = c * m10 - s * m00
    f = c * m11 - s * m01
    return (a * c + b * s, b * c - a * s, e * c + f * s, f * c - e * s)
