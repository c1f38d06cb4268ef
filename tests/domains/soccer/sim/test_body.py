"""The Nao body: walking that emerges from joint motion, sway, sensors, falls, getting up."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping

import pytest

from taskhier.domains.soccer.nao.gait import STAND_HEIGHT, Walk, stand_pose
from taskhier.domains.soccer.nao.getup import getup_trajectory
from taskhier.domains.soccer.nao.keyframes import interpolate
from taskhier.domains.soccer.nao.kinematics import HIP_OFFSET_Y, leg_ik
from taskhier.domains.soccer.nao.sway import SLIP, STEP_CYCLE
from taskhier.domains.soccer.sim.body import (
    FSR_LEFT,
    FSR_MAX,
    FSR_RIGHT,
    GETUP_MIN_FRACTION,
    WEIGHT,
    RobotBody,
)
from taskhier.domains.soccer.sim.joints import JointState

DT = 0.01


def standing() -> tuple[RobotBody, JointState]:
    js = JointState(stand_pose())
    body = RobotBody()
    for _ in range(20):
        body.step(DT, js)
    return body, js


def drive(
    body: RobotBody, js: JointState, seconds: float, targets: Callable[[float], Mapping[str, float]]
) -> None:
    t = 0.0
    for _ in range(round(seconds / DT)):
        t += DT
        js.command(targets(t))
        body.step(DT, js)


def legs(
    ly: float = 0.0,
    ry: float = 0.0,
    lh: float = STAND_HEIGHT,
    rh: float = STAND_HEIGHT,
    lx: float = 0.0,
    rx: float = 0.0,
) -> dict[str, float]:
    """Leg targets for feet at given offsets from under the hips."""
    out = leg_ik("L", lx, HIP_OFFSET_Y + ly, lh)
    out.update(leg_ik("R", rx, -HIP_OFFSET_Y + ry, rh))
    out["LHipYawPitch"] = 0.0
    return out


def walk_steps(
    body: RobotBody,
    js: JointState,
    walk: Walk,
    n_steps: int,
    forward: float = 0.0,
    left: float = 0.0,
    turn: float = 0.0,
) -> None:
    target = walk.step_count + n_steps
    for _ in range(round((n_steps + 1) * STEP_CYCLE / DT)):
        js.command(walk.tick(DT, forward, left, turn))
        body.step(DT, js)
        if walk.step_count >= target:
            return
    raise AssertionError("walk did not complete its steps")  # pragma: no cover


# --- walking emerges from joint motion -----------------------------------------------------


def test_bending_both_knees_does_not_move_the_body() -> None:
    body, js = standing()
    drive(
        body,
        js,
        5.0,
        lambda t: legs(
            lh=STAND_HEIGHT - 0.03 * (1 - math.cos(4 * t)) / 2,
            rh=STAND_HEIGHT - 0.03 * (1 - math.cos(4 * t)) / 2,
        ),
    )
    assert body.fallen is None
    assert math.hypot(body.x, body.y) < 0.01
    assert abs(body.theta) < 1e-6


def test_swinging_both_hips_equally_moves_the_body_nowhere_net() -> None:
    body, js = standing()
    base = stand_pose()
    swing = {"LHipPitch": base["LHipPitch"], "RHipPitch": base["RHipPitch"]}
    peak = 0.0

    def targets(t: float) -> dict[str, float]:
        d = 0.15 * math.sin(2 * math.pi * t / 1.25)  # four full periods in 5 s
        return {k: v + d for k, v in swing.items()}

    t = 0.0
    for _ in range(500):
        t += DT
        js.command(targets(t))
        body.step(DT, js)
        peak = max(peak, abs(body.x))
    assert body.fallen is None
    assert peak > 0.01  # the pelvis did move over the planted feet ...
    assert math.hypot(body.x, body.y) < 0.01  # ... but comes back: no stepping, no walking


def test_shuffling_without_lifting_a_foot_goes_nowhere() -> None:
    body, js = standing()
    walk = Walk(lift=0.0)
    peak = 0.0
    for i in range(800):  # 5 s of shuffling with the weight rocking, then a stop
        js.command(walk.tick(DT, 0.05 if i < 500 else 0.0, 0.0, 0.0))
        body.step(DT, js)
        peak = max(peak, abs(body.x))
    assert walk.standing
    assert body.fallen is None
    assert peak < 0.01
    assert math.hypot(body.x, body.y) < 0.01


@pytest.mark.parametrize("forward", [0.05, -0.04])
def test_walking_forward_moves_by_the_steps_times_slip(forward: float) -> None:
    body, js = standing()
    walk = Walk()
    walk_steps(body, js, walk, 4, forward)  # start-up
    x0, y0 = body.x, body.y
    n = 10
    walk_steps(body, js, walk, n, forward)
    assert body.fallen is None
    advance = body.x - x0
    assert advance == pytest.approx(n * forward * SLIP, rel=0.15)
    assert abs(body.y - y0) < 0.02
    assert abs(body.theta) < 1e-6


def test_slip_scales_the_motion_the_stance_foot_gives() -> None:
    moved = []
    for slip in (1.0, SLIP):
        js = JointState(stand_pose())
        body = RobotBody(slip=slip)
        walk = Walk()
        for _ in range(400):
            js.command(walk.tick(DT, 0.05, 0.0, 0.1))
            body.step(DT, js)
        assert body.fallen is None
        moved.append((body.x, body.theta))
    assert moved[1][0] < moved[0][0]
    assert moved[1][1] == pytest.approx(SLIP * moved[0][1], rel=0.02)
    assert SLIP == 0.9


def test_side_step_with_left() -> None:
    body, js = standing()
    walk = Walk()
    walk_steps(body, js, walk, 4, left=0.02)
    y0 = body.y
    n = 10
    walk_steps(body, js, walk, n, left=0.02)
    assert body.fallen is None
    assert body.y - y0 == pytest.approx(n * 0.02 * SLIP, rel=0.15)
    assert abs(body.x) < 0.02


@pytest.mark.parametrize("turn", [0.2, -0.2])
def test_turning_changes_heading(turn: float) -> None:
    body, js = standing()
    walk = Walk()
    walk_steps(body, js, walk, 4, turn=turn)
    th0 = body.theta
    n = 6
    walk_steps(body, js, walk, n, turn=turn)
    assert body.fallen is None
    assert body.theta - th0 == pytest.approx(n * turn * SLIP, rel=0.15)


def test_walk_with_everything_and_a_stop_stays_up() -> None:
    body, js = standing()
    walk = Walk()
    walk_steps(body, js, walk, 8, 0.06, 0.02, 0.3)
    walk_steps(body, js, walk, 8, -0.06, -0.02, -0.3)
    for _ in range(300):
        js.command(walk.tick(DT))
        body.step(DT, js)
    assert body.fallen is None
    assert walk.standing
    assert not js.clipped


def test_walk_with_coronal_cop_phase_reset_stays_up_and_walks() -> None:
    body, js = standing()
    walk = Walk()
    for _ in range(800):
        left, right = body.foot_loads()
        js.command(walk.tick(DT, 0.05, coronal_cop=(left - right) / (left + right)))
        body.step(DT, js)
    assert body.fallen is None
    assert body.x > 0.5


# --- sway and falls ------------------------------------------------------------------------


def test_lifting_a_foot_without_shifting_weight_falls() -> None:
    body, js = standing()
    drive(body, js, 0.5, lambda t: legs(lh=STAND_HEIGHT - 0.03))
    assert body.fallen is not None
    assert body.fall_cause == "cop"


def test_shifting_weight_first_allows_standing_on_one_leg_until_the_hip_rolls() -> None:
    body, js = standing()
    drive(body, js, 2.0, lambda t: legs(0.055 * min(1.0, t), 0.055 * min(1.0, t)))
    assert body.fallen is None
    assert body.cop_relative("R")[1] == pytest.approx(0.0, abs=0.01)  # over the right foot
    drive(body, js, 1.0, lambda t: legs(0.055, 0.055, lh=STAND_HEIGHT - 0.03))
    assert body.fallen is None
    assert body.load_left == 0.0
    assert body.support == "R"
    assert sum(body.foot_sensors()["L"]) == 0.0
    # A big hip roll on the stance leg swings the pelvis out beyond the sole.
    tilted = legs(0.055, 0.055, lh=STAND_HEIGHT - 0.03)
    tilted["RHipRoll"] -= 0.35
    drive(body, js, 1.0, lambda t: tilted)
    assert body.fallen is not None
    assert body.fall_cause == "cop"


@pytest.mark.parametrize(("feet_x", "side"), [(0.09, "back"), (-0.12, "front")])
def test_leaning_beyond_the_soles_falls_that_way(feet_x: float, side: str) -> None:
    body, js = standing()
    low = STAND_HEIGHT - 0.03
    drive(body, js, 1.0, lambda t: legs(lh=low, rh=low, lx=feet_x, rx=feet_x))
    assert body.fallen == side


def test_push_above_threshold_falls_by_direction() -> None:
    body, _ = standing()
    body.place(0.0, 0.0, 1.0)
    assert body.push(30.0, 1.0)  # from behind, along the heading
    assert body.fallen == "front"
    assert body.fall_cause == "push"
    body2, _ = standing()
    assert body2.push(30.0, math.pi)  # heading 0, pushed backwards
    assert body2.fallen == "back"


def test_push_below_threshold_wobbles_but_stays_up() -> None:
    body, js = standing()
    x0, y0 = body.cop
    assert not body.push(20.0, 0.5)
    wobble = 0.0
    for _ in range(200):
        body.step(DT, js)
        assert body.fallen is None
        wobble = max(wobble, math.hypot(body.cop[0] - x0, body.cop[1] - y0))
    assert wobble > 0.005  # the COP was kicked ...
    assert body.cop == pytest.approx((x0, y0), abs=1e-3)  # ... and settled back


def test_hard_collision_falls_soft_one_does_not() -> None:
    body, js = standing()
    assert not body.collide(0.2)
    for _ in range(100):
        body.step(DT, js)
    assert body.fallen is None
    assert body.collide(0.6)
    assert body.fallen == "back"  # ran into something
    assert body.fall_cause == "collision"


def test_fallen_robot_does_not_move_and_its_imu_shows_it() -> None:
    body, js = standing()
    roll, pitch, ax, ay, az = body.imu()
    assert (roll, pitch) == (0.0, 0.0) and az == pytest.approx(9.81)
    assert ax == pytest.approx(0.0, abs=1e-9) and ay == pytest.approx(0.0, abs=1e-9)
    body.push(40.0, 0.0)
    walk = Walk()
    before = (body.x, body.y, body.theta)
    for _ in range(300):
        js.command(walk.tick(DT, 0.06, 0.0, 0.2))
        body.step(DT, js)
    assert (body.x, body.y, body.theta) == before
    roll, pitch, ax, _ay, az = body.imu()
    assert pitch == pytest.approx(math.pi / 2)
    assert ax == pytest.approx(-9.81) and az == pytest.approx(0.0, abs=1e-9)
    assert body.foot_sensors() == {"L": (0.0,) * 4, "R": (0.0,) * 4}


# --- getting up ----------------------------------------------------------------------------


def fallen(side: str) -> tuple[RobotBody, JointState]:
    body, js = standing()
    body.place(1.0, -0.5, 0.3)
    body.fall(side)  # type: ignore[arg-type]
    for _ in range(60):
        body.step(DT, js)
    return body, js


def play(
    body: RobotBody,
    js: JointState,
    kind: str,
    seconds: float,
    speed: float = 1.0,
    *,
    look_around: bool = False,
) -> float | None:
    frames = getup_trajectory(kind)
    t = 0.0
    up_at = None
    for _ in range(round(seconds / DT)):
        t += DT
        targets = interpolate(frames, t * speed)
        if look_around:
            targets["HeadYaw"] = math.sin(3.0 * t)
        js.command(targets)
        body.step(DT, js)
        if up_at is None and body.fallen is None:
            up_at = t
    return up_at


@pytest.mark.parametrize("side", ["front", "back"])
def test_matching_getup_stands_the_robot_up_after_its_duration(side: str) -> None:
    body, js = fallen(side)
    duration = getup_trajectory(side)[-1][0]
    up_at = play(body, js, side, duration + 1.0, look_around=True)  # the head is free
    assert up_at is not None
    assert 0.8 * duration <= up_at <= duration + 0.3
    assert body.fallen is None
    assert body.getup_progress == 0
    assert (body.x, body.y, body.theta) == pytest.approx((1.0, -0.5, 0.3), abs=0.01)
    # It can walk again.
    walk = Walk()
    walk_steps(body, js, walk, 6, 0.05)
    assert body.fallen is None
    assert body.x > 1.05


@pytest.mark.parametrize(("side", "wrong"), [("front", "back"), ("back", "front")])
def test_wrong_getup_does_not_stand_the_robot_up(side: str, wrong: str) -> None:
    body, js = fallen(side)
    assert play(body, js, wrong, 6.0) is None
    assert body.fallen == side
    assert 0 < body.getup_progress < len(getup_trajectory(side))


def test_stopping_halfway_or_rushing_does_not_stand_up_early() -> None:
    body, js = fallen("front")
    frames = getup_trajectory("front")
    half = interpolate(frames, 2.0)
    play(body, js, "front", 2.0)
    for _ in range(300):
        js.command(half)
        body.step(DT, js)
    assert body.fallen == "front"
    duration = frames[-1][0]
    body, js = fallen("front")
    up_at = play(body, js, "front", duration, speed=1.5)
    assert up_at is not None  # a brisker playback works, but not sooner:
    assert up_at >= GETUP_MIN_FRACTION * (duration - frames[1][0])
    assert up_at > duration / 1.5 + 0.2
    body, js = fallen("front")
    assert play(body, js, "front", duration + 2.0, speed=3.0) is None  # joints can't keep up
    assert body.fallen == "front"


# --- foot sensors --------------------------------------------------------------------------


def test_foot_sensors_carry_the_weight_when_standing() -> None:
    body, _ = standing()
    fsr = body.foot_sensors()
    assert body.support == "both"
    total_l, total_r = sum(fsr["L"]), sum(fsr["R"])
    assert total_l + total_r == pytest.approx(WEIGHT, rel=0.02)
    assert total_l == pytest.approx(total_r, rel=0.05)
    assert all(0.0 <= f <= FSR_MAX for f in fsr["L"] + fsr["R"])


def test_foot_sensors_follow_the_stance_foot_while_walking() -> None:
    body, js = standing()
    walk = Walk()
    walk_steps(body, js, walk, 4, 0.05)
    seen = {"L": 0, "R": 0}
    for _ in range(400):
        js.command(walk.tick(DT, 0.05))
        body.step(DT, js)
        fsr = body.foot_sensors()
        assert all(0.0 <= f <= FSR_MAX for f in fsr["L"] + fsr["R"])
        load_l, load_r = body.foot_loads()
        assert load_l + load_r == pytest.approx(WEIGHT)
        if 0.4 < walk.phase < 0.6:
            stance = walk.stance
            swing = "R" if stance == "L" else "L"
            assert sum(fsr[stance]) > 0.8 * WEIGHT
            assert sum(fsr[swing]) == 0.0
            seen[stance] += 1
    assert seen["L"] > 10 and seen["R"] > 10


def _sensors_from_loads(body: RobotBody) -> dict[str, tuple[float, ...]]:
    """The foot sensors as the body's docstring defines them, from its public foot loads and
    COP: bilinear in the COP over each foot's sensor rectangle, each reading in 0–FSR_MAX."""
    out: dict[str, tuple[float, ...]] = {}
    for leg, load, pos in zip(("L", "R"), body.foot_loads(), (FSR_LEFT, FSR_RIGHT), strict=True):
        if load <= 0.0:
            out[leg] = (0.0, 0.0, 0.0, 0.0)
            continue
        px, py = body.cop_relative(leg)  # type: ignore[arg-type]
        x_rear = 0.5 * (pos["RL"][0] + pos["RR"][0])
        x_span = 0.5 * (pos["FL"][0] + pos["FR"][0]) - x_rear
        u = min(1.0, max(0.0, (px - x_rear) / x_span))
        vf = min(1.0, max(0.0, (py - pos["FR"][1]) / (pos["FL"][1] - pos["FR"][1])))
        vr = min(1.0, max(0.0, (py - pos["RR"][1]) / (pos["RL"][1] - pos["RR"][1])))
        raw = (u * vf, u * (1.0 - vf), (1.0 - u) * vr, (1.0 - u) * (1.0 - vr))
        out[leg] = tuple(min(FSR_MAX, max(0.0, load * w)) for w in raw)
    return out


