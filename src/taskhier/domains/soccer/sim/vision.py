"""What a 2010 Nao's vision reports: one camera image at a time, 30 frames a second, from the
camera's real pose, with noise, misses, range limits, occlusion and false detections.

**Cameras.** The head's yaw and pitch aim two cameras (REFERENCE.md): the top one looks along
the head (1.2° down), the bottom one is pitched 40° further down; each sees 47.8° × 36.8°. The
2010 Nao (V3) could stream only one of them at a time, so the controller chooses the camera
(`JointCommand.camera`, as rUNSWift's ``WhichCamera`` skill did); ``camera=None`` in
:meth:`Vision.observe` looks through both at once (the benign profile). The camera's pose is
taken at each frame: where the pelvis is (it rocks with the walk), how high it stands (bent
legs lower it) and how far the torso is tilted: a fallen robot lies with its camera about
0.1 m above the carpet, pitched ±90°, and sees the sky or the carpet under its face.

**What is seen.** A thing is seen when some part of it lies inside the camera's view, within
the detection range for its kind (:attr:`Camera.ranges`: a 65 mm ball is a few pixels wide at
5 m), and no robot stands in front of it (robots are opaque cylinders of
:data:`OCCLUDER_RADIUS` and :data:`OCCLUDER_HEIGHT`; an object is hidden when a nearer robot
covers its bearing and rises above the object's top in the image). Each seen thing is missed
with a probability growing with distance, and measured with noise growing with distance.

**Labels.** Only what colour segmentation could tell (see :class:`Sighting`): goal posts by
colour, and left or right only when both posts of the goal are in the image or the post's top
(where the crossbar starts) is, as rUNSWift's 2010 goal detection told them apart; robots by
jersey colour; field lines as anonymous points, corners by shape, the centre circle by its
centre.

**Clutter.** Each frame may add false detections (an orange shirt for a ball, a yellow or blue
thing by the field for a post, a white spot for a line point) at :attr:`Noise.false_rate` per
kind, placed at random inside the image.

Sightings are relative to the robot: distance on the ground from the pelvis, bearing from its
heading.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from taskhier.domains.soccer.sim.field import FieldGeometry

FRAME_RATE = 30.0
#: Camera indices, as rUNSWift's ``WhichCamera`` numbered them.
TOP_CAMERA = 0
BOTTOM_CAMERA = 1
#: Robots hide what is behind them as cylinders of this radius and height (m).
OCCLUDER_RADIUS = 0.1
OCCLUDER_HEIGHT = 0.58
#: The camera of a fallen robot, lying on the carpet (m).
FALLEN_CAMERA_HEIGHT = 0.1
#: Field lines are looked for at points this far apart (m) along the paint.
LINE_SPACING = 0.1
#: At most this many line points are reported per image (a line detector keeps a few).
MAX_LINE_POINTS = 8
#: The centre circle is recognised when at least this many of its points are in the image.
CIRCLE_MIN_POINTS = 6
#: Angle (rad) by which a robot's cone must miss the image's for everything in the image to
#: skip its occlusion test: far above the rounding of the angle and dot-product tests (about
#: 1e-14 rad).
_CONE_SLACK = 1e-6

FloatArray = npt.NDArray[np.float64]
#: π and 2π for the angle wraps (written out in the loops: a call costs more than the wrap).
_PI = math.pi
_TAU = 2 * math.pi
#: Something found in an image, before its noise: kind, ident, distance, bearing, side.
_Found = tuple[str, str, float, float, str | None]


def _default_ranges() -> dict[str, float]:
    return {"ball": 5.0, "post": 7.5, "robot": 3.5, "line": 2.5, "corner": 2.5, "circle": 3.0}


@dataclass(frozen=True)
class Camera:
    """The Nao H21 cameras; angles in radians, pitch positive looking down. ``height`` is the
    camera's height standing straight; ``ranges`` the detection range by sighting kind (m)."""

    horizontal_fov: float = math.radians(47.8)
    vertical_fov: float = math.radians(36.8)
    height: float = 0.48
    tilts: tuple[float, ...] = (math.radians(1.2), math.radians(40.0))
    max_range: float = 7.5
    ranges: dict[str, float] = field(default_factory=_default_ranges)


