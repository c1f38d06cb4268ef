"""Scenes for the perception tests: the simulator's ball and walk, and a 2010 vision made from
a field map's own geometry (posts by colour and told side, anonymous line points, corners by
shape, the circle centre, misses, noise and false detections), seen by a scripted robot."""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass, field

import numpy as np

from taskhier.domains.soccer.nao.sway import SLIP
from taskhier.domains.soccer.sim.ball import Ball
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import FRAME_RATE, Sighting, WorldObject
from taskhier.perception import FEATURE_NOISE, POST_NOISE, FieldMap, Localiser, field_map
from taskhier.perception.localiser import SensorNoise

MAP = field_map(DEFAULT_FIELD)
ALL_KINDS = frozenset({"post", "line", "corner", "circle"})
HALF_FOV = math.radians(47.8) / 2.0
RANGES = {"post": 7.5, "line": 2.5, "corner": 2.5, "circle": 3.0}
NEAREST_GROUND = 0.2
"""The two cameras together see the ground from this far ahead of the feet (m)."""


def ball_object(ball: Ball) -> WorldObject:
    """The ball as the simulator's vision sees it."""
    return WorldObject("ball", "ball", ball.x, ball.y, 0.0, 2.0 * ball.radius)


def wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


def mirrored(pose: tuple[float, float, float]) -> tuple[float, float, float]:
    """The pose turned 180 degrees about the centre spot: lines and corners look the same."""
    return (-pose[0], -pose[1], wrap(pose[2] + math.pi))


def relative(pose: tuple[float, float, float], px: float, py: float) -> tuple[float, float]:
    """Distance and bearing of a field point from ``pose``."""
    dx, dy = px - pose[0], py - pose[1]
    return math.hypot(dx, dy), wrap(math.atan2(dy, dx) - pose[2])


def line_points(fmap: FieldMap, spacing: float = 0.1) -> np.ndarray:
    """Points every ``spacing`` m along the map's lines and its circle, as an (n, 2) array."""
    points = []
    for x0, y0, x1, y1 in fmap.lines:
        count = max(1, round(math.hypot(x1 - x0, y1 - y0) / spacing))
        t = np.linspace(0.0, 1.0, count + 1)
        points.append(np.stack([x0 + t * (x1 - x0), y0 + t * (y1 - y0)], axis=1))
    around = np.linspace(0.0, 2.0 * math.pi, round(2.0 * math.pi * fmap.circle_radius / spacing))
    cx, cy = fmap.circle_centre
    r = fmap.circle_radius
    points.append(np.stack([cx + r * np.cos(around), cy + r * np.sin(around)], axis=1))
    return np.concatenate(points)


