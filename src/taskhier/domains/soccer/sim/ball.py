"""The ball: kinematic rolling with constant deceleration, bounces off posts and robots.

Model (deliberately simple, deterministic, no physics engine):

* Rolling friction is a constant deceleration ``deceleration`` (default 0.4 m/s²) against the
  velocity, so a ball kicked at speed ``v`` rolls ``v² / (2 a)`` (2 m/s -> 5 m) and comes to
  rest exactly (it never reverses). Within a sub-step the motion is integrated exactly, so the
  stopping distance does not depend on the step length.
* Goal posts are fixed circles of radius ``post_diameter / 2``; robots (``obstacles``) are
  circles ``(x, y, radius, vx, vy)`` held at the given position for the whole step, with the
  given velocity. On contact the ball is pushed out of the overlap along the contact normal and,
  if it approaches the obstacle, its velocity *relative to the obstacle* is reflected about the
  normal with a restitution coefficient (posts 0.5, robots 0.3); obstacles are infinitely heavy
  (a robot walking into a resting ball sends it off at ``(1 + e)`` times the robot's normal
  speed).
* The goal net (two side nets along ``y = +-goal_width / 2`` and the back at ``goal_depth``
  behind the goal line) absorbs the ball: touching it stops the ball (from either side).
* The ball stays on the carpet: when it would cross the carpet's edge it stops there, wholly on
  the carpet.
* Sub-stepping: a step is split so that the ball never travels more than half its radius per
  sub-step (stricter than "its radius"), so posts, robots and nets cannot be tunnelled through.
  Each sub-step's segment is classified with :meth:`FieldGeometry.classify`; :meth:`Ball.step`
  returns the first event of the step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from taskhier.domains.soccer.sim.field import DEFAULT_FIELD, BallEvent, FieldGeometry

__all__ = [
    "BALL_MASS",
    "BALL_RADIUS",
    "POST_RESTITUTION",
    "ROBOT_RESTITUTION",
    "ROLLING_DECELERATION",
    "Ball",
    "Obstacle",
]

BALL_RADIUS = 0.0325
"""SPL 2010 ball: 65 mm diameter."""
BALL_MASS = 0.055
"""55 g (kept for completeness; obstacles are treated as infinitely heavy)."""
ROLLING_DECELERATION = 0.4
"""m/s²: a 2 m/s kick rolls 5 m on the carpet (assumed, not measured)."""
POST_RESTITUTION = 0.5
ROBOT_RESTITUTION = 0.3

Obstacle = tuple[float, float, float, float, float]
"""A robot as a circle: ``(x, y, radius, vx, vy)``."""

_MAX_RESOLVE_PASSES = 4
_Segment = tuple[float, float, float, float, float]


@dataclass
class Ball:
    """The ball's state and parameters. ``step`` advances it in place."""

    x: float = 0.0
    y: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    radius: float = BALL_RADIUS
    mass: float = BALL_MASS
    deceleration: float = ROLLING_DECELERATION
    post_restitution: float = POST_RESTITUTION
    robot_restitution: float = ROBOT_RESTITUTION

    def __post_init__(self) -> None:
        for name in ("x", "y", "vx", "vy"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise ValueError("radius must be positive")
        if not (math.isfinite(self.mass) and self.mass > 0.0):
            raise ValueError("mass must be positive")
        if not (math.isfinite(self.deceleration) and self.deceleration >= 0.0):
            raise ValueError("deceleration must be >= 0")
        for name in ("post_restitution", "robot_restitution"):
            e = getattr(self, name)
            if not 0.0 <= e <= 1.0:
                raise ValueError(f"{name} must be in [0, 1]")

    # ------------------------------------------------------------------ views
    @property
    def position(self) -> tuple[float, float]:
        return (self.x, self.y)

    @property
    def velocity(self) -> tuple[float, float]:
        return (self.vx, self.vy)

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    @property
    def moving(self) -> bool:
        return self.vx != 0.0 or self.vy != 0.0

    def stopping_distance(self) -> float:
        """How far the ball rolls from here if nothing is hit (``inf`` without friction)."""
        s = self.speed
        if s == 0.0:
            return 0.0
        if self.deceleration == 0.0:
            return math.inf
        return s * s / (2.0 * self.deceleration)

    # ------------------------------------------------------------------ commands
    def kick(self, direction: float, speed: float) -> None:
        """Set the velocity: ``speed`` (m/s, >= 0) along ``direction`` (rad, field frame)."""
        if not (math.isfinite(direction) and math.isfinite(speed)):
            raise ValueError("direction and speed must be finite")
        if speed < 0.0:
            raise ValueError("speed must be >= 0")
        self.vx = speed * math.cos(direction)
        self.vy = speed * math.sin(direction)

    def place(self, x: float, y: float) -> None:
        """Put the ball at (x, y), at rest."""
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError("position must be finite")
        self.x = x
        self.y = y
        self.vx = 0.0
        self.vy = 0.0

    # ------------------------------------------------------------------ dynamics
    def step(
        self,
        dt: float,
        obstacles: Sequence[Obstacle] = (),
        field: FieldGeometry = DEFAULT_FIELD,
    ) -> BallEvent | None:
        """Advance by ``dt`` seconds; return the first goal / out event of this step, if any."""
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError("dt must be finite and >= 0")
        max_travel = self.radius / 2.0
        posts, nets = _fixtures(field)
        event: BallEvent | None = None
        t_left = dt
        while True:
            s = self.speed
            h = t_left if s == 0.0 else min(t_left, max_travel / s)
            prev = (self.x, self.y)
            self._roll(h)
            self._resolve(posts, field.post_radius, obstacles, nets, field)
            if event is None:
                event = field.classify(prev, (self.x, self.y), self.radius)
            if h >= t_left:
                break
            t_left -= h
        return event

    def _roll(self, h: float) -> None:
        s = self.speed
        if s == 0.0 or h <= 0.0:
            return
        ux = self.vx / s
        uy = self.vy / s
        a = self.deceleration
        if a * h >= s:
            dist = s * s / (2.0 * a)
            self.x += ux * dist
            self.y += uy * dist
            self.vx = 0.0
            self.vy = 0.0
            return
        dist = s * h - 0.5 * a * h * h
        self.x += ux * dist
        self.y += uy * dist
        new_s = s - a * h
        self.vx = ux * new_s
        self.vy = uy * new_s

    def _resolve(
        self,
        posts: Sequence[tuple[float, float]],
        post_r: float,
        obstacles: Sequence[Obstacle],
        nets: Sequence[_Segment],
        field: FieldGeometry,
    ) -> None:
        """Push the ball out of posts, robots, nets and back onto the carpet."""
        # A circle whose centre is `reach` or more away along x or y cannot touch the ball
        # (hypot(dx, dy) >= |dx|, also in floating point), so it is passed over without the
        # call: the ball touches a few of the 20-odd circles in a step, if any.
        radius = self.radius
        post_reach = post_r + radius
        for _ in range(_MAX_RESOLVE_PASSES):
            changed = False
            for px, py in posts:
                if abs(self.x - px) < post_reach and abs(self.y - py) < post_reach:
                    changed |= self._collide_circle(px, py, post_r, 0.0, 0.0, self.post_restitution)
            for ox, oy, orad, ovx, ovy in obstacles:
                reach = orad + radius
                if abs(self.x - ox) < reach and abs(self.y - oy) < reach:
                    changed |= self._collide_circle(ox, oy, orad, ovx, ovy, self.robot_restitution)
            for seg in nets:
                changed |= self._collide_net(*seg)
            changed |= self._keep_on_carpet(field)
            if not changed:
                break

    def _collide_circle(
        self, cx: float, cy: float, cr: float, cvx: float, cvy: float, restitution: float
    ) -> bool:
        dx = self.x - cx
        dy = self.y - cy
        min_d = cr + self.radius
        d = math.hypot(dx, dy)
        if d >= min_d:
            return False
        rvx = self.vx - cvx
        rvy = self.vy - cvy
        if d > 1e-12:
            nx = dx / d
            ny = dy / d
        else:
            rs = math.hypot(rvx, rvy)
            # Centres coincide: push back against the approach direction.
            nx, ny = (-rvx / rs, -rvy / rs) if rs > 0.0 else (1.0, 0.0)
        self.x = cx + nx * min_d
        self.y = cy + ny * min_d
        vn = rvx * nx + rvy * ny
        if vn < 0.0:
            rvx -= (1.0 + restitution) * vn * nx
            rvy -= (1.0 + restitution) * vn * ny
            self.vx = rvx + cvx
            self.vy = rvy + cvy
        return True

    def _collide_net(self, ax: float, ay: float, bx: float, by: float, ix: float) -> bool:
        """Net segment (a, b); ``ix`` is the x of the goal's interior (for a centred ball)."""
        sx = bx - ax
        sy = by - ay
        ls = sx * sx + sy * sy
        t = ((self.x - ax) * sx + (self.y - ay) * sy) / ls
        t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
        qx = ax + t * sx
        qy = ay + t * sy
        dx = self.x - qx
        dy = self.y - qy
        d = math.hypot(dx, dy)
        if d >= self.radius:
            return False
        if d > 1e-12:
            nx = dx / d
            ny = dy / d
        else:
            # Exactly on the net: push towards the goal's interior (-y for the left side net).
            ln = math.sqrt(ls)
            nx, ny = -sy / ln, sx / ln
            if nx * (ix - qx) + ny * (0.0 - qy) < 0.0:
                nx, ny = -nx, -ny
        self.x = qx + nx * self.radius
        self.y = qy + ny * self.radius
        self.vx = 0.0
        self.vy = 0.0
        return True

    def _keep_on_carpet(self, field: FieldGeometry) -> bool:
        lim_x = field.carpet_half_length - self.radius
        lim_y = field.carpet_half_width - self.radius
        changed = False
        if abs(self.x) > lim_x:
            self.x = math.copysign(lim_x, self.x)
            changed = True
        if abs(self.y) > lim_y:
            self.y = math.copysign(lim_y, self.y)
            changed = True
        if changed:
            self.vx = 0.0
            self.vy = 0.0
        return changed


_FIXTURES: list[tuple[FieldGeometry, tuple[tuple[float, float], ...], tuple[_Segment, ...]]] = []


def _fixtures(
    field: FieldGeometry,
) -> tuple[tuple[tuple[float, float], ...], tuple[_Segment, ...]]:
    """The posts and the net segments of ``field`` (frozen), made once for the last field
    asked about instead of on every step."""
    if _FIXTURES and _FIXTURES[0][0] is field:
        _, posts, nets = _FIXTURES[0]
        return posts, nets
    posts, nets = field.posts(), _net_segments(field)
    _FIXTURES[:] = [(field, posts, nets)]
    return posts, nets


def _net_segments(field: FieldGeometry) -> tuple[_Segment, ...]:
    """``(ax, ay, bx, by, interior_x)`` for the side and back nets of both goals."""
    gy = field.goal_width / 2.0
    segs: list[_Segment] = []
    for side in ("A", "B"):
        gx = field.goal_line_x(side)
        back = field.goal_back_x(side)
        mid = (gx + back) / 2.0
        segs.append((gx, -gy, back, -gy, mid))
        segs.append((gx, gy, back, gy, mid))
        segs.append((back, -gy, back, gy, mid))
    return tuple(segs)
