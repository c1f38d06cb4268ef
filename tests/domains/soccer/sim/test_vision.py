"""Vision sees only inside the cameras' field of view, at 30 Hz, with noise that grows."""

import math
import statistics

import numpy as np
import pytest

from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.vision import (
    BOTTOM_CAMERA,
    MAX_LINE_POINTS,
    OCCLUDER_HEIGHT,
    OCCLUDER_RADIUS,
    TOP_CAMERA,
    Camera,
    CameraPose,
    FieldFeatures,
    Noise,
    Vision,
    WorldObject,
    _hidden,
)

BALL = 0.0325


def ball_at(x: float, y: float) -> WorldObject:
    return WorldObject("ball", "ball", x, y, 0.0, 2 * BALL)


def vision(**noise: float) -> Vision:
    return Vision(np.random.default_rng(0), noise=Noise(**noise) if noise else None)


def test_only_objects_inside_the_horizontal_field_of_view_are_seen() -> None:
    eyes = vision()
    pose = (0.0, 0.0, 0.0)
    ahead, aside = ball_at(2.0, 0.0), ball_at(2.0, 2.0 * math.tan(math.radians(30)))
    assert eyes.visible(pose, 0.0, 0.0, ahead)
    assert not eyes.visible(pose, 0.0, 0.0, aside), "30° off-axis is outside ±23.9°"
    assert eyes.visible(pose, math.radians(30), 0.0, aside), "turning the head brings it in"
    assert not eyes.visible((0.0, 0.0, math.pi), 0.0, 0.0, ahead), "nothing is seen behind"


def test_a_near_ball_needs_the_bottom_camera_and_one_at_the_toes_a_lowered_head() -> None:
    both = Vision(np.random.default_rng(0))
    top_only = Vision(np.random.default_rng(0), camera=Camera(tilts=(math.radians(1.2),)))
    half_metre, toes = ball_at(0.5, 0.0), ball_at(0.15, 0.0)
    assert both.visible((0.0, 0.0, 0.0), 0.0, 0.0, half_metre), "the bottom camera sees it"
    assert not top_only.visible((0.0, 0.0, 0.0), 0.0, 0.0, half_metre)
    assert not both.visible((0.0, 0.0, 0.0), 0.0, 0.0, toes)
    assert both.visible((0.0, 0.0, 0.0), 0.0, math.radians(29.5), toes)


def test_tall_posts_are_seen_even_when_their_foot_is_out_of_view() -> None:
    post = WorldObject("post", "B-left", 1.0, 0.0, 0.0, 0.8)
    eyes = vision()
    assert eyes.visible((0.0, 0.0, 0.0), 0.0, math.radians(-30), post)


def test_frames_come_thirty_times_a_second() -> None:
    eyes = vision()
    frames = sum(eyes.frame_due(tick / 100) for tick in range(100))
    assert frames == 30


def test_noise_grows_with_distance_and_misses_happen() -> None:
    eyes = vision(miss=0.1, miss_per_metre=0.0)
    spreads = []
    for distance in (1.0, 4.0):
        readings = [
            s.distance
            for _ in range(2000)
            for s in eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, [ball_at(distance, 0.0)])
        ]
        assert 0.85 * 2000 < len(readings) < 0.95 * 2000, "about 10 % missed"
        assert statistics.fmean(readings) == pytest.approx(distance, rel=0.05)
        spreads.append(statistics.stdev(readings))
    assert spreads[1] > 2 * spreads[0]


def test_the_same_seed_sees_the_same_things() -> None:
    things = [ball_at(2.0, 0.3), WorldObject("robot", "B2", 3.0, -0.5, 0.0, 0.58)]
    runs = [
        Vision(np.random.default_rng(5)).observe((0.1, 0.0, 0.2), 0.1, 0.1, things)
        for _ in range(2)
    ]
    assert runs[0] == runs[1] and runs[0]


# --- the hostile parts: one camera, real pose, occlusion, labels, clutter -------------------


def post(colour: str, x: float, y: float, side: str) -> WorldObject:
    return WorldObject("post", colour, x, y, 0.0, 0.8, side)


def test_a_robot_standing_in_front_hides_the_ball_behind_it() -> None:
    eyes = vision(miss=0.0, miss_per_metre=0.0)
    ball = [ball_at(2.0, 0.0)]
    seen = eyes.observe((0.0, 0.0, 0.0), 0.0, 0.2, ball, camera=TOP_CAMERA)
    assert [s.kind for s in seen] == ["ball"]
    hidden = eyes.observe(
        (0.0, 0.0, 0.0), 0.0, 0.2, ball, camera=TOP_CAMERA, occluders=[(1.0, 0.05)]
    )
    assert hidden == [], "a robot 1 m ahead covers the ball 2 m ahead"
    aside = eyes.observe((0.0, 0.0, 0.0), 0.0, 0.2, ball, camera=TOP_CAMERA, occluders=[(1.0, 0.4)])
    assert [s.kind for s in aside] == ["ball"], "one beside the line of sight does not"
    behind = eyes.observe(
        (0.0, 0.0, 0.0), 0.0, 0.2, ball, camera=TOP_CAMERA, occluders=[(3.0, 0.0)]
    )
    assert [s.kind for s in behind] == ["ball"], "nor one behind the ball"


