"""Odometry from the robot's own legs: exact while the feet grip as calibrated, drifting when
the slip varies as it does on a real carpet."""

import math

import numpy as np
import pytest

from taskhier.domains.soccer.nao.gait import Walk, stand_pose
from taskhier.domains.soccer.nao.odometry import ODOMETRY_SCALE, Odometer
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_TURN
from taskhier.domains.soccer.sim.body import RobotBody
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.joints import JointState


def walk_square(slip_step: float, seed: int = 0) -> tuple[float, float]:
    """Walk a 1 m square (forward legs, turns on the spot) on a body whose grip varies by
    ``slip_step`` per step; returns (position error, heading error) of the dead reckoning."""
    rng = np.random.default_rng(seed)
    joints = JointState(stand_pose())
    body = RobotBody(0.0, 0.0, 0.0, slip=ODOMETRY_SCALE)
    walk, odometer = Walk(), Odometer()
    x = y = theta = 0.0
    left_bearing = True

    def tick(forward: float, turn: float) -> None:
        nonlocal x, y, theta, left_bearing
        joints.command(walk.tick(TICK, forward, 0.0, turn))
        if (body.load_left >= 0.5) != left_bearing:
            left_bearing = not left_bearing
            body.slip = ODOMETRY_SCALE + slip_step * float(rng.standard_normal())
        body.step(TICK, joints)
        d_forward, d_left, d_turn = odometer.update(joints.as_dict(), body.foot_sensors())
        c, s = math.cos(theta), math.sin(theta)
        x += c * d_forward - s * d_left
        y += s * d_forward + c * d_left
        theta += d_turn

    for _ in range(4):
        start = (body.x, body.y)
        while math.hypot(body.x - start[0], body.y - start[1]) < 1.0:
            tick(MAX_FORWARD, 0.0)
        goal = body.theta + math.pi / 2
        while math.remainder(goal - body.theta, 2 * math.pi) > 0.02:
            tick(0.0, MAX_TURN)
    for _ in range(150):
        tick(0.0, 0.0)
    assert body.fallen is None
    position = math.hypot(x - body.x, y - body.y)
    heading = abs(math.remainder(theta - body.theta, 2 * math.pi))
    return position, heading


def test_with_the_calibrated_grip_the_legs_tell_where_the_robot_went() -> None:
    position, heading = walk_square(slip_step=0.0)
    assert position < 0.02 and heading < 0.02


def test_odometry_drifts_over_a_walked_square_when_the_slip_varies() -> None:
    drifts = [walk_square(slip_step=0.04, seed=seed) for seed in range(3)]
    positions = sorted(p for p, _ in drifts)
    headings = sorted(h for _, h in drifts)
    # Measured: 4 m walked and 2π turned with 4 % step-to-step slip variation.
    assert 0.01 < positions[1] < 0.4, positions
    assert 0.005 < headings[1] < 0.4, headings


def test_nothing_is_counted_off_the_feet_and_the_scale_is_checked() -> None:
    odometer = Odometer()
    lifted = {"L": (0.0,) * 4, "R": (0.0,) * 4}
    pose = stand_pose()
    assert odometer.update(pose, lifted) == (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="scale"):
        Odometer(scale=0.0)
