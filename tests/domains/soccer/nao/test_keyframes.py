"""Keyframe motions: half-cosine interpolation, their timing, and the player."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.nao.keyframes import (
    MotionPlayer,
    duration,
    interpolate,
    peak_joint_speed,
)
from taskhier.domains.soccer.nao.kicks import KICK_RIGHT

FRAMES = [(1.0, {"HeadYaw": 0.0, "HeadPitch": 0.2}), (3.0, {"HeadYaw": 1.0})]


def test_interpolation_is_a_half_cosine_between_keyframes_and_holds_the_ends() -> None:
    assert interpolate(FRAMES, 0.0) == {"HeadYaw": 0.0, "HeadPitch": 0.2}
    assert interpolate(FRAMES, 2.0)["HeadYaw"] == pytest.approx(0.5)
    assert interpolate(FRAMES, 1.5)["HeadYaw"] == pytest.approx(0.5 - 0.5 * math.cos(math.pi / 4))
    # A joint missing from one keyframe keeps the other's value.
    assert interpolate(FRAMES, 2.0)["HeadPitch"] == pytest.approx(0.2)
    assert interpolate(FRAMES, 5.0) == {"HeadYaw": 1.0}
    with pytest.raises(ValueError, match="empty"):
        interpolate([], 0.0)


def test_duration_and_peak_speed_of_a_keyframe_list() -> None:
    assert duration(FRAMES) == 3.0 and duration([]) == 0.0
    # A half-cosine over 2 s from 0 to 1 rad peaks at pi/2 * 1 / 2 rad/s.
    assert peak_joint_speed(FRAMES) == pytest.approx(math.pi / 4)


def test_motion_player_plays_keyframes_over_time() -> None:
    player = MotionPlayer()
    assert player.done(0.0) and not player.playing
    with pytest.raises(RuntimeError):
        player.targets(0.0)
    player.start(KICK_RIGHT, 10.0)
    assert not player.done(10.0 + duration(KICK_RIGHT) - 0.01)
    assert player.done(10.0 + duration(KICK_RIGHT))
    assert player.targets(11.0) == interpolate(KICK_RIGHT, 1.0)
    player.stop()
    assert not player.playing
