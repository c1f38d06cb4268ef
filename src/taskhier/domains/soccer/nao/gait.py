"""Joint-level gaits for the Nao: a stand and an rUNSWift-2010-style walk.

Both produce *leg* joint targets only (``LHipYawPitch`` and the hip, knee and ankle joints of
both legs), so a controller can move the head and arms independently. They know nothing
about the world: the body moves only because the targets move the legs (see
:mod:`taskhier.domains.soccer.sim.body`); foot places become joint angles by the inverse
kinematics of :mod:`~taskhier.domains.soccer.nao.kinematics`.

:class:`Walk` is modelled on the rUNSWift 2010 fast walk: each step lasts :data:`STEP_CYCLE`
(0.38 s), with the support alternating between the legs. Within a step, at phase φ = t/T:

* the stance foot moves from where it is to −forward/2 (relative to the pelvis) and the swing
  foot to +forward/2, both along (1 − cos(πφ))/2, so a steady walk advances the body by
  ``forward`` per step before slip; ``left`` works the same way sideways (through hip roll),
  ``turn`` through ``LHipYawPitch`` (the stance foot turns from +turn/2 to −turn/2 relative to
  the body);
* the swing foot is lifted by :data:`LIFT_HEIGHT` × (1 − cos(2πφ))/2 (T_lift = T), by bending
  its knee;
* both feet are shifted sideways together (hip roll on both legs) to rock the pelvis over the
  stance foot. The rock is timed and sized from the body's sway model
  (:mod:`~taskhier.domains.soccer.nao.sway`: natural frequency, damping, slip) so that the
  centre of pressure moves as ±:data:`SWAY_COP` × sin(πφ) towards the stance foot, crossing
  the middle at each change of support.

Commands are limited as the 2010 fast walk limits them
(:func:`~taskhier.domains.soccer.nao.walk_limits.limit_command`). The source's step is half of
its T = 0.38 s cycle; here a step lasts the whole 0.38 s (the body's sway model is built for
that), so the speed per unit of command, ``forward`` / 0.38 s, is the same.

Starting from a stand the walk first rocks (its activation ramps up over
:data:`START_STEPS` steps) and only then lifts feet and strides; given a zero command it
winds down the same way and comes to a stand (:attr:`Walk.standing`). Optionally, the caller
passes the coronal COP (e.g. (left − right)/(left + right) of the foot sensor totals): when it
crosses to the swing side late in a step the step ends early, rUNSWift's phase reset.
"""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.nao.kinematics import ANKLE_HEIGHT, Leg, legs_targets
from taskhier.domains.soccer.nao.sway import SLIP, STEP_CYCLE, SWAY_DAMPING, SWAY_OMEGA
from taskhier.domains.soccer.nao.walk_limits import limit_command

#: Where the walk puts the feet in one tick: (lx, ly, lh, rx, ry, rh, hyp), see `Walk.feet`.
FeetTargets = tuple[float, float, float, float, float, float, float]

#: Hip-to-sole height of the stand and the walk (knees bent about 45°).
STAND_HEIGHT: Final = 0.185 + ANKLE_HEIGHT
LIFT_HEIGHT: Final = 0.02
#: Amplitude of the COP rock the walk aims for (m from the middle, towards the stance foot).
SWAY_COP: Final = 0.055
START_STEPS: Final = 2.0


class Stand:
    """Standing with the knees slightly bent, feet under the hips."""

    def __init__(self, height: float = STAND_HEIGHT) -> None:
        self.height = float(height)
        self._targets = legs_targets(0.0, 0.0, self.height, 0.0, 0.0, self.height, 0.0)

    def targets(self) -> dict[str, float]:
        """Leg joint targets (a fresh dict)."""
        return dict(self._targets)


def stand_pose(height: float = STAND_HEIGHT) -> dict[str, float]:
    """A full 21-joint standing pose: :class:`Stand` legs, arms down by the sides, head level."""
    pose = {
        "HeadYaw": 0.0,
        "HeadPitch": 0.0,
        "LShoulderPitch": math.radians(90.0),
        "LShoulderRoll": math.radians(10.0),
        "LElbowYaw": math.radians(-90.0),
        "LElbowRoll": math.radians(-30.0),
        "RShoulderPitch": math.radians(90.0),
        "RShoulderRoll": math.radians(-10.0),
        "RElbowYaw": math.radians(90.0),
        "RElbowRoll": math.radians(30.0),
    }
    pose.update(Stand(height).targets())
    return pose


