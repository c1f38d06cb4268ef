"""The rUNSWift player's perception modules: a Kalman ball tracker and a particle-filter
localiser, each a module whose partition gives its parents a block.

One robot has one tracker and one localiser (its :class:`Perception`, the sensor
``perception``), however many modules read them: the first module instance sensed in a tick
runs the filters on that tick's frame, the others read the same estimates. The ball is in the
robot frame (x ahead of the pelvis, y left); the pose in the field frame.
"""

from __future__ import annotations

import math
from typing import Final, NamedTuple

import numpy as np

from taskhier.core.module import Module
from taskhier.domains.soccer.nao.kinematics import foot_position
from taskhier.domains.soccer.nao.odometry import Odometer
from taskhier.domains.soccer.nao.robots import SeenRobots
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK, SensorFrame
from taskhier.perception import (
    BallEstimate,
    BallTracker,
    Localiser,
    PoseEstimate,
    field_map,
)

#: The ball counts as "kickable" within this distance of the pelvis (m), "near" within NEAR.
KICKABLE: Final = 0.3
NEAR: Final = 1.0
#: Robots seen are remembered this long (s), moved with the odometry meanwhile.
OBSTACLE_MEMORY: Final = 2.0

#: The nearest robot seen lately: (distance, bearing), or None.
Obstacle = tuple[float, float] | None


class Ball(NamedTuple):
    """The ball tracker module's state: the estimate, plus the ball relative to the point
    midway between the feet (which does not rock with the walk; kicks aim with it)."""

    estimate: BallEstimate
    feet_x: float
    feet_y: float

    @property
    def block(self) -> str:
        return self.estimate.block

    @property
    def distance(self) -> float:
        return self.estimate.distance

    @property
    def bearing(self) -> float:
        return self.estimate.bearing

    def __repr__(self) -> str:
        return f"Ball({self.block}, {self.distance:.2f} m, {math.degrees(self.bearing):.0f}°)"


class Perception:
    """A robot's filters, run at most once per frame."""

    __slots__ = (
        "_ball",
        "_obstacle",
        "_pose",
        "_robots",
        "_time",
        "ball",
        "frame",
        "localiser",
        "odometer",
    )

    def __init__(self, seed: int | np.random.Generator | None = None) -> None:
        self.ball = BallTracker()
        self.localiser = Localiser(field_map(DEFAULT_FIELD), rng=seed)
        self.odometer = Odometer()
        self.frame: SensorFrame | None = None
        self._time = -math.inf
        self._ball: Ball | None = None
        self._pose: PoseEstimate | None = None
        self._robots = SeenRobots(OBSTACLE_MEMORY)
        self._obstacle: Obstacle = None

    def placed(self, pose: tuple[float, float, float], spread: float = 0.05) -> None:
        """The referee put the robot at a known pose: the localiser starts there, and what
        the robot saw before (relative to where it was) is forgotten."""
        self.localiser.reset(pose, spread=spread, heading_spread=0.05)
        self.ball.reset()
        self.odometer.reset()
        self._robots.clear()
        self._time = -math.inf

    def _run(self) -> None:
        frame = self.frame
        if frame is None:
            raise RuntimeError("perception needs a sensor frame before it is read")
        if frame.time == self._time:
            return
        self._time = frame.time
        odometry = self.odometer.update(frame.joints, frame.foot_sensors)
        ball = self.ball
        ball.predict(TICK, odometry, 1.0)
        localiser = self.localiser
        localiser.predict(odometry, 1.0)
        robots = self._robots
        if robots.tracks:
            robots.move(*odometry)
        if frame.sightings:
            for seen in frame.sightings:
                if seen.kind == "ball":
                    ball.update(seen.distance, seen.bearing)
            robots.update(frame.sightings, frame.time)
            localiser.update(frame.sightings)
        self._obstacle = robots.nearest(frame.time)
        estimate = ball.estimate(KICKABLE, NEAR)
        lx, ly, _, _ = foot_position("L", frame.joints)
        rx, ry, _, _ = foot_position("R", frame.joints)
        self._ball = Ball(estimate, estimate.x - 0.5 * (lx + rx), estimate.y - 0.5 * (ly + ry))
        self._pose = localiser.estimate()

    def obstacle_state(self) -> Obstacle:
        """The nearest robot seen in the last :data:`OBSTACLE_MEMORY` s."""
        self._run()
        return self._obstacle

    def ball_state(self) -> Ball:
        """This tick's ball (the filters run on first use in a tick)."""
        self._run()
        assert self._ball is not None
        return self._ball

    def pose_state(self) -> PoseEstimate:
        """This tick's field pose."""
        self._run()
        assert self._pose is not None
        return self._pose


def ball_tracker() -> Module:
    """The ball tracker: state = mean and variance (a Kalman filter). Its readers steer by
    the estimate itself, so the block it passes up is the whole :class:`Ball`, whose
    ``block`` names the coarse partition: lost / far / near / kickable."""
    return Module(
        "BallTracker",
        inputs=("perception",),
        observe=Perception.ball_state,
        doc="Kalman filter over the ball; blocks lost / far / near / kickable",
    )


def localiser() -> Module:
    """The localiser: state = field pose and spread (a particle filter over the goal posts
    and odometry). Like the tracker it passes up the whole estimate, whose ``block`` is
    lost / uncertain / localised."""
    return Module(
        "Localiser",
        inputs=("perception",),
        observe=Perception.pose_state,
        doc="particle filter over posts, lines and odometry; blocks lost / uncertain / localised",
    )


def obstacles() -> Module:
    """The nearest robot seen lately, as (distance, bearing), or None: walking modules step
    round it rather than into it (robots that collide hard fall)."""
    return Module(
        "Obstacles",
        inputs=("perception",),
        observe=Perception.obstacle_state,
        doc="robots seen in the last 2 s, moved with the odometry; the nearest one",
    )