def test_foot_sensors_are_the_loads_spread_by_the_cop_even_after_the_body_is_moved() -> None:
    body, js = standing()
    walk = Walk()
    checked = 0
    for tick in range(600):
        js.command(walk.tick(DT, 0.05, 0.01, 0.1))
        body.step(DT, js)
        if tick % 50 == 10:
            body.slide(0.01, -0.02)  # a contact between the step and the frame
        elif tick % 50 == 30:
            body.carry(body.x + 0.1, body.y, body.theta + 0.5)
        assert body.foot_sensors() == _sensors_from_loads(body)
        checked += body.support == "both"
    assert checked > 20, "double support seen"


# --- determinism ---------------------------------------------------------------------------


def test_two_identical_runs_are_identical() -> None:
    def run() -> list[tuple[float, ...]]:
        body, js = standing()
        walk = Walk()
        out: list[tuple[float, ...]] = []
        for i in range(600):
            turn = 0.2 if i > 300 else 0.0
            js.command(walk.tick(DT, 0.05, 0.01, turn))
            body.step(DT, js)
            if i == 450:
                body.push(10.0, 1.0)
            fsr = body.foot_sensors()
            out.append((body.x, body.y, body.theta, *body.cop, *fsr["L"], *fsr["R"], *body.imu()))
        return out

    assert run() == run()


