"""The speed-limited joint servos of the simulated Nao."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taskhier.domains.soccer.nao.joints import HIGH, INDEX, LIMITS, LOW, MAX_SPEED, N_JOINTS
from taskhier.domains.soccer.nao.kinematics import leg_stance
from taskhier.domains.soccer.sim.joints import JointState


def test_default_state_is_within_limits() -> None:
    js = JointState()
    assert np.all(js.angles >= LOW) and np.all(js.angles <= HIGH)
    assert js.angle("LShoulderRoll") == pytest.approx(math.radians(0.5))
    assert np.array_equal(js.angles, js.targets)


def test_clipping_is_clipped_and_counted_per_joint() -> None:
    js = JointState()
    js.command({"HeadYaw": 3.0, "HeadPitch": 0.1})
    assert js.targets[INDEX["HeadYaw"]] == pytest.approx(math.radians(119.5))
    assert js.targets[INDEX["HeadPitch"]] == pytest.approx(0.1)
    assert js.clipped == {"HeadYaw": 1}
    js.command({"HeadYaw": -3.0, "LKneePitch": -1.0})
    assert js.targets[INDEX["HeadYaw"]] == pytest.approx(-math.radians(119.5))
    assert js.clipped == {"HeadYaw": 2, "LKneePitch": 1}
    js.command({"HeadYaw": 0.0})
    assert js.clipped["HeadYaw"] == 2


def test_array_commands_clip_and_count_too() -> None:
    js = JointState()
    targets = np.zeros(N_JOINTS)
    targets[INDEX["RElbowRoll"]] = 5.0
    js.command(targets)
    assert js.targets[INDEX["RElbowRoll"]] == pytest.approx(math.radians(89.5))
    # Zero is outside the shoulder- and elbow-roll ranges as well.
    assert js.clipped["RElbowRoll"] == 1
    assert js.clipped["LShoulderRoll"] == 1
    assert js.clipped["HeadYaw"] == 0
    with pytest.raises(ValueError, match="21"):
        js.command(np.zeros(20))


def test_positions_follow_targets_at_limited_speed() -> None:
    js = JointState()
    js.command({"LKneePitch": 1.0, "HeadYaw": -0.03})
    js.advance(0.01)
    step = MAX_SPEED * 0.01
    assert js.angle("LKneePitch") == pytest.approx(step)
    assert js.angle("HeadYaw") == pytest.approx(-0.03)  # within one step: reached
    for _ in range(int(1.0 / step) + 1):
        js.advance(0.01)
    assert js.angle("LKneePitch") == pytest.approx(1.0)  # reached, no overshoot
    js.advance(0.01)
    assert js.angle("LKneePitch") == pytest.approx(1.0)


def test_slower_servos_take_longer() -> None:
    fast = JointState(max_speed=6.0)
    slow = JointState(max_speed=2.0)
    for js in (fast, slow):
        js.command({"HeadPitch": 0.4})
        for _ in range(5):
            js.advance(0.01)
    assert fast.angle("HeadPitch") == pytest.approx(0.3)
    assert slow.angle("HeadPitch") == pytest.approx(0.1)


def test_unknown_joint_raises_naming_it() -> None:
    js = JointState()
    with pytest.raises(ValueError, match="RHipYawPitch"):
        js.command({"RHipYawPitch": 0.0})
    with pytest.raises(ValueError, match="Nose"):
        js.angle("Nose")
    with pytest.raises(ValueError, match="HeadYaw"):
        js.command({"HeadYaw": float("nan")})


def test_set_teleports_within_limits() -> None:
    js = JointState({"LKneePitch": 0.7, "LHipRoll": -2.0})
    assert js.angle("LKneePitch") == pytest.approx(0.7)
    assert js.angle("LHipRoll") == pytest.approx(LIMITS["LHipRoll"][0])
    assert js.targets[INDEX["LKneePitch"]] == pytest.approx(0.7)
    assert not js.clipped
    assert js.as_dict()["LKneePitch"] == pytest.approx(0.7)


def test_readings_carry_the_kinematics_of_the_angles_they_read() -> None:
    js = JointState()
    js.command({"LHipPitch": -0.4, "LKneePitch": 0.8, "RHipRoll": -0.1})
    js.advance(0.01)
    stance = js.stance()
    readings = js.readings()
    assert readings == js.as_dict() and readings.stance is stance
    assert stance == leg_stance(js.as_dict())
    js.set({"LKneePitch": 0.2})
    assert js.readings().stance == leg_stance(js.as_dict()) != stance
    js.advance(0.01)
    assert js.angle_list() == js.angles.tolist()


def test_each_servo_step_is_the_target_error_clipped_to_the_speed_limit_exactly() -> None:
    rng = np.random.default_rng(3)
    js = JointState()
    expected = js.angles
    for tick in range(200):
        if tick % 7 == 0:
            js.command(rng.uniform(LOW, HIGH))
        dt = 0.01 if tick % 5 else 0.003
        m = js.max_speed * dt
        expected = expected + np.clip(js.targets - expected, -m, m)
        js.advance(dt)
        assert js.angle_list() == expected.tolist()  # the same floats, bit for bit


def test_readings_from_an_earlier_tick_do_not_change_later() -> None:
    js = JointState()
    js.command({"LKneePitch": 1.0, "HeadYaw": 0.5})
    js.advance(0.01)
    readings = js.readings()
    kept = dict(readings), list(readings.angles)
    js.advance(0.01)
    js.command({"LKneePitch": 0.0})
    js.set({"HeadYaw": -0.5})
    js.advance(0.01)
    assert (dict(readings), list(readings.angles)) == kept
    copy = js.angles
    copy[:] = 0.0  # a copy: the servos are not changed through it
    assert js.angle("HeadYaw") == -0.5
