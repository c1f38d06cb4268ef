"""Synthetic ball-sighting streams for the ball tracker's robustness tests: a robot walking a
circle and looking for the ball, the simulator's ball kicked about near it, misses, the
vision's noise, and a false ball somewhere in the image at a chosen rate per frame."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from taskhier.domains.soccer.nao.sway import SLIP
from taskhier.domains.soccer.sim.ball import ROLLING_DECELERATION, Ball
from taskhier.domains.soccer.sim.vision import FRAME_RATE, Noise
from taskhier.perception import BallTracker
from tests.perception.helpers import HALF_FOV, START, ScriptedWalk, wrap

FRAME = 1.0 / FRAME_RATE
BALL_RANGE = 5.0
"""The vision's ball detection range (m)."""
HEAD_SPEED = 0.2
"""The head turns at most this far per frame (rad, 6 rad/s)."""
WALK = (0.24 * FRAME / SLIP, 0.0, 0.2 * FRAME / SLIP)
"""A frame's odometry (before slip): a circle of 1.2 m at 0.24 m/s, as in helpers.START."""


@dataclass
class Stream:
    """Per camera frame: the true ball in the robot frame (None without a ball), the
    tracker's estimate and block, and what was seen (true and false sightings)."""

    truths: list[tuple[float, float] | None] = field(default_factory=list)
    estimates: list[tuple[float, float]] = field(default_factory=list)
    blocks: list[str] = field(default_factory=list)
    true_sightings: list[int] = field(default_factory=list)
    false_sightings: list[int] = field(default_factory=list)

    def errors_while_seen(self) -> list[float]:
        """Distance from estimate to truth in the frames the tracker reports the ball."""
        return [
            math.dist(e, t)
            for t, e, b in zip(self.truths, self.estimates, self.blocks, strict=True)
            if b != "lost" and t is not None
        ]

    def share_seen(self) -> float:
        """Share of the frames in which the tracker reports the ball."""
        return sum(b != "lost" for b in self.blocks) / len(self.blocks)

    def share_visible(self) -> float:
        """Share of the frames with at least one true sighting."""
        return sum(n > 0 for n in self.true_sightings) / len(self.true_sightings)


def percentile(values: list[float], q: float) -> float:
    """The ``q`` quantile (0 … 1) of ``values``, by linear interpolation."""
    return float(np.quantile(np.array(values), q))


def run_stream(
    tracker: BallTracker,
    seed: int,
    frames: int,
    clutter: float,
    *,
    ball: bool = True,
    kick_every: float = 4.0,
) -> Stream:
    """Feed ``tracker`` one predict and that frame's sightings per camera frame for
    ``frames`` frames. The robot walks :data:`WALK` from helpers.START; its head follows the
    tracker's estimate, or sweeps ±1.8 rad every 4 s while the ball is lost. The ball (if
    ``ball``) starts 1 m ahead and, every ``kick_every`` s on average, is kicked to a random
    point 0.5–3 m from the robot within ±1.2 rad of its heading, at the speed that stops it
    there. Seen within the camera's 47.8° and :data:`BALL_RANGE`, missed with 0.03 + 0.02 d,
    noise 0.02 + 0.06 d m and 2°; with probability ``clutter`` per frame a false ball
    anywhere in the image, 0.3–5 m away."""
    rng = np.random.default_rng(seed)
    walk = ScriptedWalk(START)
    the_ball = Ball()
    x, y, theta = START
    the_ball.place(x + math.cos(theta), y + math.sin(theta))
    stream = Stream()
    yaw = 0.0
    next_kick = rng.exponential(kick_every)
    for frame in range(frames):
        now = frame * FRAME
        odometry = walk.step(*WALK)
        if ball:
            if now >= next_kick:
                _kick(the_ball, walk.pose, rng)
                next_kick = now + rng.exponential(kick_every)
            the_ball.step(FRAME)
        tracker.predict(FRAME, odometry, SLIP)
        truth = walk.relative(*the_ball.position) if ball else None
        sightings: list[tuple[float, float]] = []
        true_count = 0
        if truth is not None:
            seen = sight(rng, truth, yaw)
            if seen is not None:
                sightings.append(seen)
                true_count = 1
        false_count = 0
        if rng.random() < clutter:
            false = (
                float(rng.uniform(0.3, BALL_RANGE)),
                yaw + float(rng.uniform(-1, 1)) * HALF_FOV,
            )
            sightings.insert(int(rng.integers(len(sightings) + 1)), false)
            false_count = 1
        for distance, bearing in sightings:
            tracker.update(distance, bearing)
        stream.truths.append(truth)
        stream.estimates.append(tracker.position)
        stream.blocks.append(tracker.block())
        stream.true_sightings.append(true_count)
        stream.false_sightings.append(false_count)
        wanted = (
            1.8 * math.sin(2.0 * math.pi * now / 4.0)
            if tracker.lost
            else max(-2.0, min(2.0, tracker.bearing))
        )
        yaw += max(-HEAD_SPEED, min(HEAD_SPEED, wanted - yaw))
    return stream


def sight(
    rng: np.random.Generator, point: tuple[float, float], yaw: float = 0.0
) -> tuple[float, float] | None:
    """A sighting ``(distance, bearing)`` of a ball at ``point`` (robot frame) by a camera
    turned to ``yaw``: None when out of view or missed; else with the vision's noise."""
    noise = Noise()
    distance, bearing = math.hypot(*point), math.atan2(point[1], point[0])
    if distance > BALL_RANGE or abs(wrap(bearing - yaw)) > HALF_FOV:
        return None
    if rng.random() < noise.miss + noise.miss_per_metre * distance:
        return None
    sigma = noise.distance_base + noise.distance_per_metre * distance
    return (
        max(0.0, distance + float(rng.normal(0.0, sigma))),
        bearing + float(rng.normal(0.0, noise.bearing)),
    )


def _kick(ball: Ball, pose: tuple[float, float, float], rng: np.random.Generator) -> None:
    """Kick the ball towards a random point near the robot, hard enough to reach it."""
    x, y, theta = pose
    reach = float(rng.uniform(0.5, 3.0))
    heading = theta + float(rng.uniform(-1.2, 1.2))
    tx, ty = x + reach * math.cos(heading), y + reach * math.sin(heading)
    dx, dy = tx - ball.x, ty - ball.y
    run = math.hypot(dx, dy)
    ball.kick(math.atan2(dy, dx), math.sqrt(2.0 * ROLLING_DECELERATION * run))
