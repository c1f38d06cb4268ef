"""Ball kinematics: rolling, bounces, no tunnelling, events, determinism."""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taskhier.domains.soccer.sim.ball import (
    _MAX_RESOLVE_PASSES,
    BALL_MASS,
    BALL_RADIUS,
    ROLLING_DECELERATION,
    Ball,
    Obstacle,
)
from taskhier.domains.soccer.sim.field import BallEvent, FieldGeometry

DT = 0.01
F = FieldGeometry()
POST_R = 0.05


def run_until_rest(ball: Ball, max_steps: int = 5000) -> int:
    for i in range(max_steps):
        if not ball.moving:
            return i
        ball.step(DT)
    raise AssertionError("ball never came to rest")


def test_defaults() -> None:
    b = Ball()
    assert b.radius == BALL_RADIUS == 0.0325
    assert b.mass == BALL_MASS == 0.055
    assert b.deceleration == ROLLING_DECELERATION == 0.4
    assert b.post_restitution == 0.5
    assert b.robot_restitution == 0.3
    assert b.position == (0.0, 0.0)
    assert b.velocity == (0.0, 0.0)


def test_kick_and_place() -> None:
    b = Ball()
    b.kick(math.pi / 2, 2.0)
    assert b.velocity == pytest.approx((0.0, 2.0))
    assert b.speed == pytest.approx(2.0)
    assert b.stopping_distance() == pytest.approx(5.0)
    b.place(1.0, -0.5)
    assert b.position == (1.0, -0.5)
    assert b.velocity == (0.0, 0.0)
    assert not b.moving
    with pytest.raises(ValueError):
        b.kick(0.0, -1.0)
    with pytest.raises(ValueError):
        b.kick(float("nan"), 1.0)
    with pytest.raises(ValueError):
        b.step(-0.01)
    with pytest.raises(ValueError):
        Ball(radius=0.0)
    with pytest.raises(ValueError):
        Ball(post_restitution=1.5)


@pytest.mark.parametrize(("speed", "direction"), [(2.0, 0.0), (1.0, 0.3), (0.5, -2.5)])
def test_stopping_distance_matches_v2_over_2a(speed: float, direction: float) -> None:
    b = Ball(x=-2.5, y=-1.5) if direction == 0.0 else Ball()
    start = b.position
    b.kick(direction, speed)
    steps = run_until_rest(b)
    travelled = math.dist(start, b.position)
    expected = speed * speed / (2 * ROLLING_DECELERATION)
    assert travelled == pytest.approx(expected, rel=0.01)
    assert steps == pytest.approx(speed / ROLLING_DECELERATION / DT, abs=1.5)
    # Stayed on its line.
    ang = math.atan2(b.y - start[1], b.x - start[0])
    assert ang == pytest.approx(direction, abs=1e-9)


def test_two_metres_per_second_rolls_five_metres() -> None:
    b = Ball(x=-2.5, y=1.0)
    b.kick(0.0, 2.0)
    run_until_rest(b)
    assert b.x == pytest.approx(2.5, rel=0.01)


def test_rolling_ball_never_reverses_and_stays_stopped() -> None:
    b = Ball(x=-1.0, y=0.5)
    b.kick(0.7, 1.3)
    ux, uy = math.cos(0.7), math.sin(0.7)
    prev_speed = b.speed
    prev_pos = b.position
    for _ in range(500):
        b.step(DT)
        assert b.vx * ux + b.vy * uy >= 0.0
        assert b.speed <= prev_speed
        # Position only ever advances along the kick direction.
        assert (b.x - prev_pos[0]) * ux + (b.y - prev_pos[1]) * uy >= 0.0
        prev_speed = b.speed
        prev_pos = b.position
    assert b.velocity == (0.0, 0.0)
    rest = b.position
    for _ in range(10):
        b.step(DT)
    assert b.position == rest


def test_stopping_distance_does_not_depend_on_dt() -> None:
    a = Ball()
    b = Ball()
    a.kick(0.2, 1.0)
    b.kick(0.2, 1.0)
    for _ in range(300):
        a.step(0.01)
    for _ in range(30):
        b.step(0.1)
    assert a.position == pytest.approx(b.position, abs=1e-9)


def test_head_on_post_bounce_uses_restitution() -> None:
    post_x, post_y = 3.0, 0.7
    b = Ball(x=2.5, y=post_y)
    b.kick(0.0, 2.0)
    before = b.vx
    for _ in range(100):
        before = b.vx
        b.step(DT)
        if b.vx < 0.0:
            break
    else:
        raise AssertionError("no bounce")
    assert b.vy == 0.0
    assert b.y == post_y
    # 0.5 x the impact speed, give or take a step's worth of friction.
    assert b.vx == pytest.approx(-0.5 * before, abs=0.01)
    assert math.hypot(b.x - post_x, b.y - post_y) >= POST_R + BALL_RADIUS - 1e-9


