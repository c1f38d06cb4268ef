"""The Nao joint table and the speed-limited joint servos."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taskhier.domains.soccer.sim.joints import (
    HIGH,
    INDEX,
    JOINTS,
    LIMITS,
    LOW,
    MAX_SPEED,
    N_JOINTS,
    JointState,
    joint_index,
)


def test_joint_order_is_runswift_order() -> None:
    assert N_JOINTS == 21
    assert JOINTS[:7] == (
        "HeadYaw",
        "HeadPitch",
        "LShoulderPitch",
        "LShoulderRoll",
        "LElbowYaw",
        "LElbowRoll",
        "LHipYawPitch",
    )
    assert JOINTS[12] == "RHipRoll"
    assert JOINTS[-1] == "RElbowRoll"
    assert "RHipYawPitch" not in JOINTS
    assert all(INDEX[name] == i for i, name in enumerate(JOINTS))
    assert set(LIMITS) == set(JOINTS)


@pytest.mark.parametrize(
    ("name", "low_deg", "high_deg"),
    [
        ("HeadYaw", -119.5, 119.5),
        ("HeadPitch", -38.5, 29.5),
        ("LHipYawPitch", -65.62, 42.44),
        ("LHipRoll", -21.74, 45.29),
        ("RHipRoll", -45.29, 21.74),
        ("RHipPitch", -88.0, 27.73),
        ("LKneePitch", -5.29, 121.04),
        ("RAnklePitch", -67.97, 53.40),
        ("LAnkleRoll", -22.79, 44.06),
        ("RShoulderRoll", -94.5, -0.5),
        ("LElbowRoll", -89.5, -0.5),
        ("RElbowRoll", 0.5, 89.5),
    ],
)
def test_limits_are_converted_to_radians(name: str, low_deg: float, high_deg: float) -> None:
    low, high = LIMITS[name]
    assert low == pytest.approx(math.radians(low_deg), abs=1e-12)
    assert high == pytest.approx(math.radians(high_deg), abs=1e-12)
    assert LOW[INDEX[name]] == low and HIGH[INDEX[name]] == high


def test_head_yaw_is_about_two_radians() -> None:
    assert LIMITS["HeadYaw"] == pytest.approx((-2.0857, 2.0857), abs=1e-4)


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
    with pytest.raises(ValueError, match="Tail"):
        joint_index("Tail")
    with pytest.raises(ValueError, match="HeadYaw"):
        js.command({"HeadYaw": float("nan")})


def test_set_teleports_within_limits() -> None:
    js = JointState({"LKneePitch": 0.7, "LHipRoll": -2.0})
    assert js.angle("LKneePitch") == pytest.approx(0.7)
    assert js.angle("LHipRoll") == pytest.approx(LIMITS["LHipRoll"][0])
    assert js.targets[INDEX["LKneePitch"]] == pytest.approx(0.7)
    assert not js.clipped
    assert js.as_dict()["LKneePitch"] == pytest.approx(0.7)
