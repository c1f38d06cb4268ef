"""The rUNSWift ``Striker``: search for the ball, approach it from the right side (localising
first when the localiser asks for it), kick towards the goal. It ends after its kick or when
the ball it had is lost; the Role also ends it when Algorithm 1 hands over to the teammate.

::

    Striker ┬─ Search           ball lost: turn, head sweeping
            ├─ Localise ⊕ ApproachBall
            └─ Kick(L) | Kick(R)
    ApproachBall ── HeadTrack ⊗ Body      Localise ── LookAround ⊗ Body
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final, NamedTuple

from taskhier.core.actions import Action, Concurrent, Invoke, Sequential
from taskhier.core.exits import Exit
from taskhier.core.module import InstancePolicy, Module
from taskhier.domains.soccer.nao.approach import SEARCH_TURN
from taskhier.domains.soccer.nao.kick_spot import kickable
from taskhier.domains.soccer.nao.kinematics import Leg
from taskhier.domains.soccer.runswift.body import LegChoice
from taskhier.domains.soccer.runswift.geometry import goal_bearing
from taskhier.domains.soccer.runswift.kick import kick_module
from taskhier.domains.soccer.runswift.perception import Ball, Senses
from taskhier.domains.soccer.runswift.role import Algorithm1
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD, timed
from taskhier.execution.instance import Instance
from taskhier.perception import PoseEstimate

#: The striker kicks when the opponent goal is within this bearing (rad).
KICK_AIM: Final = 0.35
#: The striker's phases in which it runs its kick: ready to start it, and under way.
KICKING: Final = ("ready", "kick")
#: An approach is repeated (after localising, if the localiser asks for it) every so many
#: seconds.
APPROACH_TIME: Final = 8.0
#: The longest look for goal posts (s); it ends sooner as soon as the localiser is localised.
LOCALISE_MAX: Final = 2.0


@dataclass
class _StrikerMemory(LegChoice):
    """The leg choice, and what this invocation has seen: its kick begun, its ball."""

    kicking: bool = False
    saw_ball: bool = False


class StrikerState(NamedTuple):
    """``phase``: search, approach, ready (to kick with ``leg``) or kick (under way), or why
    it ends: kicked (its kick played to the end) or lost (the ball it had); ``localised`` for
    the ⊕ order; ``role``: what Algorithm 1 picks for this robot as striker now (the Role's
    goal reads it)."""

    phase: str
    leg: Leg
    localised: bool
    role: str = "striker"


def kick_ready(ball: Ball, leg: Leg, goal: float) -> bool:
    """Whether the ball sits at ``leg``'s kick spot with the goal ahead."""
    return ball.block != "lost" and kickable(ball.feet_x, ball.feet_y, leg) and abs(goal) < KICK_AIM


def striker_module(
    walk: Module,
    head_track: Module,
    look_around: Module,
    body: Module,
    senses: Senses,
    algorithm_1: Algorithm1,
    policy: InstancePolicy | None = None,
) -> Module:
    """``Striker`` with its ``Search``, ``Localise``, ``ApproachBall`` and kicks, over the
    given walk, head and body modules and the robot's ``senses``; ``policy`` replaces the
    hand-coded choice among them (e.g. a learned one, :mod:`taskhier.domains.soccer.learned`)."""
    ball, pose = senses.ball, senses.pose
    approach_ball = Module(
        "ApproachBall",
        inputs=("time", ball, pose, senses.attack, "@leg"),
        actions=(Concurrent(Invoke(head_track), Invoke(body), name="head⊗body"),),
        **timed(
            APPROACH_TIME,
            lambda _, b, p, attack, leg: (
                b.block == "lost" or kick_ready(b, leg, goal_bearing(p, attack))
            ),
        ),
        doc="head tracks the ball while the body walks to it, until the ball is at the "
        "striker's kicking foot (or lost)",
    )
    localise = Module(
        "Localise",
        inputs=("time", pose),
        actions=(Concurrent(Invoke(look_around), Invoke(body), name="look⊗body"),),
        **timed(LOCALISE_MAX, lambda _, p: p.block == "localised"),
        doc="look for the goal posts (taking the eye off the ball) while walking on, until "
        "the localiser is localised",
    )
    search = Module(
        "Search",
        inputs=(ball,),
        actions=(
            Concurrent(
                Invoke(look_around),
                Invoke(walk, forward=0.0, left=0.0, turn=SEARCH_TURN, power=0.0),
                name="sweep⊗turn",
            ),
        ),
        exits=(Exit(lambda b: b.block != "lost"),),
        doc="turn on the spot with the head sweeping until the ball is seen",
    )
    kick = kick_module(walk, senses.gait)
    kicks = {leg: Invoke(kick, instance=f"Kick{leg}", leg=leg, name=f"kick({leg})") for leg in "LR"}

    def approach_order(s: StrikerState, remaining: Sequence[Invoke]) -> Invoke:
        first = "ApproachBall" if s.localised else "Localise"
        return next((r for r in remaining if r.instance == first), remaining[0])

    localise_and_approach = Sequential(
        Invoke(localise),
        Invoke(approach_ball, leg=lambda s: s.leg),
        choose=approach_order,
        name="localise⊕approach",
    )

    def striker_observe(
        m: _StrikerMemory,
        b: Ball,
        p: PoseEstimate,
        attack: float,
        kick_l: bool,
        kick_r: bool,
        other: float,
    ) -> StrikerState:
        localised = p.block == "localised"
        if kick_l or kick_r:
            m.kicking = True
            return StrikerState("kick", "L" if kick_l else "R", localised)
        if m.kicking:
            return StrikerState("kicked", m.leg, localised)
        leg = m.update(b)
        role = algorithm_1("striker", b, other)
        if b.block == "lost":
            return StrikerState("lost" if m.saw_ball else "search", leg, localised, role)
        m.saw_ball = True
        if kick_ready(b, leg, goal_bearing(p, attack)):
            return StrikerState("ready", leg, localised, role)
        return StrikerState("approach", leg, localised, role)

    def striker_start(inst: Instance) -> None:
        inst.memory.kicking = inst.memory.saw_ball = False

    striker_actions: dict[str, Action] = {
        "search": Invoke(search),
        "approach": localise_and_approach,
    }

    def hand_coded(s: StrikerState) -> Action:
        return kicks[s.leg] if s.phase in KICKING else striker_actions[s.phase]

    return Module(
        "Striker",
        inputs=(ball, pose, senses.attack, "KickL", "KickR", senses.teammates),
        memory=_StrikerMemory,
        observe=striker_observe,
        actions=(*striker_actions.values(), *kicks.values()),
        policy=hand_coded if policy is None else policy,
        exits=(Exit(lambda s: s.phase in ("kicked", "lost")),),
        on_start=striker_start,
        period=BEHAVIOUR_PERIOD,
        doc="search for the ball, approach it from the right side, kick towards the goal; "
        "ends after the kick or when the ball it had is lost",
    )
