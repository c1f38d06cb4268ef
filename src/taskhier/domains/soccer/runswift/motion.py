"""The rUNSWift 2010 motion levels: walk (7), legs (8) and joint motors (9), plus stand, kick
and get-up, as taskhier modules.

Every leaf is a motor primitive: one Nao joint, whose target is read from its module's state.
The walk's state is the gait's phase and support foot; its one action is the concurrent
left-leg ⊗ right-leg, each leg module placing its foot on the sinusoidal path the gait gives
it (state: the foot's height above the ground) through its hip, knee and ankle motors.

A robot has one gait generator and one keyframe player, whoever invokes them: they are its
:class:`Motion`, read as the sensor ``motion``, so that switching from one behaviour's walk
to another's keeps the step going instead of restarting it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Final, NamedTuple

from taskhier.core.actions import Concurrent, Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.fall import FallSide
from taskhier.domains.soccer.nao.gait import STAND_HEIGHT, FeetTargets, Walk, stand_pose
from taskhier.domains.soccer.nao.getup import getup_trajectory
from taskhier.domains.soccer.nao.keyframes import MotionPlayer, duration, interpolate
from taskhier.domains.soccer.nao.kicks import KICK_LEFT, KICK_RIGHT
from taskhier.domains.soccer.nao.kinematics import Leg, leg_targets
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.execution.instance import Instance

LEFT_LEG: Final = (
    "LHipYawPitch",
    "LHipRoll",
    "LHipPitch",
    "LKneePitch",
    "LAnklePitch",
    "LAnkleRoll",
)
RIGHT_LEG: Final = ("RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")
LEGS: Final = LEFT_LEG + RIGHT_LEG
HEAD: Final = ("HeadYaw", "HeadPitch")
ARMS: Final = tuple(name for name in stand_pose() if "Shoulder" in name or "Elbow" in name)
STAND_POSE: Final[Mapping[str, float]] = stand_pose()
#: Foot height (m above the ground) above which a leg module's block is "lifted".
LIFTED: Final = 0.004
KICK_FRAMES: Final = {"L": KICK_LEFT, "R": KICK_RIGHT}
KICK_TIME: Final = duration(KICK_RIGHT)
GETUP_FRAMES: Final = {side: getup_trajectory(side) for side in ("front", "back")}
GETUP_TIME: Final = {side: duration(frames) for side, frames in GETUP_FRAMES.items()}


@dataclass
class Motion:
    """A robot's motion generators: the walk's gait and the keyframe player."""

    gait: Walk = field(default_factory=Walk)
    player: MotionPlayer = field(default_factory=MotionPlayer)

    def reset(self) -> None:
        """After a fall or a placement: the gait's phase means nothing any more."""
        self.gait.reset()
        self.player.stop()


def motors(joints: tuple[str, ...], source: str = "joints") -> tuple[Primitive, ...]:
    """One motor primitive per joint, its target read from ``state.<source>[joint]``."""

    def motor(joint: str) -> Primitive:
        def target(state: Any) -> float:
            value: float = getattr(state, source)[joint]
            return value

        target.__name__ = joint
        return Primitive(joint, target, name=joint)

    return tuple(motor(j) for j in joints)


def hold(joints: tuple[str, ...], pose: Mapping[str, float], label: str) -> tuple[Primitive, ...]:
    """Motor primitives holding fixed targets (e.g. the arms down by the sides)."""
    return tuple(Primitive(j, pose[j], name=f"{j}={label}") for j in joints)


# --- level 8: legs ------------------------------------------------------------------------


class LegState(NamedTuple):
    """A leg module's state: its foot's height above the ground, and the joint targets."""

    height: float
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"LegState(height={self.height * 1000:.0f} mm)"


def leg_module(leg: Leg) -> Module:
    """Lift and place one foot where the gait puts it (``@foot``: x, y, hip-to-sole, yaw)."""

    def observe(foot: tuple[float, float, float, float]) -> LegState:
        dx, dy, height, hyp = foot
        return LegState(STAND_HEIGHT - height, leg_targets(leg, dx, dy, height, hyp))

    joints = LEFT_LEG if leg == "L" else RIGHT_LEG
    return Module(
        "LeftLeg" if leg == "L" else "RightLeg",
        inputs=("@foot",),
        observe=observe,
        partition=lambda s: "lifted" if s.height > LIFTED else "down",
        actions=(Concurrent(*motors(joints), name="hip+knee+ankle"),),
        doc=f"{'left' if leg == 'L' else 'right'} foot up and down on a sinusoid",
    )


# --- level 7: walk ------------------------------------------------------------------------


class WalkState(NamedTuple):
    """The gait this tick: support foot, phase (0–1) and where the feet go."""

    stance: Leg
    phase: float
    feet: FeetTargets

    def __repr__(self) -> str:
        return f"WalkState(stance={self.stance}, phase={self.phase:.2f})"


def _left_foot(s: WalkState) -> tuple[float, float, float, float]:
    f = s.feet
    return f[0], f[1], f[2], f[6]