def _sway_response(omega: float, dt: float) -> tuple[float, float]:
    """Gain and phase lag, from the rock of the feet under the pelvis to the COP's rock
    relative to the feet, when the body is stepped every ``dt`` and rocked at ``omega``.

    The body's COP follower is integrated by semi-implicit Euler after the pelvis has moved in
    the same tick, giving the discrete response H below. Slip adds a term: moving the feet by σ
    under the pelvis moves the pelvis by −SLIP·σ but also slides the feet by (1 − SLIP)·σ, so
    the COP relative to the feet responds with SLIP·H + (1 − SLIP).
    """
    a = 2.0 * SWAY_DAMPING * SWAY_OMEGA * dt
    b = SWAY_OMEGA * SWAY_OMEGA * dt
    z = complex(math.cos(omega * dt), math.sin(omega * dt))
    h = b * dt * z * z / ((z - 1.0) * (z - 1.0 + a) + b * dt * z)
    r = SLIP * h + (1.0 - SLIP)
    return abs(r), -math.atan2(r.imag, r.real)


class Walk:
    """A stateful walk generator: call :meth:`tick` once per control tick.

    ``forward`` (m per step), ``left`` (m per step) and ``turn`` (rad per step,
    counter-clockwise) are limited by
    :func:`~taskhier.domains.soccer.nao.walk_limits.limit_command` at the given ``power``
    (0–1; from 0.5 on the faster power mode; ``combined_limit`` adds the source's normal-mode
    total limit) and read at the start of each step. Expect the body to move by about
    :data:`~taskhier.domains.soccer.nao.sway.SLIP` (0.9) of that per step.
    """

    def __init__(
        self,
        period: float = STEP_CYCLE,
        *,
        height: float = STAND_HEIGHT,
        lift: float = LIFT_HEIGHT,
        sway_cop: float = SWAY_COP,
        start_steps: float = START_STEPS,
        combined_limit: bool = False,
    ) -> None:
        if not period > 0.0:
            raise ValueError(f"period must be positive, got {period!r}")
        self.period = float(period)
        self.height = float(height)
        self.lift = float(lift)
        self.sway_cop = float(sway_cop)
        self.combined_limit = bool(combined_limit)
        self._sway_dt = -1.0
        self._sway_amp = 0.0
        self._sway_lag = 0.0
        self._ramp = 1.0 / (start_steps * self.period)
        self.reset()

    def reset(self) -> None:
        """Back to standing still, the left leg next to support."""
        self.t = 0.0
        self.stance: Leg = "L"
        self.step_count = 0
        self.activation = 0.0
        self._cmd = (0.0, 0.0, 0.0)
        self._stride = 0.0
        # Start (x, y offset from the hip, ...) of this step, per foot, and of the yaw-pitch.
        self._start = (0.0, 0.0, 0.0, 0.0, 0.0)
        self._cur = (0.0, 0.0, 0.0, 0.0, 0.0)
        self._end = (0.0, 0.0, 0.0, 0.0, 0.0)
        self._cop_prev: float | None = None

    @property
    def phase(self) -> float:
        """Fraction of the current step done, 0–1."""
        return self.t / self.period

    @property
    def command(self) -> tuple[float, float, float]:
        """The ``(forward, left, turn)`` this step is making (clamped, scaled by the start-up)."""
        f, lft, trn = self._cmd
        k = self._stride
        return f * k, lft * k, trn * k

    @property
    def standing(self) -> bool:
        """True when not walking: no rock, no lift, feet home."""
        return self.activation <= 0.0 and self._stride <= 0.0 and not any(self._cur)

    def _new_step(self, forward: float, left: float, turn: float, *, early: bool) -> None:
        self.stance = "R" if self.stance == "L" else "L"
        self.step_count += 1
        self._start = self._cur if early else self._end
        self._cmd = (forward, left, turn)
        self._stride = max(0.0, min(1.0, 2.0 * self.activation - 1.0))

    def tick(
        self,
        dt: float,
        forward: float = 0.0,
        left: float = 0.0,
        turn: float = 0.0,
        *,
        coronal_cop: float | None = None,
        power: float = 0.0,
    ) -> dict[str, float]:
        """Advance by ``dt`` and return the leg joint targets for this tick."""
        return legs_targets(
            *self.feet(dt, forward, left, turn, coronal_cop=coronal_cop, power=power)
        )

    def feet(
        self,
        dt: float,
        forward: float = 0.0,
        left: float = 0.0,
        turn: float = 0.0,
        *,
        coronal_cop: float | None = None,
        power: float = 0.0,
    ) -> FeetTargets:
        """Advance by ``dt`` and return where the feet go this tick, before inverse kinematics:
        ``(lx, ly, lh, rx, ry, rh, hyp)``, each ankle relative to its hip point (``h`` the
        hip-to-sole height) and the shared hip yaw-pitch (see
        :func:`~taskhier.domains.soccer.nao.kinematics.leg_targets`)."""
        # Called every tick by every walking robot: `command`, `standing` and the clamps of
        # the activation are written out here (the same values).
        f, lft, trn = self._cmd
        k = self._stride
        forward, left, turn = limit_command(
            forward,
            left,
            turn,
            power,
            current=(f * k, lft * k, trn * k),
            combined=self.combined_limit,
        )
        wants = forward != 0.0 or left != 0.0 or turn != 0.0
        if wants:
            act = self.activation + self._ramp * dt
            act = self.activation = act if act < 1.0 else 1.0
        else:
            act = self.activation - self._ramp * dt
            act = self.activation = act if act > 0.0 else 0.0
            if act <= 0.0 and k <= 0.0 and not any(self._cur):
                self.t = 0.0
                self._cop_prev = None
                return 0.0, 0.0, self.height, 0.0, 0.0, self.height, 0.0

        period = self.period
        if dt != self._sway_dt:
            gain, lag = _sway_response(math.pi / period, dt)
            self._sway_dt = dt
            self._sway_amp = self.sway_cop / gain
            self._sway_lag = lag
        self.t += dt
        reset = False
        if coronal_cop is not None:
            prev = self._cop_prev
            self._cop_prev = coronal_cop
            if prev is not None and self.t >= 0.75 * period:
                # The COP crossing from the stance side to the swing side ends the step.
                if self.stance == "L":
                    reset = prev > 0.0 >= coronal_cop
                else:
                    reset = prev < 0.0 <= coronal_cop
        if self.t >= period or reset:
            self.t = max(0.0, self.t - period) if not reset else 0.0
            self._new_step(forward, left, turn, early=reset)

        phi = self.t / period
        s = 0.5 - 0.5 * math.cos(math.pi * phi)
        sgn = 1.0 if self.stance == "L" else -1.0
        f, lft, trn = self._cmd
        k = self._stride
        f *= k
        lft *= k
        trn *= k
        # Stance ends at (-f/2, -left/2), swing at (+f/2, +left/2); the yaw-pitch at sgn*turn/2.
        lx0, ly0, rx0, ry0, hyp0 = self._start
        if sgn > 0.0:
            lx_e, ly_e, rx_e, ry_e = -0.5 * f, -0.5 * lft, 0.5 * f, 0.5 * lft
        else:
            lx_e, ly_e, rx_e, ry_e = 0.5 * f, 0.5 * lft, -0.5 * f, -0.5 * lft
        hyp_e = 0.5 * sgn * trn
        self._end = (lx_e, ly_e, rx_e, ry_e, hyp_e)
        lx = lx0 + (lx_e - lx0) * s
        ly = ly0 + (ly_e - ly0) * s
        rx = rx0 + (rx_e - rx0) * s
        ry = ry0 + (ry_e - ry0) * s
        hyp = hyp0 + (hyp_e - hyp0) * s
        self._cur = (lx, ly, rx, ry, hyp)

        sway = -sgn * act * self._sway_amp * math.sin(math.pi * phi + self._sway_lag)
        lift = k * self.lift * (0.5 - 0.5 * math.cos(2.0 * math.pi * phi))
        h = self.height
        if sgn > 0.0:
            lh, rh = h, h - lift
        else:
            lh, rh = h - lift, h
        return lx, ly + sway, lh, rx, ry + sway, rh, hyp