def test_sliding_moves_the_robot_and_its_centre_of_pressure_together() -> None:
    body = RobotBody(0.5, -0.2, 0.3)
    before = (body.x - body.cop_x, body.y - body.cop_y)
    body.slide(0.04, -0.03)
    assert (body.x, body.y) == pytest.approx((0.54, -0.23))
    assert (body.x - body.cop_x, body.y - body.cop_y) == pytest.approx(before)
    assert body.fallen is None


def test_a_walking_robot_carried_elsewhere_keeps_walking() -> None:
    def walk_then() -> RobotBody:
        joints = JointState(stand_pose())
        body = RobotBody(0.0, 0.0, 0.0)
        walk = Walk()
        for tick in range(300):
            if tick == 150:  # mid-walk, a referee moves the robot
                body.carry(1.0, -0.5, 2.0)
            joints.command(walk.tick(0.01, 0.04, 0.0, 0.0))
            body.step(0.01, joints)
        return body

    carried = walk_then()
    assert carried.fallen is None
    assert math.hypot(carried.x - 1.0, carried.y + 0.5) > 0.05, "it walked on from there"
    assert abs(math.remainder(carried.theta - 2.0, 2 * math.pi)) < 0.2


def test_the_feet_follow_the_body_wherever_it_is_moved() -> None:
    body, js = standing()
    js.command(legs(lx=0.03))
    body.step(DT, js)
    lx, ly, lyaw, rx, ry, ryaw, _, _ = js.stance()
    under_hips = (0.0, HIP_OFFSET_Y, 0.0, 0.0, -HIP_OFFSET_Y, 0.0)

    def expected(stance: tuple[float, ...]) -> tuple[tuple[float, float, float], ...]:
        c, s = math.cos(body.theta), math.sin(body.theta)
        return tuple(
            (body.x + c * fx - s * fy, body.y + s * fx + c * fy, body.theta + fyaw)
            for fx, fy, fyaw in (stance[0:3], stance[3:6])
        )

    moves: tuple[tuple[Callable[[], object], tuple[float, ...]], ...] = (
        (lambda: None, (lx, ly, lyaw, rx, ry, ryaw)),
        (lambda: body.slide(0.1, -0.05), (lx, ly, lyaw, rx, ry, ryaw)),
        (lambda: body.carry(1.0, 0.5, 1.0), (lx, ly, lyaw, rx, ry, ryaw)),
        (lambda: body.place(-1.0, 0.2, -2.0), under_hips),
    )
    for move, stance in moves:
        move()
        assert body.feet() == expected(stance)
        assert (body.foot_pose("L"), body.foot_pose("R")) == expected(stance)