def test_one_camera_at_a_time_sees_only_its_own_band() -> None:
    eyes = vision(miss=0.0, miss_per_metre=0.0)
    near, far = [ball_at(0.5, 0.0)], [ball_at(3.0, 0.0)]
    assert eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, near, camera=BOTTOM_CAMERA)
    assert not eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, near, camera=TOP_CAMERA)
    assert eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, far, camera=TOP_CAMERA)
    assert not eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, far, camera=BOTTOM_CAMERA)


def test_a_fallen_robot_sees_sky_or_carpet_not_the_field() -> None:
    eyes = vision(miss=0.0, miss_per_metre=0.0)
    things = [
        ball_at(1.0, 0.0),
        post("yellow", 3.0, 0.7, "left"),
        post("yellow", 3.0, -0.7, "right"),
    ]
    features = FieldFeatures.of(DEFAULT_FIELD)
    for camera in (TOP_CAMERA, BOTTOM_CAMERA):
        for pitch in (math.pi / 2, -math.pi / 2):  # face down (off the lines), on its back
            seen = eyes.observe(
                (0.3, 0.3, 0.0), 0.0, 0.0, things, camera=camera, height=0.1,
                torso_pitch=pitch, features=features,
            )  # fmt: skip
            assert seen == [], (camera, pitch)


def test_a_post_seen_alone_is_ambiguous_and_a_pair_tells_left_from_right() -> None:
    eyes = vision(miss=0.0, miss_per_metre=0.0)
    left, right = post("yellow", 3.0, 0.7, "left"), post("yellow", 3.0, -0.7, "right")
    # Close to the goal, looking at its foot: one post in the image, its top out of it.
    alone = eyes.observe((2.0, 0.9, 0.0), 0.0, 0.45, [left, right], camera=TOP_CAMERA)
    assert [(s.ident, s.side) for s in alone] == [("yellow", None)]
    # From the centre both posts are in the image: each is told.
    pair = eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, [left, right], camera=TOP_CAMERA)
    assert sorted((s.ident, s.side) for s in pair) == [("yellow", "left"), ("yellow", "right")]
    benign = Vision(
        np.random.default_rng(0), noise=Noise(miss=0.0, miss_per_metre=0.0), post_sides="always"
    )
    told = benign.observe((2.0, 0.9, 0.0), 0.0, 0.45, [left, right], camera=TOP_CAMERA)
    assert [(s.ident, s.side) for s in told] == [("yellow", "left")]


def test_field_lines_give_line_points_corners_and_the_circle() -> None:
    eyes = vision(miss=0.0, miss_per_metre=0.0)
    features = FieldFeatures.of(DEFAULT_FIELD)
    # At the centre spot looking along the halfway line at the circle's crossing.
    seen = eyes.observe(
        (0.0, -1.2, math.pi / 2), 0.0, 0.3, [], camera=TOP_CAMERA, features=features
    )
    kinds = {s.kind for s in seen}
    assert {"line", "circle"} <= kinds
    assert sum(s.kind == "line" for s in seen) <= MAX_LINE_POINTS
    circle = next(s for s in seen if s.kind == "circle")
    assert circle.distance == pytest.approx(1.2, abs=0.4)
    corners = [s for s in seen if s.kind == "corner"]
    assert corners and all(s.ident in ("L", "T", "X") for s in corners)
    for s in seen:  # every line point lies near some painted line
        if s.kind != "line":
            continue
        x = s.distance * math.cos(s.bearing + math.pi / 2)
        y = -1.2 + s.distance * math.sin(s.bearing + math.pi / 2)
        gaps = [
            math.hypot(x - px, y - py)
            for px, py in zip(features.line_x, features.line_y, strict=True)
        ]
        assert min(gaps) < 0.5


def test_false_detections_come_at_the_set_rate() -> None:
    eyes = Vision(np.random.default_rng(3), noise=Noise(false_rate=0.05))
    images = 4000
    balls = sum(
        s.kind == "ball"
        for _ in range(images)
        for s in eyes.observe((0.0, 0.0, 0.0), 0.0, 0.0, [], camera=TOP_CAMERA)
    )
    assert 0.035 * images < balls < 0.065 * images, "about 5 % of empty images show a ball"
    clean = Vision(np.random.default_rng(3))
    assert not any(
        clean.observe((0.0, 0.0, 0.0), 0.0, 0.0, [], camera=TOP_CAMERA) for _ in range(500)
    )


