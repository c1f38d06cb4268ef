"""The Kalman ball tracker: its algebra against a matrix reference, convergence on the
simulator's rolling ball seen through the simulator's vision, motion, gating, confirmation of
new tracks, and blocks. Streams with clutter are in test_ball_tracker_clutter.py."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from taskhier.domains.soccer.nao.sway import SLIP
from taskhier.domains.soccer.sim.ball import ROLLING_DECELERATION, Ball
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import Noise, Vision
from taskhier.perception import BallTracker
from tests.perception.helpers import ScriptedWalk, ball_object


def test_defaults_match_the_simulated_vision_and_carpet() -> None:
    tracker, noise = BallTracker(), Noise()
    assert tracker.distance_noise == (noise.distance_base, noise.distance_per_metre)
    assert tracker.bearing_noise == noise.bearing
    assert tracker.friction == ROLLING_DECELERATION


# ---------------------------------------------------------------------- the algebra
class MatrixTracker:
    """The same filter written with 4 × 4 matrices, to check the unrolled arithmetic."""

    def __init__(self, tracker: BallTracker) -> None:
        self.t = tracker
        self.mean = np.zeros(4)
        self.cov = np.zeros((4, 4))

    def start(self, distance: float, bearing: float) -> None:
        self.mean = np.array([distance * math.cos(bearing), distance * math.sin(bearing), 0, 0])
        self.cov = np.zeros((4, 4))
        self.cov[:2, :2] = self.noise(distance, bearing)
        self.cov[2:, 2:] = np.eye(2) * self.t.initial_speed**2

    def noise(self, distance: float, bearing: float) -> np.ndarray:
        base, per_metre = self.t.distance_noise
        axes = np.diag([(base + per_metre * distance) ** 2, (self.t.bearing_noise * distance) ** 2])
        c, s = math.cos(bearing), math.sin(bearing)
        turn = np.array([[c, -s], [s, c]])
        result: np.ndarray = turn @ axes @ turn.T
        return result

    def predict(self, dt: float, odometry: tuple[float, float, float]) -> None:
        x, y, vx, vy = self.mean
        speed = math.hypot(vx, vy)
        a = self.t.friction
        if speed > 0:
            rolled = min(dt, speed / a)
            travel = speed * rolled - 0.5 * a * rolled**2
            new_speed = speed - a * rolled
            ux, uy = vx / speed, vy / speed
            self.mean = np.array([x + ux * travel, y + uy * travel, ux * new_speed, uy * new_speed])
        f = np.eye(4)
        f[0, 2] = f[1, 3] = dt
        q = self.t.acceleration_noise
        block = q * np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
        noise = np.zeros((4, 4))
        noise[np.ix_([0, 2], [0, 2])] = block
        noise[np.ix_([1, 3], [1, 3])] = block
        self.cov = f @ self.cov @ f.T + noise
        forward, left, turn = (SLIP * v for v in odometry)
        self.mean[:2] -= (forward, left)
        self.cov[:2, :2] += np.eye(2) * (self.t.odometry_noise[0] * math.hypot(forward, left)) ** 2
        c, s = math.cos(turn), math.sin(turn)
        rotate = np.kron(np.eye(2), np.array([[c, s], [-s, c]]))
        self.mean = rotate @ self.mean
        self.cov = rotate @ self.cov @ rotate.T
        x, y, vx, vy = self.mean
        j = np.array([y, -x, vy, -vx])
        self.cov += np.outer(j, j) * (self.t.odometry_noise[1] * turn) ** 2

    def update(self, distance: float, bearing: float) -> None:
        h = np.zeros((2, 4))
        h[0, 0] = h[1, 1] = 1.0
        z = np.array([distance * math.cos(bearing), distance * math.sin(bearing)])
        s = h @ self.cov @ h.T + self.noise(distance, bearing)
        gain = self.cov @ h.T @ np.linalg.inv(s)
        self.mean = self.mean + gain @ (z - h @ self.mean)
        self.cov = (np.eye(4) - gain @ h) @ self.cov


def test_the_unrolled_filter_equals_the_matrix_filter() -> None:
    rng = np.random.default_rng(5)
    tracker = BallTracker(gate=1e9)
    reference = MatrixTracker(tracker)
    tracker.update(1.5, 0.3)
    reference.start(1.5, 0.3)
    for tick in range(300):
        odometry = (rng.normal(0.0, 0.01), rng.normal(0.0, 0.005), rng.normal(0.0, 0.02))
        tracker.predict(TICK, odometry, SLIP)
        reference.predict(TICK, odometry)
        if tick % 3 == 0:
            distance, bearing = 1.5 + rng.normal(0.0, 0.1), 0.3 + rng.normal(0.0, 0.05)
            # Tentative for the first two sightings, the same algebra all along.
            assert tracker.update(distance, bearing) is (tick >= 3)
            reference.update(distance, bearing)
    np.testing.assert_allclose(
        [*tracker.position, *tracker.velocity], reference.mean, rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(tracker.covariance, reference.cov, rtol=1e-9, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(np.array(tracker.covariance)) > 0.0)


# ---------------------------------------------------------------------- a rolling ball
def watch_rolling_ball(seed: int) -> dict[str, float]:
    """A robot at the origin facing +x turns its head to the estimate of a ball kicked at
    1.2 m/s from (2.5, 1.0) towards it, rolled by the simulator for 4 s (it stops after 3 s).
    Returns RMS errors while rolling (1.0–2.5 s) and at rest (after 3.2 s)."""
    ball = Ball()
    ball.place(2.5, 1.0)
    ball.kick(math.atan2(-1.6, -1.5), 1.2)
    vision = Vision(np.random.default_rng(seed))
    tracker = BallTracker()
    errors: dict[str, list[float]] = {"rolling": [], "velocity": [], "raw": [], "rest": []}
    yaw = 0.0
    for tick in range(1, 401):
        now = round(tick * TICK, 9)
        ball.step(TICK)
        tracker.predict(TICK)
        if not vision.frame_due(now):
            continue
        for seen in vision.observe((0.0, 0.0, 0.0), yaw, 0.0, [ball_object(ball)]):
            tracker.update(seen.distance, seen.bearing)
            if 1.0 < now < 2.5:
                d, b = seen.distance, seen.bearing
                raw = (d * math.cos(b), d * math.sin(b))
                errors["raw"].append(math.dist(raw, ball.position))
        if 1.0 < now < 2.5:
            errors["rolling"].append(math.dist(tracker.position, ball.position))
            errors["velocity"].append(math.dist(tracker.velocity, ball.velocity))
        elif now > 3.2:
            errors["rest"].append(math.dist(tracker.position, ball.position))
        yaw = max(-1.9, min(1.9, tracker.bearing))
    return {key: math.sqrt(sum(e * e for e in v) / len(v)) for key, v in errors.items()}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_estimate_converges_on_a_rolling_ball(seed: int) -> None:
    # Measured over seeds 0–19: position RMS while rolling 0.052 m (worst 0.074) against
    # 0.124 m for the raw sightings (filter / raw 0.26–0.60); velocity RMS 0.126 m/s (worst
    # 0.156) while the ball slows from 0.8 to 0.2 m/s; at rest 0.048 m (worst 0.079).
    rms = watch_rolling_ball(seed)
    assert rms["rolling"] < 0.09
    assert rms["rolling"] < 0.7 * rms["raw"]
    assert rms["velocity"] < 0.2
    assert rms["rest"] < 0.09


# ---------------------------------------------------------------------- robot motion
def polar(point: tuple[float, float]) -> tuple[float, float]:
    return math.hypot(*point), math.atan2(point[1], point[0])


def rotate(vector: tuple[float, float], angle: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]


def confirmed(distance: float, bearing: float) -> BallTracker:
    """A tracker whose track was just confirmed by identical sightings at one instant."""
    tracker = BallTracker()
    for _ in range(tracker.confirm_after):
        tracker.update(distance, bearing)
    assert tracker.seen and tracker.age == 0.0
    return tracker


def test_a_resting_ball_stays_put_while_the_robot_turns_and_walks() -> None:
    walk = ScriptedWalk((0.0, 0.0, 0.0))
    tracker = confirmed(*polar((1.0, 0.3)))
    for tick in range(200):
        odometry = (0.0, 0.0, math.pi / 2 / 100 / SLIP) if tick < 100 else (0.005, 0.001, 0.0)
        tracker.predict(TICK, walk.step(*odometry), SLIP)
    assert walk.pose[2] == pytest.approx(math.pi / 2)
    assert tracker.position == pytest.approx(walk.relative(1.0, 0.3), abs=1e-9)
    assert tracker.velocity == (0.0, 0.0)


def test_a_rolling_ball_is_followed_through_a_turn_without_sightings() -> None:
    """Exact sightings of the simulator's ball for 1 s from a standing robot, then a quarter
    turn in 0.5 s, blind: position and velocity (in the turned axes) still match."""
    ball = Ball()
    ball.place(1.5, -0.5)
    ball.kick(math.radians(100.0), 0.8)
    walk = ScriptedWalk((0.0, 0.0, 0.0))
    tracker = BallTracker()
    for tick in range(150):
        ball.step(TICK)
        odometry = (0.0, 0.0, 0.0) if tick < 100 else (0.0, 0.0, math.pi / 2 / 50 / SLIP)
        tracker.predict(TICK, walk.step(*odometry), SLIP)
        if tick < 100 and tick % 3 == 0:
            tracker.update(*polar(walk.relative(*ball.position)))
    variance_before_turn = tracker.variance
    assert walk.pose[2] == pytest.approx(math.pi / 2)
    assert math.dist(tracker.position, walk.relative(*ball.position)) < 0.05
    assert math.dist(tracker.velocity, rotate(ball.velocity, -walk.pose[2])) < 0.05
    assert tracker.variance >= variance_before_turn


# ---------------------------------------------------------------------- gate, blocks, loss
def settled(distance: float = 1.5, bearing: float = 0.0) -> BallTracker:
    """A tracker that has watched a resting ball for 1 s of exact sightings at 30 Hz."""
    tracker = BallTracker()
    for tick in range(100):
        tracker.predict(TICK)
        if tick % 3 == 0:
            tracker.update(distance, bearing)
    return tracker


def test_a_wild_sighting_is_rejected_and_only_a_consistent_one_replaces_the_track() -> None:
    tracker = settled()
    before = tracker.estimate()
    assert not tracker.update(3.0, 0.5)
    assert tracker.estimate() == before, "a single outlier changes nothing the tracker reports"
    assert len(tracker.tentative) == 1
    assert tracker.update(1.5, 0.01), "a plausible sighting is still accepted"
    for distance, bearing in [(2.0, -0.6), (0.7, 0.9), (4.0, 0.0)]:
        assert not tracker.update(distance, bearing), "scattered outliers support nothing"
    assert tracker.distance == pytest.approx(1.5, abs=0.02)
    for _ in range(tracker.reinit_after - 2):
        assert not tracker.update(3.0, 0.5)
    assert tracker.update(3.0, 0.5), "the reinit_after-th consistent sighting replaces it"
    assert tracker.position == pytest.approx((3.0 * math.cos(0.5), 3.0 * math.sin(0.5)))
    assert tracker.velocity == (0.0, 0.0) and tracker.age == 0.0
    assert not tracker.tentative, "confirming one drops its rivals"


def test_a_tentative_track_expires_after_the_confirmation_window() -> None:
    tracker = BallTracker()
    tracker.update(2.0, 0.3)
    tracker.update(2.0, 0.3)
    frames = 0
    while tracker.tentative:
        for _ in range(3):
            tracker.predict(TICK)
        frames += 1
    assert tracker.confirm_window <= frames * 3 * TICK < tracker.confirm_window + 3 * TICK
    assert not tracker.update(2.0, 0.3), "support before the window does not count"
    assert tracker.block() == "lost"


def test_a_stale_track_takes_no_lone_sighting() -> None:
    """After stale_after s unseen the gate is wide; one sighting in it no longer moves the
    track, the reinit_after-th consistent one does."""
    tracker = settled()
    for _ in range(round(tracker.stale_after / TICK) + 10):
        tracker.predict(TICK)
    assert tracker.block() == "far" and tracker.variance > 0.01
    before = tracker.estimate()
    assert not tracker.update(1.9, 0.2)
    assert tracker.estimate() == before
    for _ in range(tracker.reinit_after - 2):
        assert not tracker.update(1.9, 0.2)
    assert tracker.update(1.9, 0.2)
    assert tracker.distance == pytest.approx(1.9)


def test_a_tentative_track_follows_a_fast_ball_through_the_robot_motion() -> None:
    """Exact sightings of a ball rolling at 3 m/s across a turning robot's view confirm one
    track on the third, which takes every later one and learns the ball's velocity."""
    ball = Ball()
    ball.place(1.0, -1.0)
    ball.kick(math.pi / 2, 3.0)
    walk = ScriptedWalk((0.0, 0.0, 0.0))
    tracker = BallTracker()
    taken = []
    for tick in range(1, 31):
        ball.step(TICK)
        tracker.predict(TICK, walk.step(0.002, 0.0, 0.01), SLIP)
        if tick % 3 == 0:
            taken.append(tracker.update(*polar(walk.relative(*ball.position))))
    assert taken == [False, False] + [True] * 8
    assert math.dist(tracker.position, walk.relative(*ball.position)) < 0.05
    assert math.dist(tracker.velocity, rotate(ball.velocity, -walk.pose[2])) < 0.5


