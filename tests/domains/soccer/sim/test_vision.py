"""Vision sees only inside the cameras' field of view, at 30 Hz, with noise that grows."""

import math
import statistics

import numpy as np
import pytest

from taskhier.domains.soccer.sim.vision import Camera, Noise, Vision, WorldObject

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
