"""The get-up keyframes: timed from rUNSWift 2010's, within the joints' ranges and speed."""

from __future__ import annotations

import pytest

from taskhier.domains.soccer.nao.getup import GETUP_BACK, GETUP_FRONT, getup_trajectory
from taskhier.domains.soccer.nao.joints import JOINTS, LIMITS, MAX_SPEED
from taskhier.domains.soccer.nao.keyframes import peak_joint_speed


def test_getup_trajectories_are_timed_from_runswifts_and_within_limits() -> None:
    # The sums of the keyframe durations in rUNSWift 2010's getupFront.pos and getupBack.pos.
    assert GETUP_FRONT[-1][0] == pytest.approx(4.2)
    assert GETUP_BACK[-1][0] == pytest.approx(8.2)
    for frames in (GETUP_FRONT, GETUP_BACK):
        assert peak_joint_speed(frames) <= MAX_SPEED
        assert [t for t, _ in frames] == sorted(t for t, _ in frames)
        for _, pose in frames:
            assert len(pose) == 21
            for name, v in pose.items():
                lo, hi = LIMITS[name]
                assert lo - 1e-9 <= v <= hi + 1e-9, name
    with pytest.raises(ValueError):
        getup_trajectory("side")


def test_a_trajectory_is_a_copy_for_the_side_the_robot_lies_on() -> None:
    frames = getup_trajectory("back")
    assert frames == GETUP_BACK and frames is not GETUP_BACK
    frames[0][1]["HeadYaw"] = 1.0
    assert GETUP_BACK[0][1]["HeadYaw"] == 0.0
    assert set(getup_trajectory("front")[-1][1]) == set(JOINTS)
    with pytest.raises(ValueError, match="side"):
        getup_trajectory("side")