def test_the_one_sole_support_test_is_the_slab_test_of_a_point() -> None:
    """On one foot the support polygon is that sole: the COP is inside exactly when the
    general segment test (through `_clip_slab`, both ends at the sole's centre) says so."""
    from taskhier.domains.soccer.sim.body import _HALF_X, _HALF_Y, SOLE_CENTRE, _clip_slab

    rng = random.Random(11)
    body = RobotBody()
    outside = 0
    for _ in range(3000):
        th = rng.uniform(-math.pi, math.pi)
        hyp = rng.uniform(-0.5, 0.5)
        left = (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), th - hyp)
        right = (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), th + hyp)
        body.cop_x, body.cop_y = rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15)
        trig = (math.cos(left[2]), math.sin(left[2]), math.cos(right[2]), math.sin(right[2]))
        for wl, (fx, fy, yaw), mirror in ((1.0, left, 1.0), (0.0, right, -1.0)):
            c, s = math.cos(yaw), math.sin(yaw)
            cx0, cy0 = SOLE_CENTRE[0], mirror * SOLE_CENTRE[1]
            px = body.cop_x - (fx + c * cx0 - s * cy0)
            py = body.cop_y - (fy + s * cx0 + c * cy0)
            u, v = c * px + s * py, -s * px + c * py
            lo, hi = _clip_slab(0.0, 1.0, u, 0.0, _HALF_X)
            lo, hi = _clip_slab(lo, hi, v, 0.0, _HALF_Y)
            expected = None if lo <= hi else ("front" if u > 0.0 else "back")
            got = body._outside_support(math.cos(th), math.sin(th), left, right, trig, wl)
            assert got == expected
            outside += got is not None
    assert 500 < outside < 5500, "both inside and outside"