@dataclass(frozen=True)
class WorldObject:
    """Something on the field that can be seen: a vertical extent from `bottom` to `top`.
    ``ident`` is what vision can tell of it (a colour); ``side`` a post's left or right."""

    kind: str
    ident: str
    x: float
    y: float
    bottom: float
    top: float
    side: str | None = None


class Sighting(NamedTuple):
    """One thing seen in one frame, relative to the robot (noisy), labelled only as far as a
    2010 vision system could tell. An immutable record (a named tuple: a match makes about
    ten of them per image, and a tuple is built several times faster than a frozen
    dataclass).

    ``kind`` and ``ident``:

    - ``"ball"``, ``"ball"``;
    - ``"post"``, its colour ``"blue"`` or ``"yellow"``; ``side`` is ``"left"`` or ``"right"``
      (as seen facing that goal from the field) when it can be told, else ``None``;
    - ``"robot"``, its jersey colour ``"blue"`` or ``"red"`` (not which player);
    - ``"line"``, ``""``: a point on a field line (which line is not known);
    - ``"corner"``, the intersection's shape ``"L"``, ``"T"`` or ``"X"`` (not which one);
    - ``"circle"``, ``""``: the centre of the centre circle.

    ``distance`` is on the ground (m) and ``bearing`` from the robot's heading (rad).
    """

    kind: str
    ident: str
    distance: float
    bearing: float
    side: str | None = None


@dataclass(frozen=True)
class Noise:
    """Distance noise and misses grow with distance; line features are measured less well
    than objects; ``false_rate`` is the chance per image and kind of a false detection."""

    distance_base: float = 0.02
    distance_per_metre: float = 0.06
    bearing: float = math.radians(2.0)
    miss: float = 0.03
    miss_per_metre: float = 0.02
    line_base: float = 0.03
    line_per_metre: float = 0.08
    line_bearing: float = math.radians(3.0)
    false_rate: float = 0.0


@dataclass(frozen=True)
class FieldFeatures:
    """The painted field as vision looks for it: points along every line and the circle, the
    corners with their shapes, and the circle's points apart (to recognise it)."""

    line_x: FloatArray
    line_y: FloatArray
    circle_x: FloatArray
    circle_y: FloatArray
    corners: tuple[tuple[float, float, str], ...]
    circle_radius: float
    #: ``line_x`` and ``line_y`` as Python floats, for the point-by-point tests.
    points_x: tuple[float, ...] = field(init=False, repr=False, compare=False)
    points_y: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "points_x", tuple(self.line_x.tolist()))
        object.__setattr__(self, "points_y", tuple(self.line_y.tolist()))

    @staticmethod
    def of(geometry: FieldGeometry, spacing: float = LINE_SPACING) -> FieldFeatures:
        """Sample ``geometry``'s lines every ``spacing`` m."""
        xs: list[float] = []
        ys: list[float] = []
        for x0, y0, x1, y1 in geometry.line_segments():
            count = max(1, round(math.hypot(x1 - x0, y1 - y0) / spacing))
            for i in range(count + 1):
                t = i / count
                xs.append(x0 + t * (x1 - x0))
                ys.append(y0 + t * (y1 - y0))
        r = geometry.centre_circle_radius
        around = max(8, round(2 * math.pi * r / spacing))
        angles = np.arange(around) * (2 * math.pi / around)
        cx, cy = r * np.cos(angles), r * np.sin(angles)
        return FieldFeatures(
            line_x=np.concatenate([np.array(xs), cx]),
            line_y=np.concatenate([np.array(ys), cy]),
            circle_x=cx,
            circle_y=cy,
            corners=geometry.corners(),
            circle_radius=r,
        )