def test_blocks_by_distance_and_side() -> None:
    assert BallTracker().block() == "lost"
    assert settled(0.18, 0.2).block() == "kickable"
    assert settled(0.18, math.pi).block() == "near", "behind the robot is not kickable"
    assert settled(0.6).block() == "near"
    assert settled(2.5).block() == "far"
    assert settled(0.6).block(kick_distance=0.7) == "kickable"
    assert settled(2.5).block(near=3.0) == "near"
    estimate = settled(0.6, 0.1).estimate()
    assert estimate.block == "near"
    assert (estimate.distance, estimate.bearing) == pytest.approx((0.6, 0.1))


def test_without_sightings_the_variance_grows_until_the_ball_is_lost() -> None:
    tracker = settled()
    variances = []
    while tracker.block() != "lost":
        tracker.predict(TICK)
        variances.append(tracker.variance)
    assert all(b > a for a, b in itertools.pairwise(variances))
    assert tracker.variance >= tracker.lost_variance
    assert 1.0 < tracker.age < tracker.lost_age, "lost by variance after about 2 s"
    for _ in range(tracker.confirm_after - 1):
        assert not tracker.update(1.0, 0.0), "one sighting does not start a track"
        assert tracker.block() == "lost"
    assert tracker.update(1.0, 0.0) and tracker.block() == "near", "confirmed afresh"
    assert tracker.variance < 0.01


def test_without_process_noise_the_age_limit_loses_the_ball() -> None:
    tracker = BallTracker(acceleration_noise=0.0, initial_speed=0.0, lost_age=0.5)
    for _ in range(tracker.confirm_after):
        tracker.update(1.0, 0.0)
    for _ in range(49):
        tracker.predict(TICK)
    assert tracker.block() == "near" and tracker.age == pytest.approx(0.49)
    tracker.predict(TICK)
    assert tracker.block() == "lost"


def test_reset_forgets_the_ball() -> None:
    tracker = settled()
    assert tracker.seen
    tracker.reset()
    assert not tracker.seen and tracker.age == math.inf and tracker.variance == math.inf
    tracker.predict(TICK, (0.01, 0.0, 0.1))
    assert tracker.block() == "lost" and tracker.position == (0.0, 0.0)
    assert "unseen" in repr(tracker)


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="friction"):
        BallTracker(friction=-1.0)
    with pytest.raises(ValueError, match="gate"):
        BallTracker(reinit_after=0)
    with pytest.raises(ValueError, match="confirm_after"):
        BallTracker(confirm_after=0)
    with pytest.raises(ValueError, match="stale_after"):
        BallTracker(stale_after=-1.0)
