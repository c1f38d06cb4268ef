"""Scenes for the perception tests, built from the simulator's own parts: its goal posts,
ball physics and vision, and a scripted walk whose body moves by SLIP × the odometry."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from taskhier.domains.soccer.sim.ball import Ball
from taskhier.domains.soccer.sim.body import SLIP
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import Vision, WorldObject
from taskhier.perception import Localiser, field_bounds, goal_post_landmarks

POSTS = tuple(
    WorldObject("post", f"{side}{index}", x, y, 0.0, DEFAULT_FIELD.goal_height)
    for side in ("A", "B")
    for index, (x, y) in enumerate(DEFAULT_FIELD.goal_posts(side))
)


def ball_object(ball: Ball) -> WorldObject:
    """The ball as the simulator's vision sees it."""
    return WorldObject("ball", "ball", ball.x, ball.y, 0.0, 2.0 * ball.radius)


def wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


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
    """Per camera frame of a localisation run: time, position error, heading error, block."""

    times: list[float] = field(default_factory=list)
    errors: list[float] = field(default_factory=list)
    heading_errors: list[float] = field(default_factory=list)
    blocks: list[str] = field(default_factory=list)

    def between(self, start: float, end: float = math.inf) -> list[float]:
        return [e for t, e in zip(self.times, self.errors, strict=True) if start <= t < end]


def localise_walking(
    seed: int,
    seconds: float,
    start: tuple[float, float, float] | None,
    *,
    kidnap: tuple[float, tuple[float, float, float]] | None = None,
) -> tuple[Run, Localiser]:
    """Walk a circle (0.2 m/s, 0.4 rad/s) from (-1, 0.5, 0.3) sweeping the head ±1.6 rad every
    3 s; feed the odometry and the vision's post sightings to a seeded localiser started at
    ``start`` (uniform if None). ``kidnap``: at that time, teleport the robot silently."""
    vision = Vision(np.random.default_rng([seed, 1]))
    localiser = Localiser(goal_post_landmarks(DEFAULT_FIELD), field_bounds(DEFAULT_FIELD), rng=seed)
    localiser.reset(start)
    walk = ScriptedWalk((-1.0, 0.5, 0.3))
    run = Run()
    odometry = (0.2 * TICK / SLIP, 0.0, 0.4 * TICK / SLIP)
    for tick in range(1, round(seconds / TICK) + 1):
        now = round(tick * TICK, 9)
        localiser.predict(walk.step(*odometry), SLIP)
        if kidnap is not None and abs(now - kidnap[0]) < 1e-9:
            walk.pose = kidnap[1]
        if not vision.frame_due(now):
            continue
        yaw = 1.6 * math.sin(2.0 * math.pi * now / 3.0)
        localiser.update(vision.observe(walk.pose, yaw, 0.0, POSTS))
        x, y, theta = localiser.pose
        run.times.append(now)
        run.errors.append(math.hypot(x - walk.pose[0], y - walk.pose[1]))
        run.heading_errors.append(abs(wrap(theta - walk.pose[2])))
        run.blocks.append(localiser.block())
    return run, localiser