class CameraPose(NamedTuple):
    """Where an image is taken from: the pelvis's ground point ``(x, y)`` and heading, the
    head's yaw, the camera's height and the pitch of the head (positive down) plus the
    torso's tilt (a fallen robot's ±π/2). A named tuple: one is made per image, and a tuple
    is built three times faster than a frozen dataclass."""

    x: float
    y: float
    heading: float
    head_yaw: float
    pitch: float
    height: float


class Vision:
    """Produces sightings at 30 Hz from the camera's pose.

    ``post_sides`` is ``"seen"`` (left/right only when it can be told) or ``"always"`` (every
    post labelled, the benign profile).
    """

    def __init__(
        self,
        rng: np.random.Generator,
        camera: Camera | None = None,
        noise: Noise | None = None,
        *,
        post_sides: str = "seen",
    ) -> None:
        if post_sides not in ("seen", "always"):
            raise ValueError(f"post_sides must be 'seen' or 'always', got {post_sides!r}")
        self.rng = rng
        self.camera = camera or Camera()
        self.noise = noise or Noise()
        self.post_sides = post_sides
        self._last_frame = -1

    def frame_due(self, time: float) -> bool:
        """True once per camera frame (the first tick at or after each 1/30 s)."""
        frame = math.floor(time * FRAME_RATE + 1e-9)
        if frame == self._last_frame:
            return False
        self._last_frame = frame
        return True

    # ----------------------------------------------------------------- geometry
    def _tilts(self, camera: int | None) -> tuple[float, ...]:
        tilts = self.camera.tilts
        return tilts if camera is None else (tilts[camera],)

    def _in_view(
        self,
        view: CameraPose,
        tilts: tuple[float, ...],
        distance: float,
        bearing: float,
        bottom: float,
        top: float,
        half_size: float = 0.0,
    ) -> bool:
        """Whether a vertical extent [bottom, top] at ``distance`` and field ``bearing`` (from
        the pelvis's heading) reaches into the image of one of ``tilts``."""
        if abs(_wrap(bearing - view.head_yaw)) > self.camera.horizontal_fov / 2 + half_size:
            return False
        return self._in_band(view, tilts, distance, bottom, top)

    def _in_band(
        self, view: CameraPose, tilts: tuple[float, ...], distance: float, bottom: float, top: float
    ) -> bool:
        """`_in_view`'s test of the image's top and bottom edges alone (the caller has tested
        its sides)."""
        ground = max(distance, 1e-6)
        low = math.atan2(view.height - top, ground)
        high = math.atan2(view.height - bottom, ground)
        half = self.camera.vertical_fov / 2
        for tilt in tilts:
            centre = view.pitch + tilt
            if high >= centre - half and low <= centre + half:
                return True
        return False

    def _top_in_view(
        self, view: CameraPose, tilts: tuple[float, ...], d: float, top: float
    ) -> bool:
        angle = math.atan2(view.height - top, max(d, 1e-6))
        half = self.camera.vertical_fov / 2
        return any(abs(angle - (view.pitch + tilt)) <= half for tilt in tilts)

    def visible(
        self,
        pose: tuple[float, float, float],
        head_yaw: float,
        head_pitch: float,
        thing: WorldObject,
        *,
        camera: int | None = None,
    ) -> bool:
        """Whether any part of `thing` lies inside the chosen camera's view (both with
        ``camera=None``), standing upright, ignoring occlusion."""
        view = CameraPose(pose[0], pose[1], pose[2], head_yaw, head_pitch, self.camera.height)
        dx, dy = thing.x - pose[0], thing.y - pose[1]
        distance = math.hypot(dx, dy)
        if distance > self.camera.max_range:
            return False
        bearing = _wrap(math.atan2(dy, dx) - pose[2])
        return self._in_view(view, self._tilts(camera), distance, bearing, thing.bottom, thing.top)

    # ----------------------------------------------------------------- one image
    def observe(
        self,
        pose: tuple[float, float, float],
        head_yaw: float,
        head_pitch: float,
        things: Sequence[WorldObject],
        *,
        camera: int | None = None,
        height: float | None = None,
        torso_pitch: float = 0.0,
        occluders: Sequence[tuple[float, float]] = (),
        features: FieldFeatures | None = None,
    ) -> list[Sighting]:
        """Noisy sightings of one image: of ``things`` and, with ``features``, of the field's
        lines. ``camera`` is the one streaming (None: both); ``height`` the camera's height
        (default standing); ``occluders`` the other robots' ground points."""
        cam = self.camera
        if height is None:
            height = cam.height
        x, y, heading = pose[0], pose[1], pose[2]
        view = CameraPose(x, y, heading, head_yaw, head_pitch + torso_pitch, height)
        tilts = self._tilts(camera)
        blockers = self._blockers(view, occluders)
        seen: list[Sighting] = []
        found: list[_Found] = []
        visible_posts: list[tuple[WorldObject, float, float, bool]] = []
        half_width = cam.horizontal_fov / 2
        range_of, max_range = cam.ranges.get, cam.max_range
        hypot, atan2, pi, tau = math.hypot, math.atan2, _PI, _TAU
        for thing in things:
            dx, dy = thing.x - x, thing.y - y
            distance = hypot(dx, dy)
            if distance > range_of(thing.kind, max_range):
                continue
            bearing = (atan2(dy, dx) - heading + pi) % tau - pi  # _wrap, written out
            # _in_view's side test, without the call for the many things beside the image.
            if abs((bearing - head_yaw + pi) % tau - pi) > half_width:
                continue
            if not self._in_band(view, tilts, distance, thing.bottom, thing.top):
                continue
            if blockers and _hidden(view, blockers, distance, bearing, thing.top):
                continue
            if thing.kind == "post":
                top = self._top_in_view(view, tilts, distance, thing.top)
                visible_posts.append((thing, distance, bearing, top))
                continue
            found.append((thing.kind, thing.ident, distance, bearing, None))
        for thing, distance, bearing, top in visible_posts:
            pair = sum(1 for other, *_ in visible_posts if other.ident == thing.ident) > 1
            told = self.post_sides == "always" or pair or top
            side = thing.side if told else None
            found.append(("post", thing.ident, distance, bearing, side))
        noise = self.noise
        self._report(seen, found, noise.distance_base, noise.distance_per_metre, noise.bearing)
        if features is not None:
            self._lines(seen, view, tilts, blockers, features)
        if self.noise.false_rate > 0.0:
            self._clutter(seen, view, tilts, features is not None)
        return seen

    def _blockers(
        self, view: CameraPose, occluders: Sequence[tuple[float, float]]
    ) -> list[tuple[float, float, float, float]]:
        """Per occluding robot that can hide something in the image: (distance, bearing,
        angular half-width, top elevation). A robot whose cone misses the image's by more
        than any rounding hides nothing that passed the image's side test (everything that
        is tested against the robots has): it is left out."""
        out = []
        x, y, heading, head_yaw = view.x, view.y, view.heading, view.head_yaw
        rise = OCCLUDER_HEIGHT - view.height
        half_width = self.camera.horizontal_fov / 2
        hypot, atan2, asin, pi, tau = math.hypot, math.atan2, math.asin, _PI, _TAU
        for ox, oy in occluders:
            dx, dy = ox - x, oy - y
            d = hypot(dx, dy)
            if d <= OCCLUDER_RADIUS:
                continue
            bearing = (atan2(dy, dx) - heading + pi) % tau - pi  # _wrap, written out
            width = asin(min(1.0, OCCLUDER_RADIUS / d))
            if abs((bearing - head_yaw + pi) % tau - pi) > half_width + width + _CONE_SLACK:
                continue
            out.append((d, bearing, width, atan2(rise, d)))
        return out

    def _report(
        self,
        seen: list[Sighting],
        found: list[_Found],
        base: float,
        per_metre: float,
        spread: float,
    ) -> None:
        """Report each of ``found`` in turn, with distance noise ``base + per_metre *
        distance`` and bearing noise ``spread``, unless it is missed (more often the farther
        it is). The noise figures are read once for all of them."""
        noise = self.noise
        miss, miss_per_metre = noise.miss, noise.miss_per_metre
        rng = self.rng
        uniform, normal = rng.random, rng.standard_normal
        add = seen.append
        for kind, ident, distance, bearing, side in found:
            if uniform() < miss + miss_per_metre * distance:
                continue
            # ``0.0 + sigma * z`` is what ``rng.normal(0.0, sigma)`` returns, from the same draw.
            measured = distance + (0.0 + (base + per_metre * distance) * normal())
            bearing = _wrap(bearing + (0.0 + spread * normal()))
            add(Sighting(kind, ident, measured if measured > 0.0 else 0.0, bearing, side))

    def _lines(
        self,
        seen: list[Sighting],
        view: CameraPose,
        tilts: tuple[float, ...],
        blockers: list[tuple[float, float, float, float]],
        features: FieldFeatures,
    ) -> None:
        """Line points, corners and the centre circle in this image."""
        ranges = self.camera.ranges
        noise = self.noise
        base, per_metre, spread = noise.line_base, noise.line_per_metre, noise.line_bearing
        line_range = ranges["line"]
        centre = math.hypot(view.x, view.y)
        reach = line_range
        if centre <= ranges["circle"]:
            reach = max(reach, ranges["circle"] + features.circle_radius)
        visible, d = self._ground_points(view, tilts, blockers, features, reach)
        circle_from = len(features.line_x) - len(features.circle_x)
        circle_seen = len(visible) - bisect.bisect_left(visible, circle_from)
        if centre <= ranges["circle"] and circle_seen >= CIRCLE_MIN_POINTS:
            bearing = _wrap(math.atan2(-view.y, -view.x) - view.heading)
            # Reported before the line points are picked (the pick draws from the same rng).
            self._report(seen, [("circle", "", centre, bearing, None)], base, per_metre, spread)
        near = [
            (i, distance) for i, distance in zip(visible, d, strict=True) if distance <= line_range
        ]
        if len(near) > MAX_LINE_POINTS:
            chosen = self.rng.choice(len(near), MAX_LINE_POINTS, replace=False).tolist()
            near = [near[j] for j in sorted(chosen)]  # sorted() is np.sort's order, cheaper
        xs, ys = features.points_x, features.points_y
        x, y, heading, head_yaw = view.x, view.y, view.heading, view.head_yaw
        hypot, atan2, pi, tau = math.hypot, math.atan2, _PI, _TAU
        found: list[_Found] = []
        for i, distance in near:
            bearing = (atan2(ys[i] - y, xs[i] - x) - heading + pi) % tau - pi  # _wrap
            found.append(("line", "", distance, bearing, None))
        corner_range = ranges["corner"]
        half_width = self.camera.horizontal_fov / 2
        for cx, cy, shape in features.corners:
            dx, dy = cx - x, cy - y
            distance = hypot(dx, dy)
            if distance > corner_range:
                continue
            bearing = (atan2(dy, dx) - heading + pi) % tau - pi  # _wrap
            # _in_view's side test first, as for the things: most corners in range fail it.
            if abs((bearing - head_yaw + pi) % tau - pi) > half_width:
                continue
            if self._in_band(view, tilts, distance, 0.0, 0.0) and not (
                blockers and _hidden(view, blockers, distance, bearing, 0.0)
            ):
                found.append(("corner", shape, distance, bearing, None))
        self._report(seen, found, base, per_metre, spread)

    def _ground_points(
        self,
        view: CameraPose,
        tilts: tuple[float, ...],
        blockers: list[tuple[float, float, float, float]],
        features: FieldFeatures,
        reach: float,
    ) -> tuple[list[int], list[float]]:
        """The line points within ``reach`` that are in the image and not hidden (indices
        into the features' arrays, in order) and their distances. The image's edges are
        tested as dot products and distance bands, which is what the angles mean: over all
        points at once; the robots in front then over the few points left, one by one with
        the float operations the array test would do."""
        cam = self.camera
        half = cam.vertical_fov / 2
        height = view.height
        bands = []
        for tilt in tilts:
            low, high = view.pitch + tilt - half, view.pitch + tilt + half
            if low >= 0.5 * math.pi or high <= 0.0:
                continue
            near = height / math.tan(high) if high < 0.5 * math.pi else 0.0
            bands.append((near, height / math.tan(low) if low > 0.0 else math.inf))
        if not bands:
            return [], []
        x, y = view.x, view.y
        dx = features.line_x - x
        dy = features.line_y - y
        d = np.sqrt(dx * dx + dy * dy)
        look = view.heading + view.head_yaw
        half_width = cam.horizontal_fov / 2
        mask = dx * math.cos(look) + dy * math.sin(look) >= d * math.cos(half_width)
        mask &= d <= reach
        if len(bands) == 1:
            near, far = bands[0]
            mask &= d >= near
            if far < math.inf:
                mask &= d <= far
        else:
            band = np.zeros_like(mask)
            for near, far in bands:
                band |= (d >= near) & (d <= far)
            mask &= band
        visible: list[int] = np.flatnonzero(mask).tolist()
        distances: list[float] = d[mask].tolist()
        cones = []
        for bd, bb, width, _ in blockers:
            # A robot beyond every point hides none of them (one clear of the image is not
            # among the blockers): its test below would hide no point.
            if bd >= reach:
                continue
            direction = view.heading + bb
            cones.append((bd, math.cos(direction), math.sin(direction), math.cos(width)))
        if not cones or not visible:
            return visible, distances
        xs, ys = features.points_x, features.points_y
        shown: list[int] = []
        shown_distances: list[float] = []
        for i, distance in zip(visible, distances, strict=True):
            px = xs[i] - x
            py = ys[i] - y
            for bd, cos_b, sin_b, cos_w in cones:
                if distance > bd and px * cos_b + py * sin_b > distance * cos_w:
                    break
            else:
                shown.append(i)
                shown_distances.append(distance)
        return shown, shown_distances

    def _clutter(
        self, seen: list[Sighting], view: CameraPose, tilts: tuple[float, ...], lines: bool
    ) -> None:
        """False detections: per kind, with probability ``false_rate``, one thing that is not
        there, somewhere in the image (on the ground within the kind's range)."""
        rng = self.rng
        rate = self.noise.false_rate
        kinds = [("ball", "ball"), ("post", "blue"), ("post", "yellow"), ("robot", "red")]
        if lines:
            kinds.append(("line", ""))
        cam = self.camera
        for kind, ident in kinds:
            if rng.random() >= rate:
                continue
            bearing = _wrap(view.head_yaw + rng.uniform(-0.5, 0.5) * cam.horizontal_fov)
            tilt = tilts[int(rng.integers(len(tilts)))]
            depression = view.pitch + tilt + rng.uniform(-0.5, 0.5) * cam.vertical_fov
            if depression <= 0.02:
                distance = float(rng.uniform(0.5, cam.ranges[kind]))
            else:
                distance = min(cam.ranges[kind], view.height / math.tan(depression))
            seen.append(Sighting(kind, ident, distance, bearing))


def _hidden(
    view: CameraPose,
    blockers: list[tuple[float, float, float, float]],
    distance: float,
    bearing: float,
    top: float,
) -> bool:
    """Whether a nearer robot covers ``bearing`` and rises above the object's top."""
    if not blockers:
        return False
    elevation = math.atan2(top - view.height, max(distance, 1e-6))
    for d, b, width, rim in blockers:
        if d < distance and abs(_wrap(bearing - b)) < width and rim >= elevation:
            return True
    return False


def _wrap(angle: float) -> float:
    return (angle + _PI) % _TAU - _PI