@dataclass
class FieldVision:
    """Sightings labelled as 2010 vision could, from ``fmap``'s geometry: things within the
    camera's 47.8° across the head's yaw and within a range per kind, each missed with
    probability 0.03 + 0.02 d, measured with the localiser's default noise models. A post's
    side is told when both posts of its goal are in the image. At most ``max_lines`` line
    points per frame. ``clutter``: per frame, the chance of one false post (random colour,
    no side) and of one false line point, anywhere in the image."""

    rng: np.random.Generator
    kinds: Collection[str] = ALL_KINDS
    clutter: float = 0.0
    max_lines: int = 6
    fmap: FieldMap = MAP
    _lines: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._lines = line_points(self.fmap)

    def observe(self, pose: tuple[float, float, float], head_yaw: float) -> list[Sighting]:
        """One frame's sightings from ``pose`` with the head turned by ``head_yaw``."""
        seen: list[Sighting] = []
        if "post" in self.kinds:
            self._posts(pose, head_yaw, seen)
        if "line" in self.kinds:
            self._line_points(pose, head_yaw, seen)
        if "corner" in self.kinds:
            for shape, where in self.fmap.corners.items():
                for x, y in where:
                    self._feature(pose, head_yaw, "corner", shape, x, y, seen)
        if "circle" in self.kinds:
            self._feature(pose, head_yaw, "circle", "", *self.fmap.circle_centre, seen)
        if self.clutter and self.rng.random() < self.clutter:
            colour = "blue" if self.rng.random() < 0.5 else "yellow"
            seen.append(self._false(head_yaw, "post", colour, 1.0, 5.0))
        if self.clutter and self.rng.random() < self.clutter:
            seen.append(self._false(head_yaw, "line", "", NEAREST_GROUND, RANGES["line"]))
        return seen

    def _in_view(self, distance: float, bearing: float, head_yaw: float, kind: str) -> bool:
        near = 0.0 if kind == "post" else NEAREST_GROUND
        return near <= distance <= RANGES[kind] and abs(wrap(bearing - head_yaw)) <= HALF_FOV

    def _missed(self, distance: float) -> bool:
        return bool(self.rng.random() < 0.03 + 0.02 * distance)

    def _measure(self, distance: float, bearing: float, noise: SensorNoise) -> tuple[float, float]:
        sigma = noise.base + noise.per_metre * distance
        measured = max(0.0, distance + float(self.rng.normal(0.0, sigma)))
        return measured, wrap(bearing + float(self.rng.normal(0.0, noise.bearing)))

    def _posts(
        self, pose: tuple[float, float, float], head_yaw: float, seen: list[Sighting]
    ) -> None:
        for colour in sorted({c for c, _ in self.fmap.posts}):
            visible = []
            for (c, side), (x, y) in sorted(self.fmap.posts.items()):
                d, b = relative(pose, x, y)
                if c == colour and self._in_view(d, b, head_yaw, "post"):
                    visible.append((side, d, b))
            told = len(visible) == 2
            for side, d, b in visible:
                if not self._missed(d):
                    measured = self._measure(d, b, POST_NOISE)
                    seen.append(Sighting("post", colour, *measured, side if told else None))

    def _line_points(
        self, pose: tuple[float, float, float], head_yaw: float, seen: list[Sighting]
    ) -> None:
        x, y, theta = pose
        dx, dy = self._lines[:, 0] - x, self._lines[:, 1] - y
        d = np.hypot(dx, dy)
        b = np.remainder(np.arctan2(dy, dx) - theta - head_yaw + math.pi, 2 * math.pi) - math.pi
        inside = np.flatnonzero(
            (d >= NEAREST_GROUND) & (d <= RANGES["line"]) & (np.abs(b) <= HALF_FOV)
        )
        if len(inside) > self.max_lines:
            inside = self.rng.choice(inside, size=self.max_lines, replace=False)
        for i in inside:
            if not self._missed(float(d[i])):
                measured = self._measure(float(d[i]), float(b[i]) + head_yaw, FEATURE_NOISE)
                seen.append(Sighting("line", "", *measured))

    def _feature(
        self,
        pose: tuple[float, float, float],
        head_yaw: float,
        kind: str,
        ident: str,
        x: float,
        y: float,
        seen: list[Sighting],
    ) -> None:
        d, b = relative(pose, x, y)
        if self._in_view(d, b, head_yaw, kind) and not self._missed(d):
            seen.append(Sighting(kind, ident, *self._measure(d, b, FEATURE_NOISE)))

    def _false(self, head_yaw: float, kind: str, ident: str, near: float, far: float) -> Sighting:
        bearing = wrap(head_yaw + float(self.rng.uniform(-HALF_FOV, HALF_FOV)))
        return Sighting(kind, ident, float(self.rng.uniform(near, far)), bearing)


@dataclass
class ScriptedWalk:
    """A robot's true pose, moved like a simulated body: by SLIP × the odometry it reports,
    the step taken in the frame of the heading before it."""

    pose: tuple[float, float, float]

    def step(self, forward: float, left: float, turn: float) -> tuple[float, float, float]:
        """Walk one tick; the odometry (before slip), as in a `SensorFrame`."""
        x, y, theta = self.pose
        c, s = math.cos(theta), math.sin(theta)
        self.pose = (
            x + SLIP * (c * forward - s * left),
            y + SLIP * (s * forward + c * left),
            wrap(theta + SLIP * turn),
        )
        return forward, left, turn

    def relative(self, px: float, py: float) -> tuple[float, float]:
        """A field point in this robot's frame (ahead, left)."""
        x, y, theta = self.pose
        c, s = math.cos(theta), math.sin(theta)
        return c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y)


