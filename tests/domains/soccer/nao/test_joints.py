"""The Nao joint table: names in rUNSWift's order, ranges in radians, groups, angle lists."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taskhier.domains.soccer.nao.joints import (
    ARM_JOINTS,
    HEAD_JOINTS,
    HIGH,
    INDEX,
    JOINTS,
    LEFT_LEG_JOINTS,
    LEG_JOINTS,
    LIMITS,
    LOW,
    N_JOINTS,
    RIGHT_LEG_JOINTS,
    joint_angles,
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


def test_the_groups_split_the_joints_in_order() -> None:
    assert HEAD_JOINTS == ("HeadYaw", "HeadPitch")
    assert LEG_JOINTS == LEFT_LEG_JOINTS + RIGHT_LEG_JOINTS
    assert LEFT_LEG_JOINTS[0] == "LHipYawPitch" and len(RIGHT_LEG_JOINTS) == 5
    assert all("Shoulder" in n or "Elbow" in n for n in ARM_JOINTS) and len(ARM_JOINTS) == 8
    groups = HEAD_JOINTS + ARM_JOINTS + LEG_JOINTS
    assert sorted(groups, key=INDEX.__getitem__) == list(JOINTS)
    for group in (ARM_JOINTS, LEG_JOINTS):
        assert list(group) == sorted(group, key=INDEX.__getitem__)


def test_joint_angles_come_in_joints_order_and_bad_input_names_the_problem() -> None:
    angles = joint_angles({"RElbowRoll": 0.5, "HeadYaw": -0.1})
    assert len(angles) == N_JOINTS
    assert angles[INDEX["RElbowRoll"]] == 0.5 and angles[0] == -0.1
    assert angles.count(0.0) == N_JOINTS - 2
    assert joint_angles(np.arange(N_JOINTS, dtype=float)) == list(range(N_JOINTS))
    with pytest.raises(ValueError, match="Tail"):
        joint_angles({"Tail": 0.0})
    with pytest.raises(ValueError, match="21"):
        joint_angles([0.0, 1.0])
    with pytest.raises(ValueError, match="Tail"):
        joint_index("Tail")
    assert joint_index("RElbowRoll") == N_JOINTS - 1
