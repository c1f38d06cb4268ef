"""The particle-filter localiser: exact motion, which sightings count, resampling, ambiguous
posts, the field's symmetry, clutter, sensor resetting, and localisation while walking with
sightings made from the field map's own geometry (tracking, a uniform start, a kidnap)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from taskhier.domains.soccer.nao.sway import SLIP
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import Noise, Sighting
from taskhier.perception import Localiser
from taskhier.perception.field_map import FieldMap
from taskhier.perception.localiser import PoseEstimate
from tests.perception.helpers import (
    ALL_KINDS,
    MAP,
    START,
    FieldVision,
    ScriptedWalk,
    localise_walking,
    mass_near,
    mirrored,
    relative,
    wrap,
)

KICKOFF = (-0.6, 0.0, 0.0)
FEATURES = frozenset({"line", "corner", "circle"})
"""Everything but the posts: symmetric under a half turn of the field."""


def exact(**options: float) -> Localiser:
    """A localiser without motion noise, jitter or injection."""
    return Localiser(
        MAP,
        rng=0,
        translation_noise=0.0,
        rotation_noise=0.0,
        drift_noise=0.0,
        roughening=(0.0, 0.0),
        injection=0.0,
        **options,
    )


def post(pose: tuple[float, float, float], colour: str, side: str, told: bool = True) -> Sighting:
    """A noise-free sighting of a post from ``pose``; its side given only if ``told``."""
    return Sighting(
        "post", colour, *relative(pose, *MAP.posts[(colour, side)]), side if told else None
    )


def test_the_noise_defaults_are_the_simulators() -> None:
    localiser, noise = Localiser(MAP), Noise()
    assert localiser.post_noise == (noise.distance_base, noise.distance_per_metre, noise.bearing)
    assert localiser.feature_noise == pytest.approx((0.03, 0.08, math.radians(3.0)))
    assert localiser.bounds == (-3.0, 3.0, -2.0, 2.0)


def test_noise_free_motion_follows_the_odometry_exactly() -> None:
    localiser = exact()
    localiser.reset(KICKOFF, spread=0.0, heading_spread=0.0)
    walk = ScriptedWalk(KICKOFF)
    for tick in range(300):
        odometry = (0.004, 0.001, 0.01 if tick < 200 else -0.02)
        localiser.predict(walk.step(*odometry), SLIP)
        if tick == 150:
            assert localiser.update([post(walk.pose, "yellow", "left")]) == 1
    assert localiser.pose == pytest.approx(walk.pose, abs=1e-9)
    localiser.update([post(walk.pose, "yellow", "right")])
    np.testing.assert_allclose(localiser.particles, [walk.pose] * localiser.n, atol=1e-9)


def test_only_recognised_labels_are_used() -> None:
    localiser = exact()
    localiser.reset(KICKOFF)
    before = localiser.particles
    ignored = [
        Sighting("robot", "blue", 1.0, 0.0),
        Sighting("ball", "ball", 1.0, 0.0),
        Sighting("post", "green", 1.0, 0.0),
        Sighting("corner", "Y", 1.0, 0.0),
    ]
    assert localiser.update(ignored) == 0
    np.testing.assert_array_equal(localiser.particles, before)
    used = [Sighting("line", "", 0.6, 0.0), Sighting("corner", "X", 0.9, 0.7), *ignored]
    assert localiser.update(used) == 2


def test_resampling_is_systematic() -> None:
    localiser = exact(resample_below=1e-9, reset_quality=0.0)
    localiser.reset(KICKOFF, spread=0.5, heading_spread=0.2)
    localiser.update([post(KICKOFF, "yellow", "left"), post(KICKOFF, "yellow", "right")])
    weights, before = localiser.weights, localiser.particles
    assert localiser.effective_size < localiser.n / 2, "weighed but not yet resampled"
    localiser.resample()
    after = localiser.particles
    assert localiser.effective_size == pytest.approx(localiser.n)
    copies = np.array([np.sum(np.all(after == p, axis=1)) for p in before])
    assert copies.sum() == localiser.n
    assert np.all(np.abs(copies - weights * localiser.n) < 1.0), "floor or ceil of N·w each"


def test_the_heading_is_a_circular_mean() -> None:
    localiser = Localiser(MAP, rng=1)
    localiser.reset((1.0, 0.5, math.pi), spread=0.05, heading_spread=0.1)
    x, y, theta = localiser.pose
    assert abs(wrap(theta - math.pi)) < 0.03
    assert (x, y) == pytest.approx((1.0, 0.5), abs=0.02)
    assert localiser.heading_spread == pytest.approx(0.1, abs=0.02)


def test_blocks_follow_the_spread() -> None:
    localiser = Localiser(MAP, rng=2)
    localiser.reset()
    assert localiser.block() == "lost" and not localiser.confident
    localiser.reset(KICKOFF, spread=0.05, heading_spread=0.05)
    assert localiser.block() == "localised" and localiser.confident
    localiser.reset(KICKOFF, spread=0.5, heading_spread=0.05)
    estimate = localiser.estimate()
    assert estimate.block == "uncertain" and estimate.spread == pytest.approx(0.7, abs=0.1)


def test_a_post_without_a_side_may_be_either_post_of_its_colour() -> None:
    # From `here` the blue left post is where the blue right post is from `beside`.
    here = (-1.5, -0.5, math.pi)
    beside = (-1.5, 0.9, math.pi)
    seen_left = post(here, "blue", "left")
    unsided = post(here, "blue", "left", told=False)
    fits = {}
    for name, pose in (("here", here), ("beside", beside)):
        for label, seen in (("told", seen_left), ("untold", unsided)):
            localiser = exact()
            localiser.reset(pose, spread=0.0, heading_spread=0.0)
            localiser.update([seen])
            fits[name, label] = localiser.quality
    assert fits["here", "told"] > 0.99 and fits["here", "untold"] > 0.99
    assert fits["beside", "untold"] > 0.99, "the other blue post explains it as well"
    assert fits["beside", "told"] < 0.75, "a told side rules the other post out"


def test_one_false_post_does_not_destroy_a_good_belief() -> None:
    truth = (-1.0, 0.3, 0.2)
    # The yellow left post is 4.0 m away at a bearing of -0.1 rad: something yellow nearer.
    false_post = Sighting("post", "yellow", 3.3, 0.2, "left")
    sizes = {}
    for clutter in (0.05, 1e-9):
        localiser = Localiser(MAP, rng=3, clutter=clutter, resample_below=1e-9)
        localiser.reset(truth, spread=0.1, heading_spread=0.05)
        localiser.update([false_post])
        sizes[clutter] = localiser.effective_size / localiser.n
        if clutter == 0.05:
            assert math.dist(localiser.pose[:2], truth[:2]) < 0.05
            assert localiser.block() == "localised"
    assert sizes[0.05] > 0.9, "the floor keeps the weights nearly even"
    assert sizes[1e-9] < 0.1, "without it a few particles take all the weight"


def test_a_seed_makes_a_run_repeatable() -> None:
    first, _ = localise_walking(3, 2.0, None)
    again, _ = localise_walking(3, 2.0, None)
    other, _ = localise_walking(4, 2.0, None)
    assert first.errors == again.errors
    assert first.errors != other.errors


# ---------------------------------------------------------------------- sensor resetting
def reset_from(seen: list[Sighting]) -> Localiser:
    """A lost localiser after one frame that redraws every particle from ``seen``."""
    localiser = Localiser(
        MAP, rng=5, reset_quality=1.0, max_reset=1.0, injection=0.0, quality_smoothing=1e-6
    )
    localiser.reset()
    localiser.update(seen)
    return localiser


def test_a_reset_from_a_coloured_post_pair_finds_the_pose() -> None:
    truth = (1.0, -0.5, 0.4)
    localiser = reset_from([post(truth, "yellow", "left"), post(truth, "yellow", "right")])
    # Measured: 0.82 within 0.5 m (the posts are 2.3 m away, each ±0.17 m in distance).
    assert mass_near(localiser, truth, 0.5) > 0.7


def test_a_reset_from_the_circle_and_an_unsided_post_keeps_both_posts() -> None:
    truth = (-1.2, 0.4, math.pi)
    circle = Sighting("circle", "", *relative(truth, 0.0, 0.0))
    localiser = reset_from([circle, post(truth, "blue", "right", told=False)])
    # The other blue post gives the other triangulation: two hypotheses, near half each.
    assert 0.3 < mass_near(localiser, truth, 0.3) < 0.7
    assert float(localiser.weights @ localiser.mirror_probability) < 0.1, "a colour was seen"


def test_a_reset_from_symmetric_features_keeps_the_mirror_open() -> None:
    truth = (0.6, 0.2, math.pi)
    crossings = [Sighting("corner", "X", *relative(truth, 0.0, y)) for y in (-0.625, 0.625)]
    localiser = reset_from(crossings)
    here, there = mass_near(localiser, truth, 0.3), mass_near(localiser, mirrored(truth), 0.3)
    assert here > 0.4 and there > 0.4
    assert np.all(localiser.mirror_probability == 0.5)
    assert localiser.block() != "localised", "truth or its mirror, half each"


# ---------------------------------------------------------------------- walking the field
# The robot walks a circle of 1.2 m round (-0.5, 0) at 0.24 m/s, sweeping its head ±1.6 rad
# every 3 s (tests/perception/helpers.py). Figures measured over seeds 0–9.
SEEDS = [0, 1, 2]


@pytest.mark.parametrize("seed", SEEDS)
def test_a_known_start_is_tracked(seed: int) -> None:
    # Measured: error at most 0.11 m (95th percentile 0.05–0.07 m), heading error at most
    # 0.06 rad, "localised" in 96–99 % of the frames.
    run, _ = localise_walking(seed, 8.0, START)
    assert max(run.errors) < 0.2 and float(np.percentile(run.errors, 95)) < 0.12
    assert max(run.heading_errors) < 0.12
    assert run.blocks.count("localised") > 0.9 * len(run.blocks)


@pytest.mark.parametrize("seed", SEEDS)
def test_lines_alone_keep_a_known_start(seed: int) -> None:
    # Measured: error at most 0.12 m, 95th percentile 0.04–0.06 m.
    run, _ = localise_walking(seed, 8.0, START, kinds={"line"})
    assert max(run.errors) < 0.2 and float(np.percentile(run.errors, 95)) < 0.1


@pytest.mark.parametrize("seed", SEEDS)
def test_a_uniform_start_converges(seed: int) -> None:
    # Measured: below 0.3 m for good after 0.0–0.7 s; mean error over 5–6 s 0.02–0.04 m.
    run, _ = localise_walking(seed, 6.0, None)
    assert run.blocks[0] == "lost"
    assert settling_time(run.times, run.errors, 0.3) < 2.0
    assert float(np.mean(run.between(5.0))) < 0.08
    assert run.blocks[-1] == "localised"


@pytest.mark.parametrize("seed", SEEDS)
def test_without_posts_the_belief_stays_split_until_a_colour_is_seen(seed: int) -> None:
    # Measured over seeds 0–9: mass 0.46–0.50 at the truth and the same at its mirror after
    # 6 s of lines, corners and the circle, never "localised"; with the posts from 6 s,
    # "localised" within 2–4 frames and mass near the truth above 0.95.
    run, localiser = localise_walking(seed, 6.0, None, kinds=FEATURES)
    truth = run.truths[-1]
    here, there = mass_near(localiser, truth), mass_near(localiser, mirrored(truth))
    assert here > 0.4 and there > 0.4 and abs(here - there) < 0.05
    assert "localised" not in run.blocks[-60:]
    run, localiser = localise_walking(seed, 9.0, None, kinds=FEATURES, later=(6.0, ALL_KINDS))
    after = [b for t, b in zip(run.times, run.blocks, strict=True) if t >= 6.0]
    assert after.index("localised") < 15
    assert mass_near(localiser, run.truths[-1]) > 0.9
    assert max(run.between(7.0)) < 0.15


@pytest.mark.parametrize("seed", SEEDS)
def test_false_detections_barely_move_a_tracked_pose(seed: int) -> None:
    # 20 % of frames carry a false post, and 20 % a false line point. Measured over seeds
    # 0–5: 95th percentile 0.04–0.07 m, at most 0.2 m; "localised" in 96–99 % of frames.
    run, _ = localise_walking(seed, 8.0, START, clutter=0.2)
    assert float(np.percentile(run.errors, 95)) < 0.12
    assert run.blocks.count("localised") > 0.85 * len(run.blocks)


@pytest.mark.parametrize("seed", SEEDS)
def test_a_kidnapped_robot_recovers(seed: int) -> None:
    # At 6 s the robot is moved 2 m along x and turned by 90 degrees. Measured over seeds
    # 0–7: below 0.3 m for good 5–41 frames later; at most 0.08 m over the last 2 s.
    before, _ = localise_walking(seed, 6.0, START)
    x, y, theta = before.truths[-1]
    moved = (x + 2.0, y, wrap(theta + math.pi / 2))
    run, _ = localise_walking(seed, 12.0, START, kidnap=(6.0, moved))
    assert max(run.between(4.0, 6.0)) < 0.2, "localised before the kidnap"
    after = run.between(6.0)
    assert after[0] > 1.8, "the kidnap moved the robot far from the belief"
    assert frames_until(after, 0.3) <= 60
    assert max(run.between(10.0)) < 0.15


def settling_time(
    times: list[float], errors: list[float], bound: float, after: float = 0.0
) -> float:
    """Seconds after ``after`` until the error stays below ``bound``."""
    last = after
    for t, e in zip(times, errors, strict=True):
        if t >= after and e >= bound:
            last = t
    return last - after


def frames_until(errors: list[float], bound: float) -> int:
    """Frames until the error stays below ``bound``."""
    return max((i + 1 for i, e in enumerate(errors) if e >= bound), default=0)


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="particles"):
        Localiser(MAP, particles=1)
    with pytest.raises(ValueError, match="injection"):
        Localiser(MAP, injection=2.0)
    with pytest.raises(ValueError, match="clutter"):
        Localiser(MAP, clutter=0.0)
    with pytest.raises(ValueError, match="feature_noise"):
        Localiser(MAP, feature_noise=(0.0, 0.1, 0.05))  # type: ignore[arg-type]


def test_the_one_pass_estimate_equals_the_separate_properties() -> None:
    for seed in range(3):
        loc = Localiser(MAP, rng=seed)
        loc.predict((0.05, 0.01, 0.2))
        est = loc.estimate()
        x, y, theta = loc.pose
        assert (est.x, est.y, est.theta) == pytest.approx((x, y, theta), abs=1e-9)
        assert est.spread == pytest.approx(loc.spread, abs=1e-9)
        assert est.block == loc.block()


def test_a_lazy_estimate_is_the_estimate_of_when_it_was_taken() -> None:
    localiser = Localiser(MAP, rng=3)
    localiser.reset(KICKOFF, spread=0.3)
    localiser.predict((0.02, 0.0, 0.01))
    lazy = localiser.lazy_estimate()
    then = localiser.estimate()
    for _ in range(3):
        localiser.predict((0.05, 0.01, 0.05))
        localiser.update([post(KICKOFF, "yellow", "left"), post(KICKOFF, "yellow", "right")])
    assert localiser.estimate() != then
    assert lazy == then and tuple(lazy) == then
    assert (lazy.x, lazy.y, lazy.theta, lazy.spread, lazy.block) == then
    assert lazy.item() is lazy.item() and repr(lazy) == repr(then)


def test_a_lazy_estimate_read_field_first_is_the_estimate_of_when_it_was_taken() -> None:
    localiser = Localiser(MAP, rng=3)
    localiser.reset(KICKOFF, spread=0.3)
    localiser.predict((0.02, 0.0, 0.01))
    lazy = localiser.lazy_estimate()
    then = localiser.estimate()
    localiser.predict((0.05, 0.01, 0.05))
    localiser.update([post(KICKOFF, "yellow", "left")])
    # The first read is a field (the slots are empty until the estimate is worked out).
    assert lazy.theta == then.theta and lazy.block == then.block
    assert (lazy.x, lazy.y, lazy.spread) == (then.x, then.y, then.spread)
    with pytest.raises(AttributeError, match="no attribute 'heading'"):
        _ = lazy.heading


def test_a_belief_left_alone_gives_the_same_summary_again() -> None:
    localiser = Localiser(MAP, rng=4)
    localiser.reset(KICKOFF, spread=0.3)
    first = localiser.estimate()
    assert localiser.estimate() == first
    localiser.predict((0.03, 0.0, 0.0))
    moved = localiser.estimate()
    assert moved != first and moved.x > first.x


def summaries_side_by_side(
    fmap: FieldMap, start: tuple[float, float, float] | None, seconds: float = 3.0
) -> tuple[list[PoseEstimate], list[PoseEstimate]]:
    """The estimate of every tick of a walk (frames at 30 Hz), from a filter summarising
    exactly and from one summarising by moments, fed the same odometry and sightings."""
    filters = [Localiser(fmap, rng=7, summary=mode) for mode in ("exact", "moments")]
    for belief in filters:
        belief.reset(start)
    vision = FieldVision(np.random.default_rng(8), fmap=fmap)
    walk = ScriptedWalk(START)
    odometry = (0.24 * TICK / SLIP, 0.0, 0.2 * TICK / SLIP)
    estimates: tuple[list[PoseEstimate], list[PoseEstimate]] = ([], [])
    for tick in range(1, round(seconds / TICK) + 1):
        now = tick * TICK
        step = walk.step(*odometry)
        seen = vision.observe(walk.pose, 1.6 * math.sin(now)) if tick % 3 == 0 else []
        for belief, kept in zip(filters, estimates, strict=True):
            belief.predict(step, SLIP)
            if seen:
                belief.update(seen)
            kept.append(belief.estimate())
    return estimates


@pytest.mark.parametrize("start", [START, None])
@pytest.mark.parametrize("symmetric", [True, False])
def test_a_summary_by_moments_is_the_exact_summary_up_to_rounding(
    start: tuple[float, float, float] | None, symmetric: bool
) -> None:
    # A uniform start keeps mirror images in the belief on the symmetric map; dropping a
    # line makes a map without a symmetry centre.
    fmap = MAP if symmetric else replace(MAP, lines=MAP.lines[1:])
    assert (fmap.symmetry_centre is None) is not symmetric
    exact, moments = summaries_side_by_side(fmap, start)
    assert len(exact) == 300 and any(e.block == "localised" for e in exact)
    for a, b in zip(exact, moments, strict=True):
        assert (b.x, b.y, b.spread) == pytest.approx((a.x, a.y, a.spread), abs=1e-9)
        assert abs(wrap(b.theta - a.theta)) < 1e-9 or a.spread > 1.0
        assert b.block == a.block


def test_the_summary_option_is_checked() -> None:
    with pytest.raises(ValueError, match="summary"):
        Localiser(MAP, summary="mean")  # type: ignore[arg-type]
