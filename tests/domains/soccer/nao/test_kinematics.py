"""The Nao's leg kinematics: where the joints put the feet, and the joints for a foot place."""

from __future__ import annotations

import math
import pickle

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taskhier.domains.soccer.nao.gait import STAND_HEIGHT
from taskhier.domains.soccer.nao.joints import JOINTS, N_JOINTS
from taskhier.domains.soccer.nao.kinematics import (
    ANKLE_HEIGHT,
    HIP_OFFSET_Y,
    LEG_LENGTH,
    JointReadings,
    foot_position,
    leg_ik,
    leg_stance,
    leg_targets,
    legs_targets,
    planar_ik,
    stance_of,
)


def test_straight_legs_put_the_feet_under_the_hips() -> None:
    straight = [0.0] * N_JOINTS
    assert foot_position("L", straight) == pytest.approx((0.0, HIP_OFFSET_Y, LEG_LENGTH, 0.0))
    assert foot_position("R", {}) == pytest.approx((0.0, -HIP_OFFSET_Y, LEG_LENGTH, 0.0))


def test_bent_knees_lower_the_pelvis_and_hip_pitch_swings_the_foot() -> None:
    bent = foot_position("L", {"LHipPitch": -0.4, "LKneePitch": 0.8, "LAnklePitch": -0.4})
    assert bent[2] < LEG_LENGTH - 0.01
    assert bent[0] == pytest.approx(-0.0029 * math.sin(0.4), abs=1e-6)  # ~under the hip
    forward = foot_position("L", {"LHipPitch": -0.3})
    assert forward[0] == pytest.approx((0.100 + 0.1029) * math.sin(0.3))
    assert forward[2] == pytest.approx((0.100 + 0.1029) * math.cos(0.3) + ANKLE_HEIGHT)


def test_hip_roll_moves_the_foot_sideways_and_yaw_pitch_turns_both() -> None:
    roll = 0.2
    f = foot_position("R", {"RHipRoll": -roll})
    assert f[1] == pytest.approx(-HIP_OFFSET_Y - (0.100 + 0.1029) * math.sin(roll))
    yl = foot_position("L", {"LHipYawPitch": 0.3})[3]
    yr = foot_position("R", {"LHipYawPitch": 0.3})[3]
    assert (yl, yr) == pytest.approx((-0.3, 0.3))  # toes in
    with pytest.raises(ValueError, match="leg"):
        foot_position("X", {})  # type: ignore[arg-type]


def test_planar_ik_keeps_the_sole_flat_and_reaches_the_target() -> None:
    hip, knee, ankle = planar_ik(0.03, 0.17)
    assert hip + knee + ankle == pytest.approx(0.0)
    assert knee > 0.0
    x = -(0.100 * math.sin(hip) + 0.1029 * math.sin(hip + knee))
    z = 0.100 * math.cos(hip) + 0.1029 * math.cos(hip + knee)
    assert (x, z) == pytest.approx((0.03, 0.17))
    # Out of reach: the leg straightens towards the target.
    hip, knee, _ = planar_ik(0.0, 0.5)
    assert knee == pytest.approx(0.0, abs=1e-3) and hip == pytest.approx(0.0, abs=1e-3)


@settings(max_examples=60, deadline=None)
@given(
    leg=st.sampled_from(["L", "R"]),
    forward=st.floats(-0.06, 0.06),
    left=st.floats(-0.03, 0.03),
    lift=st.floats(0.0, 0.04),
    yaw=st.floats(-0.3, 0.3),
)
def test_leg_ik_inverts_foot_position(
    leg: str, forward: float, left: float, lift: float, yaw: float
) -> None:
    side = HIP_OFFSET_Y if leg == "L" else -HIP_OFFSET_Y
    angles = leg_ik(leg, forward, side + left, STAND_HEIGHT - lift, yaw)  # type: ignore[arg-type]
    got = foot_position(leg, angles)  # type: ignore[arg-type]
    assert got == pytest.approx((forward, side + left, STAND_HEIGHT - lift, yaw), abs=1e-9)
    assert angles["LHipYawPitch"] == pytest.approx(-yaw if leg == "L" else yaw)


