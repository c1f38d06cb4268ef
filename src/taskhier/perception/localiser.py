"""A particle filter over the robot's field pose ``(x, y, θ)`` from everything a 2010 Nao's
vision could label: goal posts by colour (and side, when told), anonymous field-line points,
line intersections by shape, and the centre circle.

* Motion: :meth:`Localiser.predict` adds each tick's odometry (scaled by ``slip``) to a
  pending rigid motion in plain floats. The particles move once, just before the next
  measurement, by that motion plus noise. The noise is a random walk in the distance
  walked and the angle turned: translation variance ``translation_noise`` m² per metre on
  each axis, heading variance ``rotation_noise`` rad² per radian turned plus ``drift_noise``
  rad² per metre walked. Variances add over steps, so the result does not depend on how
  often the particles are moved.
* Measurement: every particle maps each sighting to the field point it would be, and scores
  it by a χ² split along and across the line of sight (sigmas from the vision's noise model,
  ``post_noise`` or ``feature_noise``, widened by ``inflation``). A post, a corner or the
  circle is scored against the nearest of the landmarks it can be (a post with a side: one;
  without: either post of its colour; a corner: any of its shape). A line point is scored
  by its distance to the nearest line, read from the map's precomputed distance grid.
* Clutter: each sighting's likelihood is ``(1 - clutter) · exp(-χ²/2) + clutter``, so a
  false detection costs any particle at most a factor ``1 / clutter``.
* Symmetry: on a map whose lines and corners look the same turned 180 degrees about its
  centre, each particle also stands for its mirror image, with a probability of being that
  one instead (:attr:`Localiser.mirror_probability`). Lines, corners and the circle weigh
  both copies alike, so a belief built from them alone stays exactly split between the two
  halves, and never reads "localised"; a post's colour weighs them apart.
* Resampling: systematic (low variance), when the effective sample size falls below
  ``resample_below`` · N, followed by a small jitter (``roughening``) against collapse onto
  a few copies. Each resampling also replaces a fraction ``injection`` of the particles
  with poses drawn uniformly over the map's bounds.
* Sensor resetting (Lenser and Veloso, 2000), for kidnapping and a uniform start: the
  filter keeps a running mean of how well the belief predicted the point sightings (the
  weighted geometric mean of their likelihoods), in [0, 1]; line points are left out, as
  they fit wrong poses too often to tell. When it drops below
  ``reset_quality``, up to ``max_reset`` of the particles are redrawn from the current
  point sightings: two of them whose candidate landmarks lie as far apart as the sightings
  fix the pose by triangulation; one puts it on a circle round one of its candidates.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from typing import Any, Literal, NamedTuple, Protocol

import numpy as np
import numpy.typing as npt

from taskhier.perception.distance_map import DistanceMap
from taskhier.perception.field_map import Bounds, FieldMap

__all__ = [
    "FEATURE_NOISE",
    "POST_NOISE",
    "LazyPoseEstimate",
    "Localiser",
    "LocaliserBlock",
    "LocaliserSummary",
    "Observation",
    "PoseEstimate",
    "SensorNoise",
]

LocaliserBlock = Literal["lost", "uncertain", "localised"]
#: How a :class:`Localiser` summarises its belief between two measurements.
LocaliserSummary = Literal["exact", "moments"]
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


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
    @property
    def side(self) -> str | None: ...


class SensorNoise(NamedTuple):
    """Vision noise for one kind of sighting: distance sigma ``base + per_metre · d`` (m) and
    bearing sigma ``bearing`` (rad)."""

    base: float
    per_metre: float
    bearing: float


POST_NOISE = SensorNoise(0.02, 0.06, math.radians(2.0))
"""Goal posts (and the other objects) as the simulator's vision measures them."""
FEATURE_NOISE = SensorNoise(0.03, 0.08, math.radians(3.0))
"""Line points, corners and the circle centre: painted features are measured less well."""

#: Where ``u², uc, us, v², vc, vs, c², cs, s²`` lie in the flattened 4 × 4 matrix of the
#: products of ``(u, v, c, s)`` (:meth:`Localiser._belief_moments`).
_SECOND_MOMENTS = np.array([0, 2, 3, 5, 6, 7, 10, 11, 15], dtype=np.intp)

LINE_KIND = "line"
"""The sighting kind scored against the line-distance grid; the others against points."""


