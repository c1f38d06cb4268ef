"""The joint-level gaits: the stand and the rUNSWift-style walk, alone and moving a body."""

from __future__ import annotations

import itertools
import math

import pytest

from taskhier.domains.soccer.nao.gait import LIFT_HEIGHT, STAND_HEIGHT, Stand, Walk, stand_pose
from taskhier.domains.soccer.nao.joints import JOINTS, LEG_JOINTS, LIMITS
from taskhier.domains.soccer.nao.kinematics import HIP_OFFSET_Y, foot_position, leg_targets
from taskhier.domains.soccer.nao.sway import STEP_CYCLE
from taskhier.domains.soccer.nao.walk_limits import MAX_FORWARD, MAX_LEFT, MAX_TURN
from taskhier.domains.soccer.sim.body import RobotBody
from taskhier.domains.soccer.sim.joints import JointState

DT = 0.01


def feet(targets: dict[str, float]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    return foot_position("L", targets), foot_position("R", targets)


def test_stand_bends_the_knees_with_the_feet_under_the_hips() -> None:
    targets = Stand().targets()
    assert set(targets) == set(LEG_JOINTS)
    assert 0.5 < targets["LKneePitch"] == targets["RKneePitch"] < 1.2
    left, right = feet(targets)
    assert left[:3] == pytest.approx((0.0, HIP_OFFSET_Y, STAND_HEIGHT))
    assert right[:3] == pytest.approx((0.0, -HIP_OFFSET_Y, STAND_HEIGHT))
    pose = stand_pose()
    assert set(pose) == set(JOINTS)
    assert all(LIMITS[n][0] <= v <= LIMITS[n][1] for n, v in pose.items())


def test_walk_with_no_command_stands() -> None:
    walk = Walk()
    for _ in range(50):
        assert walk.tick(DT) == pytest.approx(Stand().targets())
    assert walk.standing and walk.step_count == 0


def run_walk(
    walk: Walk, seconds: float, forward: float = 0.0, left: float = 0.0, turn: float = 0.0
) -> list[tuple[float, str, int, dict[str, float]]]:
    out: list[tuple[float, str, int, dict[str, float]]] = []
    for _ in range(round(seconds / DT)):
        targets = walk.tick(DT, forward, left, turn)
        out.append((walk.phase, walk.stance, walk.step_count, targets))
    return out


def test_support_alternates_every_step_cycle_and_the_swing_foot_lifts() -> None:
    walk = Walk()
    ticks = run_walk(walk, 6.0, 0.05)
    changes = [i for i in range(1, len(ticks)) if ticks[i][1] != ticks[i - 1][1]]
    gaps = {round((b - a) * DT, 2) for a, b in itertools.pairwise(changes)}
    assert gaps == {STEP_CYCLE}
    # In steady state: mid-step the swing foot is LIFT_HEIGHT up, following (1 - cos)/2.
    for phase, stance, count, targets in ticks:
        if count < 4:
            continue
        left, right = feet(targets)
        stance_h, swing_h = (left[2], right[2]) if stance == "L" else (right[2], left[2])
        assert stance_h == pytest.approx(STAND_HEIGHT)
        expected = LIFT_HEIGHT * (1 - math.cos(2 * math.pi * phase)) / 2
        assert stance_h - swing_h == pytest.approx(expected, abs=1e-9)


def test_stance_foot_moves_back_while_the_swing_foot_moves_forward() -> None:
    walk = Walk()
    ticks = run_walk(walk, 4.0, 0.05)
    start = next(i for i, t in enumerate(ticks) if t[2] == 6)
    end = next(i for i, t in enumerate(ticks) if t[2] == 7) - 1
    stance = ticks[start][1]
    first, last = feet(ticks[start][3]), feet(ticks[end][3])
    s = 0 if stance == "L" else 1
    assert first[s][0] == pytest.approx(0.025, abs=2e-3)
    assert last[s][0] == pytest.approx(-0.025, abs=2e-3)
    assert first[1 - s][0] == pytest.approx(-0.025, abs=2e-3)
    assert last[1 - s][0] == pytest.approx(0.025, abs=2e-3)


def test_left_uses_hip_roll_and_turn_uses_hip_yaw_pitch() -> None:
    walk = Walk()
    rolls = [t[3]["LHipRoll"] for t in run_walk(walk, 4.0, 0.0, 0.02)[200:]]
    walk2 = Walk()
    rolls0 = [t[3]["LHipRoll"] for t in run_walk(walk2, 4.0, 0.0, 1e-9)[200:]]
    assert max(abs(a - b) for a, b in zip(rolls, rolls0, strict=True)) > 0.04
    walk3 = Walk()
    hyps = [t[3]["LHipYawPitch"] for t in run_walk(walk3, 4.0, 0.0, 0.0, 0.3)[200:]]
    assert max(hyps) == pytest.approx(0.15, abs=0.01)
    assert min(hyps) == pytest.approx(-0.15, abs=0.01)
    assert all(t[3]["LHipYawPitch"] == 0.0 for t in run_walk(Walk(), 2.0, 0.05))


def test_weight_shift_rocks_both_hip_rolls_together() -> None:
    walk = Walk()
    ticks = run_walk(walk, 4.0, 0.05)[200:]
    rolls = [(t[3]["LHipRoll"], t[3]["RHipRoll"]) for t in ticks]
    assert max(r[0] for r in rolls) > 0.1 and min(r[0] for r in rolls) < -0.1
    # Without a side-step both feet shift together relative to their hips (the swing leg,
    # being shorter, needs a little more roll for the same shift).
    for t in ticks:
        left, right = feet(t[3])
        assert left[1] - HIP_OFFSET_Y == pytest.approx(right[1] + HIP_OFFSET_Y, abs=1e-9)


def test_commands_are_clamped_and_targets_stay_within_limits() -> None:
    js = JointState(stand_pose())
    walk = Walk()
    for _ in range(400):
        js.command(walk.tick(DT, 1.0, 1.0, 1.0))
    assert not js.clipped
    assert walk.command == (MAX_FORWARD, MAX_LEFT, MAX_TURN)


def test_walk_winds_down_to_a_stand() -> None:
    walk = Walk()
    run_walk(walk, 3.0, 0.05, 0.01, 0.1)
    assert not walk.standing
    ticks = run_walk(walk, 3.0)
    assert walk.standing
    assert ticks[-1][3] == pytest.approx(Stand().targets())


def test_phase_reset_on_the_coronal_cop_crossing_ends_the_step_early() -> None:
    walk = Walk()
    run_walk(walk, 2.0, 0.05)
    while walk.phase > 0.05:  # run to the start of a step
        walk.tick(DT, 0.05)
    count = walk.step_count
    towards_stance = 1.0 if walk.stance == "L" else -1.0
    while walk.phase < 0.8:
        walk.tick(DT, 0.05, coronal_cop=towards_stance)
    assert walk.step_count == count
    walk.tick(DT, 0.05, coronal_cop=-towards_stance)  # crossed to the swing side
    assert walk.step_count == count + 1
    assert walk.phase == 0.0


def test_walk_is_deterministic() -> None:
    a = run_walk(Walk(), 3.0, 0.04, 0.01, 0.2)
    b = run_walk(Walk(), 3.0, 0.04, 0.01, 0.2)
    assert a == b


def test_the_walks_feet_through_per_leg_targets_give_the_same_joints_as_its_tick() -> None:
    by_tick, by_feet = Walk(), Walk()
    for _ in range(120):
        joints = by_tick.tick(0.01, 0.05, 0.01, 0.2)
        lx, ly, lh, rx, ry, rh, hyp = by_feet.feet(0.01, 0.05, 0.01, 0.2)
        legs = leg_targets("L", lx, ly, lh, hyp) | leg_targets("R", rx, ry, rh, hyp)
        assert legs == joints


def test_the_walk_scales_combined_commands_only_when_asked() -> None:
    walk = Walk(combined_limit=True)
    run_walk(walk, 3.0, 0.06, 0.0, 0.35)
    assert walk.command == pytest.approx((0.03, 0.0, 0.175))
    plain = Walk()
    run_walk(plain, 3.0, 0.06, 0.0, 0.35)
    assert plain.command == pytest.approx((0.06, 0.0, 0.35))


def walk_body(
    seconds: float,
    forward: float,
    left: float = 0.0,
    turn: float = 0.0,
    power: float = 0.0,
    *,
    stop: float = 0.0,
) -> tuple[Walk, list[tuple[float, float]]]:
    """Walk a body for ``seconds``, then with no command for ``stop`` s; it must not fall."""
    js = JointState(stand_pose())
    body = RobotBody()
    walk = Walk()
    track = []
    for i in range(round((seconds + stop) / DT)):
        if i == round(seconds / DT):
            forward = left = turn = 0.0
        js.command(walk.tick(DT, forward, left, turn, power=power))
        body.step(DT, js)
        assert body.fallen is None
        track.append((body.x, body.y))
    assert not js.clipped
    return walk, track


def speed(track: list[tuple[float, float]], axis: int) -> float:
    """Mean speed (m/s) along ``axis`` over the last five two-step cycles (3.8 s)."""
    seconds = 10.0 * STEP_CYCLE
    n = round(seconds / DT)
    return (track[-1][axis] - track[-n][axis]) / seconds


def test_the_body_walks_faster_with_power_and_stays_up() -> None:
    _, normal = walk_body(8.0, 1.0)
    _, half = walk_body(8.0, 1.0, power=0.75)
    _, full = walk_body(8.0, 1.0, power=1.0)
    v0, v75, v1 = speed(normal, 0), speed(half, 0), speed(full, 0)
    # Nominal 0.9 x forward / 0.38 s: 0.142, 0.178, 0.237 m/s; the body makes about 93 % of it.
    assert v0 == pytest.approx(0.133, abs=0.005)
    assert v75 == pytest.approx(0.166, abs=0.005)
    assert v1 == pytest.approx(0.221, abs=0.005)  # the 2010 report's FastWalk: 22 cm/s
    # From full power stride it winds down to a stand without falling.
    walk, track = walk_body(4.0, 1.0, power=1.0, stop=3.0)
    assert walk.standing
    assert track[-1] == track[-2]


def test_the_body_side_steps_at_the_sources_limit() -> None:
    _, track = walk_body(8.0, 0.0, MAX_LEFT)
    assert speed(track, 1) == pytest.approx(0.066, abs=0.004)  # nominal 0.071 m/s
    _, back = walk_body(8.0, -1.0, power=1.0)
    assert speed(back, 0) == pytest.approx(-0.221, abs=0.005)
