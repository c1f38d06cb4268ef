"""A particle filter over the robot's field pose ``(x, y, θ)`` from landmark sightings.

* Motion: :meth:`Localiser.predict` adds each tick's odometry (scaled by ``slip``) to a
  pending rigid motion in plain floats. The particles move once, just before the next
  measurement, by that motion plus noise. The noise is a random walk in the distance
  walked and the angle turned: translation variance ``translation_noise`` m² per metre on
  each axis, heading variance ``rotation_noise`` rad² per radian turned plus ``drift_noise``
  rad² per metre walked. Variances add over steps, so the result does not depend on how
  often the particles are moved.
* Measurement: each sighting of a known landmark (``kind`` and ``ident`` in ``landmarks``)
  is scored against every particle's predicted distance and bearing. The sigmas follow the
  vision model (``distance_noise[0] + distance_noise[1] · d``, ``bearing_noise``), widened
  by ``inflation``: a finite particle set needs a likelihood a little broader than the
  sensor. Weights multiply up between resamplings.
* Resampling: systematic (low variance), when the effective sample size falls below
  ``resample_below`` · N, followed by a small jitter (``roughening``) against collapse onto
  a few copies. Each resampling also replaces a fraction ``injection`` of the particles
  with poses drawn uniformly over ``bounds``.
* Sensor resetting (Lenser and Veloso, 2000), for kidnapping and a uniform start: the
  filter keeps a running mean of how well the belief predicted the sightings, in [0, 1]:
  the weighted mean of ``exp(-χ²/2)`` per sighting. When it drops below ``reset_quality``,
  up to ``max_reset`` of the particles are redrawn from the current sightings. Two posts
  fix the pose by triangulation; one post puts it on a circle round the post.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Literal, NamedTuple, Protocol

import numpy as np
import numpy.typing as npt

__all__ = [
    "HasGoalPosts",
    "Localiser",
    "LocaliserBlock",
    "Observation",
    "PoseEstimate",
    "field_bounds",
    "goal_post_landmarks",
]

LocaliserBlock = Literal["lost", "uncertain", "localised"]
FloatArray = npt.NDArray[np.float64]
Bounds = tuple[float, float, float, float]


class PoseEstimate(NamedTuple):
    """An immutable snapshot of a localiser: a module state that a trace can keep."""

    x: float
    y: float
    theta: float
    spread: float
    block: LocaliserBlock


class Observation(Protocol):
    """A sighting relative to the robot (the simulator's ``Sighting`` is one)."""

    @property
    def kind(self) -> str: ...
    @property
    def ident(self) -> str: ...
    @property
    def distance(self) -> float: ...
    @property
    def bearing(self) -> float: ...


class HasGoalPosts(Protocol):
    """A field geometry with two goals, like ``FieldGeometry``."""

    @property
    def half_length(self) -> float: ...
    @property
    def half_width(self) -> float: ...
    def goal_posts(self, side: str) -> tuple[tuple[float, float], tuple[float, float]]: ...


def field_bounds(field: HasGoalPosts) -> Bounds:
    """The field within its lines, ``(x_min, x_max, y_min, y_max)``: where uniform poses go."""
    return (-field.half_length, field.half_length, -field.half_width, field.half_width)


def goal_post_landmarks(
    field: HasGoalPosts, sides: tuple[str, ...] = ("A", "B")
) -> dict[str, tuple[float, float]]:
    """The four posts as the simulator names them: ``"A0"`` … ``"B1"`` → field ``(x, y)``."""
    return {
        f"{side}{index}": (float(x), float(y))
        for side in sides
        for index, (x, y) in enumerate(field.goal_posts(side))
    }


class Localiser:
    """Where the robot stands on the field, as a weighted particle set.

    Feed it :meth:`predict` every tick and :meth:`update` on camera frames; read
    :attr:`pose`, :attr:`spread` or the summary :meth:`block`. ``n`` is the particle count.
    """

    _x: FloatArray
    _y: FloatArray
    _theta: FloatArray
    _w: FloatArray
    _pending: tuple[float, float, float, float, float]
    _quality: float

    def __init__(
        self,
        landmarks: Mapping[str, tuple[float, float]],
        bounds: Bounds,
        *,
        particles: int = 200,
        rng: np.random.Generator | int | None = None,
        kind: str = "post",
        distance_noise: tuple[float, float] = (0.02, 0.06),
        bearing_noise: float = math.radians(2.0),
        inflation: float = 1.5,
        translation_noise: float = 0.01,
        rotation_noise: float = 0.01,
        drift_noise: float = 0.005,
        resample_below: float = 0.5,
        roughening: tuple[float, float] = (0.02, 0.015),
        injection: float = 0.01,
        reset_quality: float = 0.2,
        max_reset: float = 0.5,
        quality_smoothing: float = 0.3,
        confident_spread: float = 0.3,
        confident_heading: float = 0.3,
        lost_spread: float = 1.0,
    ) -> None:
        """Set the model; the noise defaults match the simulator's vision.

        ``landmarks``: ident → field position. ``bounds``: ``(x_min, x_max, y_min, y_max)``
        for uniform poses. ``particles``: N. ``rng``: a Generator or a seed (deterministic
        runs). ``roughening``: jitter sigmas (m, rad) after resampling. ``injection``:
        fraction of uniform poses at each resampling. ``reset_quality``, ``max_reset`` and
        ``quality_smoothing``: sensor resetting (see the module notes). ``confident_spread``
        (m) and ``confident_heading`` (rad): :attr:`confident` below both.
        ``lost_spread`` (m): :meth:`block` is ``"lost"`` above it.
        """
        if not landmarks:
            raise ValueError("need at least one landmark")
        if particles < 2:
            raise ValueError("need at least 2 particles")
        x_min, x_max, y_min, y_max = bounds
        if not (x_min < x_max and y_min < y_max):
            raise ValueError(f"bounds must be (x_min, x_max, y_min, y_max), got {bounds!r}")
        if inflation <= 0.0:
            raise ValueError(f"inflation must be positive, got {inflation!r}")
        if not (0.0 < resample_below <= 1.0 and 0.0 < quality_smoothing <= 1.0):
            raise ValueError("resample_below and quality_smoothing must be in (0, 1]")
        if not (0.0 <= injection <= 1.0 and 0.0 <= max_reset <= 1.0):
            raise ValueError("injection and max_reset must be fractions in [0, 1]")
        self.landmarks = {ident: (float(x), float(y)) for ident, (x, y) in landmarks.items()}
        self.bounds: Bounds = (float(x_min), float(x_max), float(y_min), float(y_max))
        self.n = int(particles)
        self.rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self.kind = kind
        self.distance_noise = (float(distance_noise[0]), float(distance_noise[1]))
        self.bearing_noise = float(bearing_noise)
        self.inflation = float(inflation)
        self.translation_noise = float(translation_noise)
        self.rotation_noise = float(rotation_noise)
        self.drift_noise = float(drift_noise)
        self.resample_below = float(resample_below)
        self.roughening = (float(roughening[0]), float(roughening[1]))
        self.injection = float(injection)
        self.reset_quality = float(reset_quality)
        self.max_reset = float(max_reset)
        self._quality_smoothing = float(quality_smoothing)
        self.confident_spread = float(confident_spread)
        self.confident_heading = float(confident_heading)
        self.lost_spread = float(lost_spread)
        self.reset()

    # ------------------------------------------------------------------ belief
    def reset(
        self,
        pose: tuple[float, float, float] | None = None,
        spread: float = 0.2,
        heading_spread: float = 0.2,
    ) -> None:
        """Start around ``pose`` (Gaussian, sigmas ``spread`` m and ``heading_spread`` rad),
        or, without a pose, uniformly over ``bounds`` and all headings."""
        n = self.n
        rng = self.rng
        if pose is None:
            self._x, self._y, self._theta = self._uniform(n)
            self._quality = 0.0
        else:
            x, y, theta = pose
            self._x = x + spread * rng.standard_normal(n)
            self._y = y + spread * rng.standard_normal(n)
            self._theta = _wrap(theta + heading_spread * rng.standard_normal(n))
            self._quality = 1.0
        self._w = np.full(n, 1.0 / n)
        self._pending = (0.0, 0.0, 0.0, 0.0, 0.0)

    def _uniform(self, k: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        x_min, x_max, y_min, y_max = self.bounds
        rng = self.rng
        return (
            rng.uniform(x_min, x_max, k),
            rng.uniform(y_min, y_max, k),
            rng.uniform(-math.pi, math.pi, k),
        )

    # ------------------------------------------------------------------ motion
    def predict(self, odometry: tuple[float, float, float], slip: float = 0.9) -> None:
        """Add one tick's odometry ``(forward, left, turn)`` × ``slip`` to the pending motion."""
        forward, left, turn = odometry
        if not (forward or left or turn):
            return
        forward *= slip
        left *= slip
        turn *= slip
        dx, dy, dtheta, walked, turned = self._pending
        if dtheta:
            c = math.cos(dtheta)
            s = math.sin(dtheta)
            forward, left = c * forward - s * left, s * forward + c * left
        self._pending = (
            dx + forward,
            dy + left,
            dtheta + turn,
            walked + math.hypot(forward, left),
            turned + abs(turn),
        )

    def _apply_motion(self) -> None:
        """Move every particle by the pending motion, each with its own noise."""
        dx, dy, dtheta, walked, turned = self._pending
        if not (walked or turned):
            return
        self._pending = (0.0, 0.0, 0.0, 0.0, 0.0)
        noise = self.rng.standard_normal((3, self.n))
        step_sigma = math.sqrt(self.translation_noise * walked)
        turn_sigma = math.sqrt(self.rotation_noise * turned + self.drift_noise * walked)
        ddx = dx + step_sigma * noise[0]
        ddy = dy + step_sigma * noise[1]
        theta = self._theta
        c = np.cos(theta)
        s = np.sin(theta)
        self._x = self._x + c * ddx - s * ddy
        self._y = self._y + s * ddx + c * ddy
        # Headings are wrapped when resampled (sine and cosine do not mind meanwhile).
        self._theta = theta + dtheta + turn_sigma * noise[2]

    # ------------------------------------------------------------------ measurement
    def update(self, sightings: Iterable[Observation]) -> int:
        """Weigh the particles by the landmark sightings of one frame; how many were used."""
        rows = []
        for seen in sightings:
            if seen.kind != self.kind:
                continue
            where = self.landmarks.get(seen.ident)
            if where is not None:
                rows.append((where[0], where[1], float(seen.distance), float(seen.bearing)))
        if not rows:
            return 0
        self._apply_motion()
        obs = np.array(rows)
        lx, ly, measured, bearing = obs[:, 0:1], obs[:, 1:2], obs[:, 2:3], obs[:, 3:4]
        ex = lx - self._x
        ey = ly - self._y
        base, per_metre = self.distance_noise
        radial = (base + per_metre * measured) * self.inflation
        angular = self.bearing_noise * self.inflation
        chi2 = ((np.hypot(ex, ey) - measured) / radial) ** 2
        chi2 += (_wrap(bearing - np.arctan2(ey, ex) + self._theta) / angular) ** 2
        total = chi2.sum(axis=0)
        prior = self._w
        fit = float(prior @ np.exp(-0.5 * total / len(rows)))
        self._quality += self._quality_smoothing * (fit - self._quality)
        likelihood = np.exp(-0.5 * (total - total.min()))
        weights = prior * likelihood
        mass = weights.sum()
        self._w = weights / mass if mass > 0.0 else likelihood / likelihood.sum()
        shortfall = 1.0 - self._quality / self.reset_quality if self.reset_quality else 0.0
        resets = int(self.n * self.max_reset * min(1.0, max(0.0, shortfall)))
        if resets or self.effective_size < self.resample_below * self.n:
            self._resample(resets, obs)
        return len(rows)

    def resample(self) -> None:
        """Resample now (``update`` does it when needed): systematic, with jitter and the
        uniform injection; the weights become equal."""
        self._resample(0, None)

    def _resample(self, resets: int, obs: FloatArray | None) -> None:
        """Systematic resampling, jitter, then uniform and sensor-reset replacements."""
        n = self.n
        rng = self.rng
        cumulative = np.cumsum(self._w)
        cumulative[-1] = 1.0
        picks = np.searchsorted(cumulative, (rng.random() + np.arange(n)) / n)
        jitter_xy, jitter_theta = self.roughening
        noise = rng.standard_normal((3, n))
        x = self._x[picks] + jitter_xy * noise[0]
        y = self._y[picks] + jitter_xy * noise[1]
        theta = _wrap(self._theta[picks] + jitter_theta * noise[2])
        resets = min(resets, n) if obs is not None else 0
        uniform = min(round(self.injection * n), n - resets)
        if uniform + resets:
            slots = rng.choice(n, size=uniform + resets, replace=False)
            parts = [self._uniform(uniform)]
            if obs is not None and resets:
                parts.append(self._from_sightings(resets, obs))
            x[slots] = np.concatenate([p[0] for p in parts])
            y[slots] = np.concatenate([p[1] for p in parts])
            theta[slots] = np.concatenate([p[2] for p in parts])
        self._x, self._y, self._theta = x, y, theta
        self._w = np.full(n, 1.0 / n)

    def _from_sightings(self, k: int, obs: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``k`` poses that agree with this frame's sightings (with sampled sensor noise)."""
        rng = self.rng
        m = len(obs)
        first = rng.integers(m, size=k)
        base, per_metre = self.distance_noise
        distance = obs[:, 2][:, None] + (base + per_metre * obs[:, 2])[:, None] * (
            rng.standard_normal((m, k))
        )
        bearing = obs[:, 3][:, None] + self.bearing_noise * rng.standard_normal((m, k))
        columns = np.arange(k)
        rel_x = distance * np.cos(bearing)
        rel_y = distance * np.sin(bearing)
        ax, ay = rel_x[first, columns], rel_y[first, columns]
        lx1, ly1 = obs[first, 0], obs[first, 1]
        if m >= 2:
            second = (first + 1 + rng.integers(m - 1, size=k)) % m
            bx, by = rel_x[second, columns], rel_y[second, columns]
            lx2, ly2 = obs[second, 0], obs[second, 1]
            theta = np.arctan2(ly2 - ly1, lx2 - lx1) - np.arctan2(by - ay, bx - ax)
        else:
            theta = rng.uniform(-math.pi, math.pi, k)
        c = np.cos(theta)
        s = np.sin(theta)
        return lx1 - (c * ax - s * ay), ly1 - (s * ax + c * ay), _wrap(theta)

    # ------------------------------------------------------------------ views
    @property
    def quality(self) -> float:
        """How well the belief has been predicting the sightings lately, in [0, 1]: a running
        mean of the weighted ``exp(-χ²/2)`` per sighting (1 after a reset to a pose)."""
        return self._quality

    @property
    def weights(self) -> FloatArray:
        """Normalised particle weights (a copy)."""
        return self._w.copy()

    @property
    def effective_size(self) -> float:
        """Effective sample size 1 / Σw², between 1 and N."""
        return float(1.0 / (self._w @ self._w))

    @property
    def particles(self) -> FloatArray:
        """An (N, 3) copy of the particles ``(x, y, θ)``, pending motion applied noise-free."""
        x, y, theta = self._moved()
        return np.stack([x, y, theta], axis=1)

    def _moved(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        dx, dy, dtheta, _, _ = self._pending
        if not (dx or dy or dtheta):
            return self._x, self._y, self._theta
        c = np.cos(self._theta)
        s = np.sin(self._theta)
        return self._x + c * dx - s * dy, self._y + s * dx + c * dy, _wrap(self._theta + dtheta)

    @property
    def pose(self) -> tuple[float, float, float]:
        """Weighted mean pose; the heading is the circular mean."""
        x, y, theta = self._moved()
        w = self._w
        heading = math.atan2(float(w @ np.sin(theta)), float(w @ np.cos(theta)))
        return float(w @ x), float(w @ y), heading

    @property
    def spread(self) -> float:
        """Position standard deviation (m): sqrt of the weighted variance in x plus in y."""
        x, y, _ = self._moved()
        w = self._w
        mx = float(w @ x)
        my = float(w @ y)
        return math.sqrt(max(0.0, float(w @ ((x - mx) ** 2 + (y - my) ** 2))))

    @property
    def heading_spread(self) -> float:
        """Circular standard deviation of the heading (rad): sqrt(-2 ln R).

        The pending turn shifts every heading alike, so it is left out."""
        w = self._w
        r = math.hypot(float(w @ np.sin(self._theta)), float(w @ np.cos(self._theta)))
        return math.sqrt(-2.0 * math.log(min(1.0, max(r, 1e-300))))

    @property
    def confident(self) -> bool:
        """Spread below ``confident_spread`` and heading spread below ``confident_heading``."""
        return self.spread < self.confident_spread and self.heading_spread < self.confident_heading

    def block(self) -> LocaliserBlock:
        """The module's output: lost (spread over ``lost_spread``), localised (confident and
        the sightings agree: quality at least ``reset_quality``) or uncertain."""
        if self.spread > self.lost_spread:
            return "lost"
        if self.confident and self._quality >= self.reset_quality:
            return "localised"
        return "uncertain"

    def estimate(self) -> PoseEstimate:
        """A snapshot of the pose, its spread and :meth:`block`, in one pass over the
        particles (the same values as :attr:`pose`, :attr:`spread` and :meth:`block`)."""
        x, y, theta = self._moved()
        w = self._w
        sin, cos = float(w @ np.sin(theta)), float(w @ np.cos(theta))
        mx, my = float(w @ x), float(w @ y)
        spread = math.sqrt(max(0.0, float(w @ ((x - mx) ** 2 + (y - my) ** 2))))
        heading_spread = math.sqrt(-2.0 * math.log(min(1.0, max(math.hypot(sin, cos), 1e-300))))
        block: LocaliserBlock = "uncertain"
        if spread > self.lost_spread:
            block = "lost"
        elif (
            spread < self.confident_spread
            and heading_spread < self.confident_heading
            and self._quality >= self.reset_quality
        ):
            block = "localised"
        return PoseEstimate(mx, my, math.atan2(sin, cos), spread, block)

    def __repr__(self) -> str:
        x, y, theta = self.pose
        return (
            f"<Localiser at ({x:.2f}, {y:.2f}, {theta:.2f}) spread {self.spread:.2f} m, "
            f"{self.n} particles>"
        )


def _wrap(angle: FloatArray) -> FloatArray:
    """Angles into [-π, π)."""
    wrapped: FloatArray = (angle + math.pi) % (2.0 * math.pi) - math.pi
    return wrapped
