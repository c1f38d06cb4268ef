"""The keyframed kick, timed after rUNSWift 2010's forward kick, on the simulated body."""

from __future__ import annotations

import itertools
import math

import pytest

from taskhier.domains.soccer.nao.gait import STAND_HEIGHT, Stand, stand_pose
from taskhier.domains.soccer.nao.joints import MAX_SPEED
from taskhier.domains.soccer.nao.keyframes import duration, interpolate
from taskhier.domains.soccer.nao.kick_spot import KICK_X
from taskhier.domains.soccer.nao.kicks import (
    KICK_BACK,
    KICK_CLEARANCE,
    KICK_LANDED,
    KICK_LEFT,
    KICK_LIFTED,
    KICK_PHASES,
    KICK_REACH,
    KICK_RIGHT,
    kick_motion,
    strike_time,
)
from taskhier.domains.soccer.nao.kinematics import foot_position
from taskhier.domains.soccer.sim.ball import Ball
from taskhier.domains.soccer.sim.body import RobotBody
from taskhier.domains.soccer.sim.joints import JointState
from taskhier.domains.soccer.sim.world import FOOT_RADIUS

DT = 0.01


def test_strike_time_is_the_sources_kick_period_less_draw_back_and_return() -> None:
    assert strike_time(1.0) == pytest.approx(0.12)
    assert strike_time(0.01) == pytest.approx(0.615)
    for bad in (0.0, 1.5, -0.2):
        with pytest.raises(ValueError, match="kick power"):
            strike_time(bad)


def test_phases_take_the_sources_time_or_what_the_servos_need() -> None:
    frames = kick_motion("R")
    gaps = [t1 - t0 for (t0, _), (t1, _) in itertools.pairwise(frames)]
    wanted = [
        KICK_PHASES["shift"],
        KICK_PHASES["lift"],
        KICK_PHASES["draw back"],
        strike_time(1.0),
        KICK_PHASES["hold"],
        KICK_PHASES["return"],
        KICK_PHASES["down"],
        KICK_PHASES["shift back"],
    ]
    assert all(g >= w - 1e-9 for g, w in zip(gaps, wanted, strict=True))
    assert gaps[0] == pytest.approx(0.8) and gaps[-1] == pytest.approx(1.2)
    assert gaps[3] > strike_time(1.0)  # the source's strike is too quick for 6 rad/s servos
    # Hip and knee servos can follow every phase; the whole kick is about the source's 3.6 s.
    for (t0, p0), (t1, p1) in itertools.pairwise(frames):
        for name in p1:
            if name.endswith(("HipPitch", "HipRoll", "KneePitch")):
                assert 0.5 * math.pi * abs(p1[name] - p0[name]) / (t1 - t0) <= MAX_SPEED + 1e-9
    assert duration(KICK_RIGHT) == pytest.approx(3.77)
    soft = kick_motion("R", power=0.01)
    assert duration(soft) == pytest.approx(4.2)
    assert soft[4][0] - soft[3][0] == pytest.approx(0.62)


def kick_on_body(power: float) -> tuple[RobotBody, float]:
    """Play the right kick at ``power`` on a standing body; the right ankle's forward speed
    (m/s) where its foot circle first reaches a ball at the teams' kick spot."""
    js = JointState(stand_pose())
    body = RobotBody()
    for _ in range(20):
        body.step(DT, js)
    frames = kick_motion("R", power=power)
    contact = KICK_X - Ball().radius - FOOT_RADIUS
    prev = body.foot_pose("R")[0]
    hit = 0.0
    for i in range(1, round(duration(frames) / DT) + 1):
        js.command(interpolate(frames, i * DT))
        body.step(DT, js)
        assert body.fallen is None
        x = body.foot_pose("R")[0]
        if not hit and prev < contact <= x:
            hit = (x - prev) / DT
        prev = x
    return body, hit


def test_the_body_kicks_through_the_kick_spot_at_speed_and_stays_up() -> None:
    body, full = kick_on_body(1.0)
    assert (body.x, body.y) == pytest.approx((0.0, 0.0), abs=0.01)
    assert 1.0 < full < 2.0
    _, soft = kick_on_body(0.2)
    assert 0.3 < soft < 0.7 * full  # a softer kick: the same swing, slower


@pytest.mark.parametrize("leg", ["L", "R"])
def test_kick_motion_keeps_the_support_leg_the_longer_one(leg: str) -> None:
    frames = kick_motion(leg)  # type: ignore[arg-type]
    assert frames == (KICK_LEFT if leg == "L" else KICK_RIGHT)
    assert frames[0][1] == pytest.approx(Stand().targets())
    assert frames[-1][1] == pytest.approx(Stand().targets())
    support = "R" if leg == "L" else "L"
    gaps = []
    reach = []
    for i in range(round(duration(frames) / DT) + 1):
        pose = interpolate(frames, i * DT)
        s_fwd, _, s_h, _ = foot_position(support, pose)  # type: ignore[arg-type]
        k_fwd, _, k_h, _ = foot_position(leg, pose)  # type: ignore[arg-type]
        assert s_h == pytest.approx(STAND_HEIGHT, abs=3e-3)  # (2 mm higher mid-shift)
        assert s_fwd == pytest.approx(0.0, abs=1e-3)  # and its foot under the hip
        gaps.append(s_h - k_h)
        reach.append(k_fwd)
    assert min(reach) == pytest.approx(KICK_BACK) and max(reach) == pytest.approx(KICK_REACH)
    # From lift-off to touch-down the kicking leg is KICK_CLEARANCE shorter or more.
    up, down = (round(frames[k][0] / DT) for k in (KICK_LIFTED, KICK_LANDED))
    assert min(gaps[up : down + 1]) >= KICK_CLEARANCE - 1e-9
    assert min(gaps) > -1e-9  # and it is never the longer one
    with pytest.raises(ValueError):
        kick_motion("X")  # type: ignore[arg-type]