@dataclass
class Run:
    """Per camera frame of a localisation run: time, true pose, position error, heading
    error, block."""

    times: list[float] = field(default_factory=list)
    truths: list[tuple[float, float, float]] = field(default_factory=list)
    errors: list[float] = field(default_factory=list)
    heading_errors: list[float] = field(default_factory=list)
    blocks: list[str] = field(default_factory=list)

    def between(self, start: float, end: float = math.inf) -> list[float]:
        return [e for t, e in zip(self.times, self.errors, strict=True) if start <= t < end]


START = (-0.5, -1.2, 0.0)
"""The walk: a circle of radius 1.2 m round (-0.5, 0), at 0.24 m/s and 0.2 rad/s."""


def localise_walking(
    seed: int,
    seconds: float,
    start: tuple[float, float, float] | None,
    *,
    kinds: Collection[str] = ALL_KINDS,
    later: tuple[float, Collection[str]] | None = None,
    clutter: float = 0.0,
    kidnap: tuple[float, tuple[float, float, float]] | None = None,
    localiser: Localiser | None = None,
) -> tuple[Run, Localiser]:
    """Walk the circle from :data:`START` sweeping the head ±1.6 rad every 3 s, seeing the
    ``kinds`` through :class:`FieldVision` (``later``: from that time on, those kinds); feed
    a seeded localiser started at ``start`` (uniform if None), or ``localiser`` as it is.
    ``kidnap``: at that time, move the robot silently to that pose."""
    vision = FieldVision(np.random.default_rng([seed, 1]), kinds=kinds, clutter=clutter)
    if localiser is None:
        localiser = Localiser(MAP, rng=seed)
        localiser.reset(start)
    walk = ScriptedWalk(START)
    run = Run()
    odometry = (0.24 * TICK / SLIP, 0.0, 0.2 * TICK / SLIP)
    frame = -1
    for tick in range(1, round(seconds / TICK) + 1):
        now = round(tick * TICK, 9)
        localiser.predict(walk.step(*odometry), SLIP)
        if kidnap is not None and abs(now - kidnap[0]) < 1e-9:
            walk.pose = kidnap[1]
        if later is not None and abs(now - later[0]) < 1e-9:
            vision.kinds = later[1]
        if math.floor(now * FRAME_RATE + 1e-9) == frame:
            continue
        frame = math.floor(now * FRAME_RATE + 1e-9)
        yaw = 1.6 * math.sin(2.0 * math.pi * now / 3.0)
        localiser.update(vision.observe(walk.pose, yaw))
        x, y, theta = localiser.pose
        run.times.append(now)
        run.truths.append(walk.pose)
        run.errors.append(math.hypot(x - walk.pose[0], y - walk.pose[1]))
        run.heading_errors.append(abs(wrap(theta - walk.pose[2])))
        run.blocks.append(localiser.block())
    return run, localiser


def mass_near(localiser: Localiser, pose: tuple[float, float, float], radius: float = 0.5) -> float:
    """The belief's weight within ``radius`` m and 0.5 rad of ``pose``, counting each
    particle's mirror image with its mirror probability."""
    p, w, mirror = localiser.particles, localiser.weights, localiser.mirror_probability
    total = 0.0
    for share, (x, y, theta) in ((1.0 - mirror, pose), (mirror, mirrored(pose))):
        close = np.hypot(p[:, 0] - x, p[:, 1] - y) < radius
        close &= np.abs(np.remainder(p[:, 2] - theta + math.pi, 2 * math.pi) - math.pi) < 0.5
        total += float((w * share)[close].sum())
    return total