def _right_foot(s: WalkState) -> tuple[float, float, float, float]:
    f = s.feet
    return f[3], f[4], f[5], f[6]


def walk_module() -> Module:
    """Alternate the support foot, stabilised by the feet's centre of pressure.

    Arguments: ``forward``, ``left`` (m per step), ``turn`` (rad per step) and ``power``
    (0–1, the fraction of them walked: rUNSWift's power set motor stiffness, which the
    simulator does not model). Input ``cop``: the coronal centre of pressure from the foot
    sensors; its zero crossing late in a step starts the next one (the phase reset)."""

    def observe(
        forward: float, left: float, turn: float, power: float, cop: float | None, motion: Motion
    ) -> WalkState:
        gait = motion.gait
        feet = gait.feet(TICK, forward * power, left * power, turn * power, coronal_cop=cop)
        return WalkState(gait.stance, gait.phase, feet)

    legs = Concurrent(
        Invoke(leg_module("L"), foot=_left_foot),
        Invoke(leg_module("R"), foot=_right_foot),
        name="left⊗right",
    )
    return Module(
        "Walk",
        inputs=("@forward", "@left", "@turn", "@power", "cop", "motion"),
        observe=observe,
        partition=lambda s: s.stance,
        actions=(legs,),
        doc="bipedal walk: support foot alternates, COP feedback resets the phase",
    )


def still(walk: Module, power: float = 1.0) -> Invoke:
    """Invoke the walk with a zero command: it winds down to a stand and stays there."""
    return Invoke(walk, forward=0.0, left=0.0, turn=0.0, power=power, name="Walk(stand)")


# --- kick and get-up ----------------------------------------------------------------------


@dataclass
class _KickMemory:
    leg: Leg = "R"
    active: bool = False
    start: float | None = None


class KickState(NamedTuple):
    """``phase``: idle (not invoked), settle (the walk winds down), strike (the keyframes)
    or done; the block is whether a kick is under way."""

    phase: str
    leg: Leg
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"KickState({self.phase}, leg={self.leg})"


def kick_module(walk: Module) -> Module:
    """Wind the walk down to a stand, then swing the foot named by the invocation's ``leg``
    through the ball. Its parent reads its block (busy) so a kick, once begun, is finished."""

    def observe(m: _KickMemory, now: float, motion: Motion) -> KickState:
        if not m.active:
            return KickState("idle", m.leg, STAND_POSE)
        if m.start is None:
            if not motion.gait.standing:
                return KickState("settle", m.leg, STAND_POSE)
            m.start = now
        elapsed = now - m.start
        if elapsed >= KICK_TIME:
            return KickState("done", m.leg, STAND_POSE)
        return KickState("strike", m.leg, interpolate(KICK_FRAMES[m.leg], elapsed))

    def begin(inst: Instance) -> None:
        memory: _KickMemory = inst.memory
        assert inst.call is not None
        memory.leg = inst.call.params["leg"]
        memory.active = True
        memory.start = None

    def stop(inst: Instance) -> None:
        inst.memory.active = False
        inst.memory.start = None

    settle = still(walk)
    strike = Concurrent(*motors(LEGS), name="strike")
    return Module(
        "Kick",
        inputs=("time", "motion"),
        memory=_KickMemory,
        observe=observe,
        partition=lambda s: s.phase in ("settle", "strike"),
        actions=(settle, strike),
        policy=lambda s: strike if s.phase == "strike" else settle,
        exits=(Exit(lambda s: s.phase in ("done", "idle")),),
        on_start=begin,
        on_interrupt=stop,
        doc="stop, then play the kick keyframes with the chosen foot",
    )


@dataclass
class _GetUpMemory:
    kind: FallSide | None = None
    start: float = 0.0


class GetUpState(NamedTuple):
    """``busy`` while a get-up is under way; ``joints`` its targets this tick."""

    busy: bool
    kind: FallSide | None
    joints: Mapping[str, float]

    def __repr__(self) -> str:
        return f"GetUpState(busy={self.busy}, kind={self.kind})"


def getup_module() -> Module:
    """On a fall (input ``fallen``: front, back or None), play the matching get-up to its end;
    its block (busy) lets the player keep it going although it re-decides every tick."""

    def observe(m: _GetUpMemory, fallen: FallSide | None, now: float, motion: Motion) -> GetUpState:
        if m.kind is not None and now - m.start >= GETUP_TIME[m.kind]:
            m.kind = None
        if m.kind is None and fallen is not None:
            m.kind, m.start = fallen, now
            motion.reset()
        if m.kind is None:
            return GetUpState(False, None, STAND_POSE)
        return GetUpState(True, m.kind, interpolate(GETUP_FRAMES[m.kind], now - m.start))

    return Module(
        "GetUp",
        inputs=("fallen", "time", "motion"),
        memory=_GetUpMemory,
        observe=observe,
        partition=lambda s: s.busy,
        actions=(Concurrent(*motors(HEAD + ARMS + LEGS), name="getup"),),
        exits=(Exit(lambda s: not s.busy),),
        doc="get up from lying front or back (seconds of joint keyframes)",
    )