class Localiser:
    """Where the robot stands on the field, as a weighted particle set.

    Feed it :meth:`predict` every tick and :meth:`update` on camera frames; read
    :attr:`pose`, :attr:`spread` or the summary :meth:`block`. ``n`` is the particle count.
    """

    _x: FloatArray
    _y: FloatArray
    _theta: FloatArray
    _w: FloatArray
    _mirror: FloatArray
    _pending: tuple[float, float, float, float, float]
    _quality: float

    def __init__(
        self,
        field: FieldMap,
        *,
        particles: int = 200,
        rng: np.random.Generator | int | None = None,
        post_noise: SensorNoise = POST_NOISE,
        feature_noise: SensorNoise = FEATURE_NOISE,
        inflation: float = 1.5,
        clutter: float = 0.05,
        translation_noise: float = 0.01,
        rotation_noise: float = 0.01,
        drift_noise: float = 0.005,
        resample_below: float = 0.5,
        roughening: tuple[float, float] = (0.02, 0.015),
        injection: float = 0.01,
        reset_quality: float = 0.2,
        max_reset: float = 0.5,
        reset_margin: float = 0.5,
        quality_smoothing: float = 0.3,
        confident_spread: float = 0.3,
        confident_heading: float = 0.3,
        lost_spread: float = 1.0,
        summary: LocaliserSummary = "exact",
    ) -> None:
        """Set the model; the noise defaults match the simulator's vision.

        ``field``: the landmarks and the bounds for uniform poses (see :func:`field_map`).
        ``particles``: N. ``rng``: a Generator or a seed (deterministic runs).
        ``post_noise``, ``feature_noise``: vision sigmas for posts and for lines, corners and
        the circle. ``clutter``: the probability that any one sighting is false.
        ``roughening``: jitter sigmas (m, rad) after resampling. ``injection``: fraction of
        uniform poses at each resampling. ``reset_quality``, ``max_reset`` and
        ``quality_smoothing``: sensor resetting (see the module notes); ``reset_margin``
        (m): how far outside the bounds a reset pose may lie. ``confident_spread`` (m) and
        ``confident_heading`` (rad): :attr:`confident` below both. ``lost_spread`` (m):
        :meth:`block` is ``"lost"`` above it. ``summary``: how the pose, spread and heading
        spread between two measurements are worked out: ``"exact"`` moves every particle by
        the pending motion and averages (about 40 array operations per read), ``"moments"``
        keeps the belief's weighted first and second moments from its last change and moves
        them (a few float operations per read; the same values up to rounding, about 1e-12).
        """
        if summary not in ("exact", "moments"):
            raise ValueError(f"summary: expected 'exact' or 'moments', got {summary!r}")
        if particles < 2:
            raise ValueError(f"particles: need at least 2, got {particles!r}")
        if inflation <= 0.0:
            raise ValueError(f"inflation must be positive, got {inflation!r}")
        if not 0.0 < clutter < 1.0:
            raise ValueError(f"clutter must be a probability in (0, 1), got {clutter!r}")
        if not (0.0 < resample_below <= 1.0 and 0.0 < quality_smoothing <= 1.0):
            raise ValueError("resample_below and quality_smoothing must be in (0, 1]")
        if not (0.0 <= injection <= 1.0 and 0.0 <= max_reset <= 1.0):
            raise ValueError("injection and max_reset must be fractions in [0, 1]")
        for name, (base, per_metre, bearing) in (
            ("post_noise", post_noise),
            ("feature_noise", feature_noise),
        ):
            if not (base > 0.0 and per_metre >= 0.0 and bearing > 0.0):
                raise ValueError(
                    f"{name}: base and bearing must be positive, got {(base, per_metre, bearing)!r}"
                )
        self.field = field
        self.bounds: Bounds = field.bounds
        self.n = int(particles)
        self.rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
        self.post_noise = SensorNoise(*(float(v) for v in post_noise))
        self.feature_noise = SensorNoise(*(float(v) for v in feature_noise))
        self.inflation = float(inflation)
        self.clutter = float(clutter)
        self.translation_noise = float(translation_noise)
        self.rotation_noise = float(rotation_noise)
        self.drift_noise = float(drift_noise)
        self.resample_below = float(resample_below)
        self.roughening = (float(roughening[0]), float(roughening[1]))
        self.injection = float(injection)
        self.reset_quality = float(reset_quality)
        self.max_reset = float(max_reset)
        self.reset_margin = float(reset_margin)
        self._quality_smoothing = float(quality_smoothing)
        self.confident_spread = float(confident_spread)
        self.confident_heading = float(confident_heading)
        self.lost_spread = float(lost_spread)
        self.summary = summary
        self._moments: tuple[Any, ...] | None = None
        self._moment_rows: FloatArray = np.zeros((4, self.n))
        self._moment_weights: FloatArray = np.zeros((2, self.n))
        self._centre = field.symmetry_centre
        self._index_landmarks(field)
        self._lines = field.distance_map if field.lines or field.circle_radius else None
        self._summary_memo: tuple[Any, ...] | None = None
        self._trig: tuple[tuple[FloatArray, FloatArray], ...] = ()
        self._along_signs: FloatArray = np.array([1.0, -1.0]).reshape(2, 1, 1, 1)
        self._unmirrored: tuple[FloatArray, FloatArray] | None = None
        self._split: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray] | None = None
        self.reset()

    def _index_landmarks(self, field: FieldMap) -> None:
        """One row per recognisable label, ``(kind, ident, side)``: its candidate positions,
        padded to a common count by repeating the first (a minimum ignores repeats)."""
        labels: dict[tuple[str, str, str | None], tuple[tuple[float, float], ...]] = {}
        for colour, side in field.posts:
            labels[("post", colour, side)] = field.post_candidates(colour, side)
            labels[("post", colour, None)] = field.post_candidates(colour, None)
        for shape, where in field.corners.items():
            if where:
                labels[("corner", shape, None)] = tuple(where)
        if field.circle_radius:
            labels[("circle", "", None)] = (field.circle_centre,)
        width = max((len(c) for c in labels.values()), default=1)
        table = np.zeros((max(1, len(labels)), width, 2))
        noise = np.zeros((max(1, len(labels)), 3))
        for row, ((kind, _, _), candidates) in enumerate(labels.items()):
            table[row] = candidates + (candidates[0],) * (width - len(candidates))
            noise[row] = self.post_noise if kind == "post" else self.feature_noise
        self._label_rows = {label: row for row, label in enumerate(labels)}
        self._candidate_counts = np.array([len(c) for c in labels.values()] or [1])
        self._candidates = table
        self._candidate_rows = np.ascontiguousarray(table.transpose(2, 0, 1))
        self._label_noise = noise
        self._label_is_post = np.array([kind == "post" for kind, _, _ in labels] or [False])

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
            self._mirror = np.full(n, self._unknown_half)
            self._quality = 0.0
        else:
            self._mirror = np.zeros(n)
            x, y, theta = pose
            self._x = x + spread * rng.standard_normal(n)
            self._y = y + spread * rng.standard_normal(n)
            self._theta = _wrap(theta + heading_spread * rng.standard_normal(n))
            self._quality = 1.0
        self._w = np.full(n, 1.0 / n)
        self._pending = (0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def _unknown_half(self) -> float:
        """The mirror probability of a pose drawn without colour: 0.5 on a symmetric map."""
        return 0.0 if self._centre is None else 0.5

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
        # x + c·Δx - s·Δy and so on, with in-place temporaries (the same values).
        ddx = step_sigma * noise[0]
        ddx += dx
        ddy = step_sigma * noise[1]
        ddy += dy
        theta = self._theta
        c, s = self._cos_sin(theta)
        x = c * ddx
        x += self._x
        x -= s * ddy
        y = s * ddx
        y += self._y
        y += c * ddy
        self._x, self._y = x, y
        # Headings are wrapped when resampled (sine and cosine do not mind meanwhile).
        turned_by = theta + dtheta
        turned_by += turn_sigma * noise[2]
        self._theta = turned_by

    # ------------------------------------------------------------------ measurement
    def update(self, sightings: Iterable[Observation]) -> int:
        """Weigh the particles by one frame's sightings; how many were used (posts of a
        mapped colour, corners of a mapped shape, the circle and line points)."""
        rows: list[int] = []
        near: list[float] = []
        turned: list[float] = []
        line_distances: list[float] = []
        line_bearings: list[float] = []
        post_at: list[int] = []
        label_rows = self._label_rows
        lines = self._lines
        for seen in sightings:
            kind = seen.kind
            if kind == LINE_KIND:
                if lines is not None:
                    line_distances.append(float(seen.distance))
                    line_bearings.append(float(seen.bearing))
                continue
            row = label_rows.get((kind, seen.ident, seen.side if kind == "post" else None))
            if row is not None:
                if kind == "post":
                    post_at.append(len(rows))
                rows.append(row)
                near.append(float(seen.distance))
                turned.append(float(seen.bearing))
        points = len(rows)
        used = points + len(line_distances)
        if not used:
            return 0
        self._apply_motion()
        distance = np.array(near + line_distances)
        bearing = np.array(turned + line_bearings)
        labels = np.array(rows, dtype=np.intp)
        x, y, theta = self._x, self._y, self._theta
        trig = self._trig_rows(theta)
        log_like = self._log_likelihood(self._chi2(labels, distance, bearing, x, y, trig, lines))
        here = log_like.sum(axis=0)
        there = here
        fit_here = log_like[:points].sum(axis=0) if points else here
        fit_there = fit_here
        if self._centre is not None and post_at:
            posts = np.array(post_at, dtype=np.intp)
            # Lines, corners and the circle look the same from the mirrored pose: only the
            # posts are scored again, from there.
            cx, cy = self._centre
            chi2 = self._chi2(
                labels[posts],
                distance[posts],
                bearing[posts],
                2 * cx - x,
                2 * cy - y,
                -trig,
            )
            change = self._log_likelihood(chi2).sum(axis=0) - log_like[posts].sum(axis=0)
            there = here + change
            fit_there = fit_here + change
        if points:
            mean_here = fit_here / points
            self._track_quality(
                mean_here, mean_here if fit_there is fit_here else fit_there / points
            )
        self._weigh(here, there)
        shortfall = 1.0 - self._quality / self.reset_quality if self.reset_quality else 0.0
        resets = int(self.n * self.max_reset * min(1.0, max(0.0, shortfall))) if points else 0
        if resets or self.effective_size < self.resample_below * self.n:
            self._resample(resets, (labels, distance[:points], bearing[:points]))
        return used

    def _log_likelihood(self, chi2: FloatArray) -> FloatArray:
        """Per sighting and particle: log of the Gaussian fit floored by the clutter rate."""
        clutter = self.clutter
        result: FloatArray = np.log((1.0 - clutter) * np.exp(-0.5 * chi2) + clutter)
        return result

    def _track_quality(self, here: FloatArray, there: FloatArray) -> None:
        """Fold one frame's fit into :attr:`quality`: the belief's expected geometric-mean
        likelihood of the point sightings, from each particle and from its mirror image."""
        mirror = self._mirror
        exp_here = np.exp(here)
        exp_there = exp_here if there is here else np.exp(there)
        expected = self._one_minus(mirror) * exp_here
        expected += mirror * exp_there
        fit = float(np.dot(self._w, expected))
        self._quality += self._quality_smoothing * (fit - self._quality)

    def _weigh(self, here: FloatArray, there: FloatArray) -> None:
        """Bayes' rule over each particle's two copies (as it is, and mirrored), given the
        frame's log-likelihoods from each; a particle whose mirror became likelier flips."""
        prior = self._w
        mirror = self._mirror
        same = there is here
        top = here.max() if same else max(here.max(), there.max())
        exp_here = np.exp(here - top)
        exp_there = exp_here if same else np.exp(there - top)
        as_is = self._one_minus(mirror) * exp_here
        mixed = mirror * exp_there
        mixed += as_is
        weights = prior * mixed
        mass = weights.sum()
        if mass > 0.0:
            weights /= mass
            self._w = weights
        else:
            self._w = np.full(self.n, 1.0 / self.n)
        positive = mixed > 0.0
        mirror = np.where(positive, 1.0 - as_is / np.where(positive, mixed, 1.0), mirror)
        flip = mirror > 0.5
        if self._centre is not None and flip.any():
            cx, cy = self._centre
            self._x = np.where(flip, 2 * cx - self._x, self._x)
            self._y = np.where(flip, 2 * cy - self._y, self._y)
            self._theta = np.where(flip, self._theta + math.pi, self._theta)
            mirror = np.where(flip, 1.0 - mirror, mirror)
        self._mirror = mirror

    def _cos_sin(self, theta: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``cos`` and ``sin`` of the headings ``theta`` (rows of :meth:`_trig_rows`)."""
        trig = self._trig_rows(theta)
        return trig[0], trig[1]

    def _trig_rows(self, theta: FloatArray) -> FloatArray:
        """``cos`` and ``sin`` of the headings ``theta`` as the rows of one (2, N) array, kept
        for the last two arrays asked (the filter replaces its arrays and never changes them
        in place): between two frames motion, measurement and the summaries ask for the
        particles' headings again and again."""
        for kept in self._trig:
            if kept[0] is theta:
                return kept[1]
        trig = np.empty((2, len(theta)))
        np.cos(theta, trig[0])
        np.sin(theta, trig[1])
        self._trig = ((theta, trig), self._trig[0]) if self._trig else ((theta, trig),)
        return trig

    def _one_minus(self, mirror: FloatArray) -> FloatArray:
        """``1 - mirror``, kept for the last mirror array asked."""
        kept = self._unmirrored
        if kept is not None and kept[0] is mirror:
            return kept[1]
        value: FloatArray = 1.0 - mirror
        self._unmirrored = (mirror, value)
        return value

    def _weight_split(
        self, w: FloatArray, mirror: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The weights of the particles as they are (``here``), of their mirror images
        (``there``) and ``here - there``, kept for the last pair of arrays asked."""
        split = self._split
        if split is not None and split[0] is w and split[1] is mirror:
            return split[2], split[3], split[4]
        there = w * mirror
        here = w - there
        signed = here - there
        self._split = (w, mirror, here, there, signed)
        return here, there, signed

    def _chi2(
        self,
        rows: IntArray,
        distance: FloatArray,
        bearing: FloatArray,
        x: FloatArray,
        y: FloatArray,
        trig: FloatArray,
        lines: DistanceMap | None = None,
    ) -> FloatArray:
        """(sightings, particles) χ² of poses ``(x, y, θ)`` (``trig``: the rows cos θ and
        sin θ): the point sightings (``rows``) first, then line points. Each x and its y
        are worked out together, as the two rows of one array (the same values as one at a
        time, in fewer numpy calls)."""
        cos_b = np.cos(bearing)[:, None]
        sin_b = np.sin(bearing)
        turned = np.empty((2, len(bearing), 1))
        np.negative(sin_b, turned[0, :, 0])
        turned[1, :, 0] = sin_b
        # The line of sight (cos θ cos b - sin θ sin b, sin θ cos b + cos θ sin b) and the
        # field point seen along it.
        sight = trig[:, None, :] * cos_b
        sight += trig[::-1, None, :] * turned
        seen = sight * distance[:, None]
        seen[0] += x
        seen[1] += y
        chi2: FloatArray = np.empty(seen.shape[1:])
        points = len(rows)
        if points:
            noise = self._label_noise[rows]
            d = distance[:points]
            sigma = np.empty((2, points, 1, 1))
            sigma[0, :, 0, 0] = (noise[:, 0] + noise[:, 1] * d) * self.inflation
            sigma[1, :, 0, 0] = (noise[:, 0] + noise[:, 2] * d) * self.inflation
            width = int(self._candidate_counts[rows].max())
            gap = self._candidate_rows[:, rows, :width, None] - seen[:, :points, None, :]
            along = sight[:, :points, None, :]
            # Rows: along the line of sight (ex ux + ey uy) and across it (ey ux - ex uy).
            parts = gap[0] * (along * self._along_signs)
            parts += gap[1] * along[::-1]
            parts /= sigma
            parts *= parts
            np.add(parts[0], parts[1], parts[0])
            np.minimum.reduce(parts[0], axis=1, out=chi2[:points])
        if lines is not None and points < len(distance):
            base, per_metre, angular = self.feature_noise
            d = distance[points:]
            sigma_line = np.hypot(base + per_metre * d, base + angular * d) * self.inflation
            gap_line = lines.at(seen[:, points:]) / sigma_line[:, None]
            np.multiply(gap_line, gap_line, chi2[points:])
        return chi2

    def resample(self) -> None:
        """Resample now (``update`` does it when needed): systematic, with jitter and the
        uniform injection; the weights become equal."""
        self._resample(0, None)

    def _resample(self, resets: int, seen: tuple[IntArray, FloatArray, FloatArray] | None) -> None:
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
        mirror = self._mirror[picks]
        parts = []
        if seen is not None and resets:
            parts.append(self._from_sightings(min(resets, n), *seen))
        taken = sum(len(p[0]) for p in parts)
        uniform = min(round(self.injection * n), n - taken)
        parts.append((*self._uniform(uniform), np.full(uniform, self._unknown_half)))
        if taken + uniform:
            slots = rng.choice(n, size=taken + uniform, replace=False)
            x[slots] = np.concatenate([p[0] for p in parts])
            y[slots] = np.concatenate([p[1] for p in parts])
            theta[slots] = np.concatenate([p[2] for p in parts])
            mirror[slots] = np.concatenate([p[3] for p in parts])
        self._x, self._y, self._theta, self._mirror = x, y, theta, mirror
        self._w = np.full(n, 1.0 / n)

    def _from_sightings(
        self, k: int, rows: IntArray, distance: FloatArray, bearing: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Up to ``k`` poses that agree with this frame's point sightings (with sampled
        sensor noise), and their mirror probabilities (even, unless a post was used); those
        beyond the bounds by more than ``reset_margin`` are dropped."""
        rng = self.rng
        noise = self._label_noise[rows]
        pairs = self._consistent_pairs(rows, distance, bearing, noise)
        if pairs is not None:
            pick = rng.integers(len(pairs[0]), size=k)
            first, second, a, b = (p[pick] for p in pairs)
        else:
            first = rng.integers(len(rows), size=k)
            a = (rng.random(k) * self._candidate_counts[rows[first]]).astype(np.intp)
        ax, ay = self._noisy_relative(first, distance, bearing, noise)
        lx1, ly1 = self._candidates[rows[first], a].T
        coloured = self._label_is_post[rows[first]]
        if pairs is not None:
            bx, by = self._noisy_relative(second, distance, bearing, noise)
            lx2, ly2 = self._candidates[rows[second], b].T
            theta = np.arctan2(ly2 - ly1, lx2 - lx1) - np.arctan2(by - ay, bx - ax)
            coloured |= self._label_is_post[rows[second]]
        else:
            theta = rng.uniform(-math.pi, math.pi, k)
        c, s = np.cos(theta), np.sin(theta)
        x, y = lx1 - (c * ax - s * ay), ly1 - (s * ax + c * ay)
        x_min, x_max, y_min, y_max = self.bounds
        m = self.reset_margin
        keep = (x_min - m <= x) & (x <= x_max + m) & (y_min - m <= y) & (y <= y_max + m)
        mirror = np.where(coloured[keep], 0.0, self._unknown_half)
        return x[keep], y[keep], _wrap(theta[keep]), mirror

    def _noisy_relative(
        self, which: IntArray, distance: FloatArray, bearing: FloatArray, noise: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Robot-frame positions of the sightings ``which``, each with fresh sensor noise."""
        draw = self.rng.standard_normal((2, len(which)))
        sigma = noise[which]
        d = distance[which] + (sigma[:, 0] + sigma[:, 1] * distance[which]) * draw[0]
        b = bearing[which] + sigma[:, 2] * draw[1]
        return d * np.cos(b), d * np.sin(b)

    def _consistent_pairs(
        self, rows: IntArray, distance: FloatArray, bearing: FloatArray, noise: FloatArray
    ) -> tuple[IntArray, IntArray, IntArray, IntArray] | None:
        """Every (sighting i, sighting j, candidate of i, candidate of j) whose landmarks lie
        as far apart as the two sightings do, within three sigmas; None if there is none."""
        rel_x, rel_y = distance * np.cos(bearing), distance * np.sin(bearing)
        sigma = np.hypot(noise[:, 0] + noise[:, 1] * distance, noise[:, 0] + noise[:, 2] * distance)
        counts = self._candidate_counts[rows]
        found: list[tuple[int, int, IntArray, IntArray]] = []
        for i in range(len(rows)):
            ci = self._candidates[rows[i], : counts[i]]
            for j in range(i + 1, len(rows)):
                cj = self._candidates[rows[j], : counts[j]]
                seen = math.hypot(rel_x[i] - rel_x[j], rel_y[i] - rel_y[j])
                apart = np.hypot(ci[:, None, 0] - cj[None, :, 0], ci[:, None, 1] - cj[None, :, 1])
                close = (np.abs(apart - seen) < 3.0 * math.hypot(sigma[i], sigma[j])) & (apart > 0)
                a, b = np.nonzero(close)
                if len(a):
                    found.append((i, j, a, b))
        if not found:
            return None
        first = np.concatenate([np.full(len(a), i, dtype=np.intp) for i, _, a, _ in found])
        second = np.concatenate([np.full(len(a), j, dtype=np.intp) for _, j, a, _ in found])
        return (
            first,
            second,
            np.concatenate([a for _, _, a, _ in found]),
            np.concatenate([b for _, _, _, b in found]),
        )

    # ------------------------------------------------------------------ views
    @property
    def quality(self) -> float:
        """How well the belief has been predicting the sightings lately, in [0, 1]: a running
        mean of the weighted geometric mean of the per-sighting likelihoods (1 after a reset
        to a pose)."""
        return self._quality

    @property
    def weights(self) -> FloatArray:
        """Normalised particle weights (a copy)."""
        return self._w.copy()

    @property
    def effective_size(self) -> float:
        """Effective sample size 1 / Σw², between 1 and N."""
        return float(1.0 / np.dot(self._w, self._w))

    @property
    def particles(self) -> FloatArray:
        """An (N, 3) copy of the particles ``(x, y, θ)``, pending motion applied noise-free."""
        x, y, theta = self._moved()
        return np.stack([x, y, theta], axis=1)

    def _moved(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        return _moved(self._x, self._y, self._theta, self._pending)

    @property
    def mirror_probability(self) -> FloatArray:
        """Per particle, the probability that the robot stands at its mirror image instead (the
        pose turned 180 degrees about the map's symmetry centre; all 0 on a map without one).
        Lines, corners and the circle cannot tell the two apart; post colours can."""
        return self._mirror.copy()

    def _summary(self) -> tuple[float, float, float, float, float]:
        """Mean x, y, heading, position spread and heading spread of the belief: every
        particle and its mirror image, weighted by how likely each is."""
        return self._summary_of(self._x, self._y, self._theta, self._w, self._mirror, self._pending)

    def _summary_of(
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        w: FloatArray,
        mirror: FloatArray,
        pending: tuple[float, float, float, float, float],
    ) -> tuple[float, float, float, float, float]:
        """:meth:`_summary` of a belief given by its arrays (the filter's now, or as an
        estimate took them); the last one is remembered, since a robot standing still asks
        for the same belief tick after tick."""
        memo = self._summary_memo
        if (
            memo is not None
            and memo[0] is x
            and memo[1] is y
            and memo[2] is theta
            and memo[3] is w
            and memo[4] is mirror
            and memo[5] == pending
        ):
            result: tuple[float, float, float, float, float] = memo[6]
            return result
        by = self._summary_by_moments if self.summary == "moments" else self._summary_exact
        result = by(x, y, theta, w, mirror, pending)
        self._summary_memo = (x, y, theta, w, mirror, pending, result)
        return result

    def _summary_exact(
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        w: FloatArray,
        mirror: FloatArray,
        pending: tuple[float, float, float, float, float],
    ) -> tuple[float, float, float, float, float]:
        """:meth:`_summary_of` by moving every particle. The same operations on the same
        values as ``x + c·dx - s·dy`` and so on (so the same bits), written with in-place
        temporaries and ``np.dot``, which cost less per call than new arrays and ``@``."""
        dx, dy, dtheta, _, _ = pending
        trig = self._trig_rows(theta)
        if dx or dy or dtheta:
            c, s = trig[0], trig[1]
            moved_x = c * dx
            moved_x += x
            moved_x -= s * dy
            moved_y = s * dx
            moved_y += y
            moved_y += c * dy
            x, y = moved_x, moved_y
            headings = theta + dtheta
            headings += math.pi
            headings %= 2.0 * math.pi
            headings -= math.pi
            cos, sin = np.cos(headings), np.sin(headings)
        else:
            cos, sin = trig[0], trig[1]
        dot = np.dot
        if self._centre is None:
            mx, my = float(dot(w, x)), float(dot(w, y))
            sum_s, sum_c = float(dot(w, sin)), float(dot(w, cos))
            var = float(dot(w, _squared_distance(x, y, mx, my)))
        else:
            cx, cy = self._centre
            here, there, signed = self._weight_split(w, mirror)
            mirror_x = 2 * cx - x
            mirror_y = 2 * cy - y
            mx = float(dot(here, x)) + float(dot(there, mirror_x))
            my = float(dot(here, y)) + float(dot(there, mirror_y))
            sum_s, sum_c = float(dot(signed, sin)), float(dot(signed, cos))
            var = float(dot(here, _squared_distance(x, y, mx, my)))
            var += float(dot(there, _squared_distance(mirror_x, mirror_y, mx, my)))
        spread = math.sqrt(max(0.0, var))
        heading_spread = math.sqrt(-2.0 * math.log(min(1.0, max(math.hypot(sum_s, sum_c), 1e-300))))
        return mx, my, math.atan2(sum_s, sum_c), spread, heading_spread

    def _belief_moments(
        self, x: FloatArray, y: FloatArray, theta: FloatArray, w: FloatArray, mirror: FloatArray
    ) -> tuple[float, ...]:
        """The weighted moments a summary needs, kept for the last belief asked. With
        ``u, v`` the positions from the weighted mean ``(rx, ry)``, ``c, s`` the cosine and
        sine of the headings, and the weights split into the particles as they are (H) and
        their mirror images (T): ``rx, ry``, the sums of H and of T, the H-weighted sums of
        ``u, v, c, s``, the T-weighted ones, and the w-weighted sums of ``u², uc, us, v², vc,
        vs, c², cs, s²``."""
        kept = self._moments
        if (
            kept is not None
            and kept[0] is x
            and kept[1] is y
            and kept[2] is theta
            and kept[3] is w
            and kept[4] is mirror
        ):
            result: tuple[float, ...] = kept[5]
            return result
        c, s = self._cos_sin(theta)
        rx, ry = float(w @ x), float(w @ y)
        values = self._moment_rows
        np.subtract(x, rx, out=values[0])
        np.subtract(y, ry, out=values[1])
        values[2] = c
        values[3] = s
        groups = self._moment_weights
        if self._centre is None:
            groups[0] = w
            groups[1] = 0.0
        else:
            here, there, _ = self._weight_split(w, mirror)
            groups[0] = here
            groups[1] = there
        (hu, hv, hc, hs), (tu, tv, tc, ts) = (groups @ values.T).tolist()
        second = (values * w) @ values.T
        total_here, total_there = groups.sum(axis=1).tolist()
        result = (rx, ry, total_here, total_there, hu, hv, hc, hs, tu, tv, tc, ts)
        result += tuple(second.ravel()[_SECOND_MOMENTS].tolist())
        self._moments = (x, y, theta, w, mirror, result)
        return result

    def _summary_by_moments(
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        w: FloatArray,
        mirror: FloatArray,
        pending: tuple[float, float, float, float, float],
    ) -> tuple[float, float, float, float, float]:
        """:meth:`_summary_of` from the belief's moments: moving every particle by the same
        ``(dx, dy, dθ)`` in its own frame is linear in ``(x, y, cos θ, sin θ)``, so the means
        and variances of the moved particles follow from those of the particles."""
        (rx, ry, here, there, hu, hv, hc, hs, tu, tv, tc, ts, *second) = self._belief_moments(
            x, y, theta, w, mirror
        )
        uu, uc, us, vv, vc, vs, cc, cs, ss = second
        dx, dy, dtheta, _, _ = pending
        cx, cy = self._centre if self._centre is not None else (rx, ry)
        # Moved, each particle's u is u + c·dx − s·dy and its v is v + s·dx + c·dy.
        here_u = hu + dx * hc - dy * hs
        here_v = hv + dx * hs + dy * hc
        there_u = tu + dx * tc - dy * ts
        there_v = tv + dx * ts + dy * tc
        sum_uu = uu + dx * dx * cc + dy * dy * ss + 2.0 * (dx * uc - dy * us - dx * dy * cs)
        sum_vv = vv + dx * dx * ss + dy * dy * cc + 2.0 * (dx * vs + dy * vc + dx * dy * cs)
        # A mirror image stands at 2·centre − position.
        mx = rx * (here - there) + 2.0 * cx * there + here_u - there_u
        my = ry * (here - there) + 2.0 * cy * there + here_v - there_v
        a, b = mx - rx, 2.0 * cx - mx - rx
        var = sum_uu - 2.0 * (a * here_u + b * there_u) + a * a * here + b * b * there
        a, b = my - ry, 2.0 * cy - my - ry
        var += sum_vv - 2.0 * (a * here_v + b * there_v) + a * a * here + b * b * there
        signed_c, signed_s = hc - tc, hs - ts
        cos_turn, sin_turn = math.cos(dtheta), math.sin(dtheta)
        s = cos_turn * signed_s + sin_turn * signed_c
        c = cos_turn * signed_c - sin_turn * signed_s
        heading_spread = math.sqrt(-2.0 * math.log(min(1.0, max(math.hypot(s, c), 1e-300))))
        return mx, my, math.atan2(s, c), math.sqrt(max(0.0, var)), heading_spread

    @property
    def pose(self) -> tuple[float, float, float]:
        """Weighted mean pose; the heading is the circular mean."""
        x, y, theta, _, _ = self._summary()
        return x, y, theta

    @property
    def spread(self) -> float:
        """Position standard deviation (m): sqrt of the weighted variance in x plus in y."""
        return self._summary()[3]

    @property
    def heading_spread(self) -> float:
        """Circular standard deviation of the heading (rad): sqrt(-2 ln R)."""
        return self._summary()[4]

    @property
    def confident(self) -> bool:
        """Spread below ``confident_spread`` and heading spread below ``confident_heading``."""
        _, _, _, spread, heading_spread = self._summary()
        return spread < self.confident_spread and heading_spread < self.confident_heading

    def block(self) -> LocaliserBlock:
        """The module's output: lost (spread over ``lost_spread``), localised (confident and
        the sightings agree: quality at least ``reset_quality``) or uncertain."""
        return self.estimate().block

    def estimate(self) -> PoseEstimate:
        """A snapshot of the pose, its spread and :meth:`block`, in one pass over the
        particles (the same values as :attr:`pose`, :attr:`spread` and :meth:`block`)."""
        return self._estimate_of(
            self._x, self._y, self._theta, self._w, self._mirror, self._pending, self._quality
        )

    def lazy_estimate(self) -> LazyPoseEstimate:
        """:meth:`estimate` of the belief as it is now, worked out only if and when it is
        read: a module whose readers look at the pose only some ticks returns this."""
        return LazyPoseEstimate(self)

    def _estimate_of(
        self,
        x: FloatArray,
        y: FloatArray,
        theta: FloatArray,
        w: FloatArray,
        mirror: FloatArray,
        pending: tuple[float, float, float, float, float],
        quality: float,
    ) -> PoseEstimate:
        x_, y_, theta_, spread, heading_spread = self._summary_of(x, y, theta, w, mirror, pending)
        block: LocaliserBlock = "uncertain"
        if spread > self.lost_spread:
            block = "lost"
        elif (
            spread < self.confident_spread
            and heading_spread < self.confident_heading
            and quality >= self.reset_quality
        ):
            block = "localised"
        return PoseEstimate(x_, y_, theta_, spread, block)

    def __repr__(self) -> str:
        x, y, theta, spread, _ = self._summary()
        return (
            f"<Localiser at ({x:.2f}, {y:.2f}, {theta:.2f}) spread {spread:.2f} m, "
            f"{self.n} particles>"
        )


class LazyPoseEstimate:
    """A :class:`PoseEstimate` of a localiser's belief at the moment this was made, worked
    out on first read and kept. It holds the belief's arrays, which the filter replaces but
    never changes in place, so a late read gives what :meth:`Localiser.estimate` would have
    given then. It reads like the estimate (fields, indexing, equality, ``repr``), and
    ``item()`` is the estimate itself (a trace records that). The fields are slots, filled
    when the estimate is worked out: a controller reads them every tick, and after the first
    read each is a plain attribute look-up."""

    __slots__ = ("_source", "_value", "block", "spread", "theta", "x", "y")

    x: float
    y: float
    theta: float
    spread: float
    block: LocaliserBlock

    def __init__(self, localiser: Localiser) -> None:
        self._source: tuple[Any, ...] | None = (
            localiser,
            localiser._x,
            localiser._y,
            localiser._theta,
            localiser._w,
            localiser._mirror,
            localiser._pending,
            localiser._quality,
        )
        self._value: PoseEstimate | None = None

    def item(self) -> PoseEstimate:
        """The estimate (worked out now if it was not yet)."""
        value = self._value
        if value is None:
            assert self._source is not None
            localiser, *belief = self._source
            value = self._value = localiser._estimate_of(*belief)
            self._source = None
            self.x, self.y, self.theta, self.spread, self.block = value
        return value

    def __getattr__(self, name: str) -> Any:
        """A field read before the estimate was worked out (the slot is empty until then)."""
        if name in PoseEstimate._fields:
            return getattr(self.item(), name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __iter__(self) -> Iterator[Any]:
        return iter(self.item())

    def __len__(self) -> int:
        return len(PoseEstimate._fields)

    def __getitem__(self, index: int) -> Any:
        return self.item()[index]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, LazyPoseEstimate):
            other = other.item()
        return self.item() == other

    def __hash__(self) -> int:
        return hash(self.item())

    def __repr__(self) -> str:
        return repr(self.item())


def _moved(
    x: FloatArray,
    y: FloatArray,
    theta: FloatArray,
    pending: tuple[float, float, float, float, float],
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The particles moved by the pending motion, noise-free."""
    dx, dy, dtheta, _, _ = pending
    if not (dx or dy or dtheta):
        return x, y, theta
    c, s = np.cos(theta), np.sin(theta)
    return x + c * dx - s * dy, y + s * dx + c * dy, _wrap(theta + dtheta)


def _squared_distance(x: FloatArray, y: FloatArray, mx: float, my: float) -> FloatArray:
    """``(x - mx)² + (y - my)²``, in place on two temporaries."""
    gap_x = x - mx
    gap_x *= gap_x
    gap_y = y - my
    gap_y *= gap_y
    gap_x += gap_y
    return gap_x


def _wrap(angle: FloatArray) -> FloatArray:
    """Angles into [-π, π)."""
    wrapped: FloatArray = (angle + math.pi) % (2.0 * math.pi) - math.pi
    return wrapped
