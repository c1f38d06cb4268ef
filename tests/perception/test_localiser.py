"""The particle-filter localiser: landmarks, exact motion, resampling, and localisation from
the simulator's post sightings while walking (tracking, a uniform start, a kidnap)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taskhier.domains.soccer.sim.body import SLIP
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.vision import Noise, Sighting
from taskhier.perception import Localiser, field_bounds, goal_post_landmarks
from tests.perception.helpers import ScriptedWalk, localise_walking, wrap

LANDMARKS = goal_post_landmarks(DEFAULT_FIELD)
BOUNDS = field_bounds(DEFAULT_FIELD)
KICKOFF = (-0.6, 0.0, 0.0)


def exact(**options: float) -> Localiser:
    """A localiser without motion noise, jitter or injection."""
    return Localiser(
        LANDMARKS,
        BOUNDS,
        rng=0,
        translation_noise=0.0,
        rotation_noise=0.0,
        drift_noise=0.0,
        roughening=(0.0, 0.0),
        injection=0.0,
        **options,
    )


def sighting(pose: tuple[float, float, float], ident: str, kind: str = "post") -> Sighting:
    """A noise-free sighting of a landmark from ``pose``."""
    x, y = LANDMARKS[ident]
    distance = math.hypot(x - pose[0], y - pose[1])
    return Sighting(kind, ident, distance, wrap(math.atan2(y - pose[1], x - pose[0]) - pose[2]))


def test_landmarks_and_bounds_come_from_the_field() -> None:
    assert LANDMARKS == {
        "A0": (-3.0, -0.7),
        "A1": (-3.0, 0.7),
        "B0": (3.0, -0.7),
        "B1": (3.0, 0.7),
    }
    assert BOUNDS == (-3.0, 3.0, -2.0, 2.0)
    localiser, noise = Localiser(LANDMARKS, BOUNDS), Noise()
    assert localiser.distance_noise == (noise.distance_base, noise.distance_per_metre)
    assert localiser.bearing_noise == noise.bearing


def test_noise_free_motion_follows_the_odometry_exactly() -> None:
    localiser = exact()
    localiser.reset(KICKOFF, spread=0.0, heading_spread=0.0)
    walk = ScriptedWalk(KICKOFF)
    for tick in range(300):
        odometry = (0.004, 0.001, 0.01 if tick < 200 else -0.02)
        localiser.predict(walk.step(*odometry), SLIP)
        if tick == 150:
            assert localiser.update([sighting(walk.pose, "B1")]) == 1
    assert localiser.pose == pytest.approx(walk.pose, abs=1e-9)
    localiser.update([sighting(walk.pose, "B0")])
    np.testing.assert_allclose(localiser.particles, [walk.pose] * localiser.n, atol=1e-9)


def test_only_known_landmarks_of_the_right_kind_are_used() -> None:
    localiser = exact()
    localiser.reset(KICKOFF)
    before = localiser.particles
    robot_named_like_a_post = sighting(KICKOFF, "B1", kind="robot")
    assert localiser.update([robot_named_like_a_post, Sighting("ball", "ball", 1.0, 0.0)]) == 0
    assert localiser.update([Sighting("post", "C0", 1.0, 0.0)]) == 0
    np.testing.assert_array_equal(localiser.particles, before)


def test_resampling_is_systematic() -> None:
    localiser = exact(resample_below=1e-9, reset_quality=0.0)
    localiser.reset(KICKOFF, spread=0.5, heading_spread=0.2)
    localiser.update([sighting(KICKOFF, "B0"), sighting(KICKOFF, "B1")])
    weights, before = localiser.weights, localiser.particles
    assert localiser.effective_size < localiser.n / 2, "weighed but not yet resampled"
    localiser.resample()
    after = localiser.particles
    assert localiser.effective_size == pytest.approx(localiser.n)
    copies = np.array([np.sum(np.all(after == p, axis=1)) for p in before])
    expected = weights * localiser.n
    assert copies.sum() == localiser.n
    assert np.all(np.abs(copies - expected) < 1.0), "each particle kept floor or ceil of N·w"


def test_the_heading_is_a_circular_mean() -> None:
    localiser = Localiser(LANDMARKS, BOUNDS, rng=1)
    localiser.reset((1.0, 0.5, math.pi), spread=0.05, heading_spread=0.1)
    x, y, theta = localiser.pose
    assert abs(wrap(theta - math.pi)) < 0.03
    assert (x, y) == pytest.approx((1.0, 0.5), abs=0.02)
    assert localiser.heading_spread == pytest.approx(0.1, abs=0.02)


def test_blocks_follow_the_spread() -> None:
    localiser = Localiser(LANDMARKS, BOUNDS, rng=2)
    localiser.reset()
    assert localiser.block() == "lost" and not localiser.confident
    localiser.reset(KICKOFF, spread=0.05, heading_spread=0.05)
    assert localiser.block() == "localised" and localiser.confident
    localiser.reset(KICKOFF, spread=0.5, heading_spread=0.05)
    assert localiser.block() == "uncertain"
    estimate = localiser.estimate()
    assert estimate.block == "uncertain" and estimate.spread == pytest.approx(0.7, abs=0.1)


def test_a_seed_makes_a_run_repeatable() -> None:
    first, _ = localise_walking(3, 3.0, None)
    again, _ = localise_walking(3, 3.0, None)
    other, _ = localise_walking(4, 3.0, None)
    assert first.errors == again.errors
    assert first.errors != other.errors


# ---------------------------------------------------------------------- walking the field
# The robot walks a circle (0.2 m/s, 0.4 rad/s) sweeping its head ±1.6 rad every 3 s and sees
# the posts through the simulator's vision. Figures measured over seeds 0–9.
SEEDS = [0, 1, 2, 3]


@pytest.mark.parametrize("seed", SEEDS)
def test_a_known_start_is_tracked(seed: int) -> None:
    # Measured: position error at most 0.26 m (95th percentile 0.05–0.15 m), heading error
    # at most 0.09 rad; "localised" in 76–97 % of the frames.
    run, _ = localise_walking(seed, 10.0, (-1.0, 0.5, 0.3))
    assert max(run.errors) < 0.3
    assert float(np.percentile(run.errors, 95)) < 0.2
    assert max(run.heading_errors) < 0.15
    assert run.blocks.count("localised") > 0.6 * len(run.blocks)


@pytest.mark.parametrize("seed", SEEDS)
def test_a_uniform_start_converges(seed: int) -> None:
    # Measured: below 0.5 m for good after 1.8–3.8 s; mean error over 8–10 s 0.04–0.13 m.
    run, _ = localise_walking(seed, 10.0, None)
    assert run.blocks[0] == "lost"
    assert settling_time(run.times, run.errors, 0.5) < 5.0
    assert float(np.mean(run.between(8.0))) < 0.2
    assert run.blocks[-1] == "localised"


@pytest.mark.parametrize("seed", SEEDS)
def test_a_kidnapped_robot_recovers(seed: int) -> None:
    # Teleported at 6 s from near (-1, 0.5) to (1.5, -1.0, 2.5), facing the far goal: two
    # posts 4.5 m away fix the heading but barely the position across the line of sight, so
    # recovery completes when the walk brings the other goal into view. Measured: below 0.5 m
    # for good 0.1–6.7 s after the kidnap; at most 0.25 m over the last 2 s.
    run, _ = localise_walking(seed, 16.0, (-1.0, 0.5, 0.3), kidnap=(6.0, (1.5, -1.0, 2.5)))
    assert max(run.between(4.0, 6.0)) < 0.3, "localised before the kidnap"
    assert run.between(6.0)[0] > 2.0, "the kidnap moved the robot far from the belief"
    assert settling_time(run.times, run.errors, 0.5, after=6.0) < 8.0
    assert max(run.between(14.0)) < 0.35


def settling_time(
    times: list[float], errors: list[float], bound: float, after: float = 0.0
) -> float:
    """Seconds after ``after`` until the error stays below ``bound``."""
    last = after
    for t, e in zip(times, errors, strict=True):
        if t >= after and e >= bound:
            last = t
    return last - after


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="landmark"):
        Localiser({}, BOUNDS)
    with pytest.raises(ValueError, match="bounds"):
        Localiser(LANDMARKS, (1.0, -1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="particles"):
        Localiser(LANDMARKS, BOUNDS, particles=1)
    with pytest.raises(ValueError, match="injection"):
        Localiser(LANDMARKS, BOUNDS, injection=2.0)


def test_the_one_pass_estimate_equals_the_separate_properties() -> None:
    for seed in range(3):
        loc = Localiser(goal_post_landmarks(DEFAULT_FIELD), field_bounds(DEFAULT_FIELD), rng=seed)
        loc.predict((0.05, 0.01, 0.2))
        est = loc.estimate()
        x, y, theta = loc.pose
        assert (est.x, est.y, est.theta) == pytest.approx((x, y, theta), abs=1e-9)
        assert est.spread == pytest.approx(loc.spread, abs=1e-9)
        assert est.block == loc.block()