def test_both_legs_stance_agrees_with_each_foot_and_inverts_both_legs_ik() -> None:
    targets = legs_targets(0.02, 0.01, STAND_HEIGHT, -0.01, -0.005, STAND_HEIGHT - 0.02, 0.1)
    stance = leg_stance(targets)
    left, right = foot_position("L", targets), foot_position("R", targets)
    assert stance == (left[0], left[1], left[3], right[0], right[1], right[3], left[2], right[2])
    assert stance[:2] == pytest.approx((0.02, HIP_OFFSET_Y + 0.01))
    assert stance[6:] == pytest.approx((STAND_HEIGHT, STAND_HEIGHT - 0.02))
    assert stance[2] == pytest.approx(-0.1) and stance[5] == pytest.approx(0.1)
    with pytest.raises(ValueError, match="Tail"):
        leg_stance({"Tail": 1.0})
    in_order = [targets.get(name, 0.0) for name in JOINTS]
    assert stance_of(in_order) == stance
    with pytest.raises(ValueError, match="21"):
        leg_stance([0.0] * 20)


@settings(max_examples=200, deadline=None)
@given(
    dx=st.floats(-0.3, 0.3),
    dy=st.floats(-0.3, 0.3),
    height=st.floats(0.0, 0.4),
    hyp=st.floats(-1.0, 1.0),
)
def test_leg_targets_are_planar_ik_in_the_legs_yawed_plane_to_the_last_bit(
    dx: float, dy: float, height: float, hyp: float
) -> None:
    """The targets (out of reach included) are exactly what the leg's plane and
    :func:`planar_ik` give, in the order the motors are listed."""
    for leg, yaw in (("L", -hyp), ("R", hyp)):
        c, s = math.cos(yaw), math.sin(yaw)
        lat, hz = -s * dx + c * dy, height - ANKLE_HEIGHT
        roll = math.atan2(lat, hz)
        hip, knee, ankle = planar_ik(c * dx + s * dy, math.hypot(lat, hz))
        names = [f"{leg}{joint}" for joint in ("HipRoll", "HipPitch", "KneePitch")]
        names += [f"{leg}AnklePitch", f"{leg}AnkleRoll"] + ["LHipYawPitch"] * (leg == "L")
        values = [roll, hip, knee, ankle, -roll] + [hyp] * (leg == "L")
        assert list(leg_targets(leg, dx, dy, height, hyp).items()) == list(  # type: ignore[arg-type]
            zip(names, values, strict=True)
        )
    both = legs_targets(dx, dy, height, dx, dy, height, hyp)
    left, right = leg_targets("L", dx, dy, height, hyp), leg_targets("R", dx, dy, height, hyp)
    assert both == {**left, **right}


@settings(max_examples=200, deadline=None)
@given(angles=st.lists(st.floats(-2.5, 2.5), min_size=N_JOINTS, max_size=N_JOINTS))
def test_stance_of_is_each_feet_position_to_the_last_bit(angles: list[float]) -> None:
    left, right = foot_position("L", angles), foot_position("R", angles)
    expected = (left[0], left[1], left[3], right[0], right[1], right[3], left[2], right[2])
    assert [float.hex(v) for v in stance_of(angles)] == [float.hex(v) for v in expected]


def test_joint_readings_give_the_kinematics_of_their_angles() -> None:
    angles = [0.01 * (i + 1) for i in range(N_JOINTS)]
    readings = JointReadings(angles)
    assert readings == dict(zip(JOINTS, angles, strict=True))
    assert leg_stance(readings) == leg_stance(dict(readings)) == stance_of(angles)
    for leg in ("L", "R"):
        assert foot_position(leg, readings) == foot_position(leg, dict(readings))
    assert leg_stance(readings) is leg_stance(readings)


def test_joint_readings_survive_pickling() -> None:
    readings = JointReadings([0.02] * N_JOINTS)
    copy = pickle.loads(pickle.dumps(readings))
    assert type(copy) is JointReadings and copy == readings
    assert copy.stance == readings.stance