def test_oblique_post_bounce_keeps_tangential_speed() -> None:
    # Ball moving +x grazes B's right post (3.0, -0.7), contact normal near 45°.
    off = (POST_R + BALL_RADIUS) / math.sqrt(2.0)
    b = Ball(x=3.0 - off - 0.004, y=-0.7 - off, vx=1.0, vy=0.0, deceleration=0.0)
    b.step(DT)
    d = math.hypot(b.x - 3.0, b.y + 0.7)
    assert d == pytest.approx(POST_R + BALL_RADIUS)
    n = ((b.x - 3.0) / d, (b.y + 0.7) / d)  # contact normal (the ball was pushed along it)
    assert n[0] < -0.5 and n[1] < -0.5
    t = (-n[1], n[0])
    vn_in, vt_in = n[0], t[0]  # components of the incoming (1, 0)
    vn = b.vx * n[0] + b.vy * n[1]
    vt = b.vx * t[0] + b.vy * t[1]
    assert vn == pytest.approx(-0.5 * vn_in, abs=1e-9)
    assert vt == pytest.approx(vt_in, abs=1e-9)


def test_robot_walking_into_resting_ball() -> None:
    b = Ball()
    robot_r, robot_v = 0.1, 0.5
    rx = -(robot_r + BALL_RADIUS) - 0.02
    for _ in range(20):
        rx += robot_v * DT
        b.step(DT, obstacles=[(rx, 0.0, robot_r, robot_v, 0.0)])
        if b.moving:
            break
    else:
        raise AssertionError("robot never touched the ball")
    # Infinitely heavy robot, e = 0.3: the ball leaves at 1.3 x the robot's speed.
    assert b.vx == pytest.approx(1.3 * robot_v, abs=0.01)
    assert b.vy == 0.0
    assert b.x - rx >= robot_r + BALL_RADIUS - 1e-9


@pytest.mark.parametrize(("robot_vx", "expected_vx"), [(0.0, -0.3), (-0.5, -0.95)])
def test_robot_velocity_matters_for_bounce(robot_vx: float, expected_vx: float) -> None:
    robot_r = 0.1
    rx = robot_r + BALL_RADIUS + 0.005
    b = Ball(vx=1.0)
    b.step(DT, obstacles=[(rx, 0.0, robot_r, robot_vx, 0.0)])
    assert b.vx == pytest.approx(expected_vx, abs=0.01)
    assert b.vy == 0.0
    assert rx - b.x >= robot_r + BALL_RADIUS - 1e-9


def test_ball_rolling_away_from_robot_is_not_bounced() -> None:
    robot_r = 0.1
    b = Ball(x=robot_r + BALL_RADIUS - 0.001, vx=1.0, deceleration=0.0)
    b.step(DT, obstacles=[(0.0, 0.0, robot_r, 0.0, 0.0)])
    assert b.vx == 1.0
    assert b.x > robot_r + BALL_RADIUS


def overlaps_post(b: Ball) -> float:
    worst = -math.inf
    for px, py in F.posts():
        worst = max(worst, POST_R + b.radius - math.hypot(b.x - px, b.y - py))
    return worst


@given(
    phi=st.floats(-1.2, 1.2),
    speed=st.floats(2.0, 30.0),
    offset=st.floats(-0.12, 0.12),
    post=st.sampled_from(F.posts()),
)
@settings(max_examples=60, deadline=None)
def test_no_tunnelling_through_posts(
    phi: float, speed: float, offset: float, post: tuple[float, float]
) -> None:
    px, py = post
    inward = 1.0 if px < 0 else -1.0  # towards the field
    # Approach direction: towards the goal line from the field side.
    ux, uy = -inward * math.cos(phi), math.sin(phi)
    dist = 0.25
    sx = px - dist * ux - offset * uy
    sy = py - dist * uy + offset * ux
    b = Ball(x=sx, y=sy)
    b.kick(math.atan2(uy, ux), speed)
    combined = POST_R + BALL_RADIUS
    for _ in range(30):
        b.step(DT)
        assert overlaps_post(b) <= 1e-3
        assert F.on_carpet(b.x, b.y, b.radius - 1e-9)
        if abs(offset) <= 0.3 * combined:
            # Nearly head-on: the ball bounces back and never gets past the post.
            assert (b.x - px) * ux + (b.y - py) * uy <= 0.0


def test_goal_event_then_ball_stops_in_the_net() -> None:
    b = Ball(x=2.0, y=0.1)
    b.kick(0.0, 3.0)
    events: list[BallEvent] = []
    for _ in range(200):
        ev = b.step(DT)
        if ev is not None:
            events.append(ev)
    assert len(events) == 1
    assert events[0].kind == "goal" and events[0].team == "A"
    assert b.velocity == (0.0, 0.0)
    assert b.x == pytest.approx(F.goal_back_x("B") - BALL_RADIUS)
    assert F.in_goal(b.x, b.y)