def visible_line_points_brute_force(
    eyes: Vision,
    view: CameraPose,
    tilts: tuple[float, ...],
    features: FieldFeatures,
    reach: float,
    blockers: list[tuple[float, float, float, float]],
) -> list[int]:
    """Which line points are in the image of one of ``tilts`` and not behind a robot, testing
    every robot against every point (what the vision's occlusion test means, without its
    skips)."""
    cam = eyes.camera
    look = view.heading + view.head_yaw
    half = cam.vertical_fov / 2
    bands = []
    for tilt in tilts:
        low, high = view.pitch + tilt - half, view.pitch + tilt + half
        if low < math.pi / 2 and high > 0.0:
            near = view.height / math.tan(high) if high < math.pi / 2 else 0.0
            bands.append((near, view.height / math.tan(low) if low > 0.0 else math.inf))
    out = []
    for i, (px, py) in enumerate(zip(features.line_x, features.line_y, strict=True)):
        dx, dy = px - view.x, py - view.y
        d = math.sqrt(dx * dx + dy * dy)
        if d > reach or dx * math.cos(look) + dy * math.sin(look) < d * math.cos(
            cam.horizontal_fov / 2
        ):
            continue
        if not any(near <= d <= far for near, far in bands):
            continue
        hidden = False
        for bd, bb, width, _ in blockers:
            direction = view.heading + bb
            behind = dx * math.cos(direction) + dy * math.sin(direction) > d * math.cos(width)
            hidden = hidden or (d > bd and behind)
        if not hidden:
            out.append(i)
    return out


def every_blocker(
    view: CameraPose, robots: list[tuple[float, float]]
) -> list[tuple[float, float, float, float]]:
    """(distance, bearing, angular half-width, top elevation) of every robot not under the
    camera, none left out."""
    out = []
    for ox, oy in robots:
        d = math.hypot(ox - view.x, oy - view.y)
        if d > OCCLUDER_RADIUS:
            bearing = math.atan2(oy - view.y, ox - view.x) - view.heading
            bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
            width = math.asin(min(1.0, OCCLUDER_RADIUS / d))
            out.append((d, bearing, width, math.atan2(OCCLUDER_HEIGHT - view.height, d)))
    return out


def test_line_points_hidden_by_robots_are_those_behind_one_whoever_is_skipped() -> None:
    # Robots clear of the image, or beyond every line point, skip the occlusion test; the
    # points left must be exactly those a test of every robot against every point leaves,
    # through one camera or both, with the distances the points are at.
    eyes = vision()
    features = FieldFeatures.of(DEFAULT_FIELD)
    rng = np.random.default_rng(5)
    hidden_some = skipped = 0
    for trial in range(300):
        x, y, heading = rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi)
        pitch = rng.uniform(-0.2, 0.8)
        view = CameraPose(x, y, heading, rng.uniform(-1.5, 1.5), pitch, 0.48)
        tilts = eyes.camera.tilts if trial % 3 == 0 else (eyes.camera.tilts[trial % 2],)
        robots = [(x + rng.uniform(-3, 3), y + rng.uniform(-3, 3)) for _ in range(5)]
        blockers, everyone = eyes._blockers(view, robots), every_blocker(view, robots)
        skipped += len(blockers) < len(everyone)
        found, distances = eyes._ground_points(view, tilts, blockers, features, 2.5)
        expected = visible_line_points_brute_force(eyes, view, tilts, features, 2.5, everyone)
        assert found == expected
        assert distances == pytest.approx(
            [math.hypot(features.line_x[i] - x, features.line_y[i] - y) for i in found],
            abs=1e-12,
        )
        unblocked, _ = eyes._ground_points(view, tilts, [], features, 2.5)
        hidden_some += len(unblocked) > len(found)
    assert hidden_some > 10 and skipped > 10


def test_robots_clear_of_the_image_hide_nothing_in_it() -> None:
    # The robots whose cone misses the image are left out of the blockers: for anything
    # inside the image's side edges, hidden or not must be what every robot would say.
    eyes = vision()
    rng = np.random.default_rng(7)
    half_width = eyes.camera.horizontal_fov / 2
    hidden = 0
    for _ in range(2000):
        x, y, heading = rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi)
        view = CameraPose(x, y, heading, rng.uniform(-1.5, 1.5), 0.2, 0.48)
        robots = [(x + rng.uniform(-2, 2), y + rng.uniform(-2, 2)) for _ in range(5)]
        bearing = view.head_yaw + rng.uniform(-half_width, half_width)
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        distance, top = rng.uniform(0.2, 4.0), rng.uniform(0.0, 0.6)
        culled = _hidden(view, eyes._blockers(view, robots), distance, bearing, top)
        assert culled == _hidden(view, every_blocker(view, robots), distance, bearing, top)
        hidden += culled
    assert hidden > 50