def test_goal_for_b_into_minus_x_goal() -> None:
    b = Ball(x=-2.0, y=-0.3)
    b.kick(math.pi, 4.0)
    events = [ev for ev in (b.step(DT) for _ in range(100)) if ev is not None]
    assert [(e.kind, e.team) for e in events] == [("goal", "B")]


def test_very_fast_ball_is_detected_and_kept_on_carpet() -> None:
    b = Ball(x=1.0, y=1.0)
    b.kick(math.pi / 2, 50.0)  # 0.5 m per step
    events = [ev for ev in (b.step(DT) for _ in range(10)) if ev is not None]
    assert len(events) == 1
    assert events[0].kind == "touch"
    assert events[0].where == pytest.approx((1.0, 2.0575))
    assert b.velocity == (0.0, 0.0)
    assert b.y == pytest.approx(F.carpet_half_width - BALL_RADIUS)
    assert F.on_carpet(b.x, b.y, BALL_RADIUS - 1e-12)


def test_wide_ball_over_goal_line_is_goal_line_out() -> None:
    b = Ball(x=2.0, y=1.0)
    b.kick(0.0, 3.0)
    events = [ev for ev in (b.step(DT) for _ in range(300)) if ev is not None]
    assert [e.kind for e in events] == ["goal_line"]
    assert b.x == pytest.approx(F.carpet_half_length - BALL_RADIUS)


def test_ball_rolling_behind_the_goal_is_stopped_by_the_net() -> None:
    b = Ball(x=3.3, y=1.5)
    b.kick(-math.pi / 2, 2.0)
    for _ in range(100):
        assert b.step(DT) is None  # already out of play: no new event
    assert b.velocity == (0.0, 0.0)
    assert b.y == pytest.approx(F.goal_width / 2 + BALL_RADIUS)


def trajectory(obstacles: list[Obstacle]) -> list[tuple[float, float, float, float]]:
    b = Ball(x=1.5, y=0.55)
    b.kick(0.05, 3.5)
    out = []
    for _ in range(150):
        b.step(DT, obstacles)
        out.append((b.x, b.y, b.vx, b.vy))
    return out


def test_determinism() -> None:
    obstacles: list[Obstacle] = [(2.2, 0.7, 0.1, -0.2, 0.1), (0.5, -1.0, 0.12, 0.0, 0.0)]
    first = trajectory(obstacles)
    second = trajectory(list(obstacles))
    assert first == second
    # The scenario actually hit something (the robot at 2.2, 0.7).
    assert first != trajectory([])


class _EveryCircle(Ball):
    """The ball with every post and obstacle tested by the full contact test each pass."""

    def _resolve(self, posts, post_r, obstacles, nets, field):  # type: ignore[no-untyped-def]
        for _ in range(_MAX_RESOLVE_PASSES):
            changed = False
            for px, py in posts:
                changed |= self._collide_circle(px, py, post_r, 0.0, 0.0, self.post_restitution)
            for ox, oy, orad, ovx, ovy in obstacles:
                changed |= self._collide_circle(ox, oy, orad, ovx, ovy, self.robot_restitution)
            for seg in nets:
                changed |= self._collide_net(*seg)
            changed |= self._keep_on_carpet(field)
            if not changed:
                break


def test_circles_out_of_reach_are_skipped_without_changing_a_bit() -> None:
    rng = random.Random(7)
    touched = 0
    for _ in range(300):
        x, y = rng.uniform(-4.6, 4.6), rng.uniform(-1.5, 1.5)
        obstacles: list[Obstacle] = []
        for _ in range(rng.randint(1, 12)):
            r = rng.choice((0.1, 0.04))
            d = rng.uniform(0.0, 0.25)
            a = rng.uniform(-math.pi, math.pi)
            ox, oy = x + d * math.cos(a), y + d * math.sin(a)
            obstacles.append((ox, oy, r, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)))
        kick = (rng.uniform(-math.pi, math.pi), rng.uniform(0.0, 3.0))
        fast, full, free = Ball(x=x, y=y), _EveryCircle(x=x, y=y), Ball(x=x, y=y)
        for ball in (fast, full, free):
            ball.kick(*kick)
        for _ in range(30):
            events = fast.step(DT, obstacles, F), full.step(DT, obstacles, F)
            free.step(DT, (), F)
            assert events[0] == events[1]
            assert (fast.x, fast.y, fast.vx, fast.vy) == (full.x, full.y, full.vx, full.vy)
        touched += (fast.x, fast.y) != (free.x, free.y)
    assert 50 < touched < 300, "some balls hit a robot or a foot, some did not"
