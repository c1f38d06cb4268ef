"""The rUNSWift 2010 team's task-hierarchy (paper Fig. 6): a game controller over one scoped
player per robot, down to the walk, the legs and the joint motors.

::

    GameController ── ⊗ Player1 … Player3            (one branch per robot, each in its scope)
    Player ── GetUp | StandStill | Ready | Stand | Role          (:mod:`.player`)
    Role ── Goalie (player 1) | Striker | Supporter by Algorithm 1  (:mod:`.role`)
    Striker ── Search | Localise ⊕ ApproachBall | Kick(L) | Kick(R)  (:mod:`.striker`)
    Supporter ── HeadTrack ⊗ WalkTo                            (:mod:`.supporter`)
    Goalie ── Patrol | Striker                                 (:mod:`.goalie`)
    ApproachBall ── HeadTrack ⊗ Body      Localise ── LookAround ⊗ Body   (:mod:`.head`)
    Body (walk types: straight, slow, circle, align, avoid) ── Walk   (:mod:`.body`)
    Walk ── LeftLeg ⊗ RightLeg ── motors          (:mod:`.walk`, :mod:`.legs`, :mod:`.motors`)

Every mode has natural exits (the striker after its kick, when its ball is lost or a
teammate is closer; the supporter when the ball comes close or is forgotten; the goalie when
the ball leaves its zone or after a clearance), so hierarchical execution re-runs Algorithm 1
as the game goes, as polling does. Behaviour modules decide every
:data:`~.timing.BEHAVIOUR_PERIOD` ticks (about the camera's 30 Hz); the walk, legs and motors
every 10 ms tick. The robot's perception modules (:mod:`.perception`: its game from its own
GameController packets, odometry, ball, pose, robots seen, falls, teammates' messages, and
the walk generator, :mod:`.gait`) read only its sensors and messages; the engine keeps one
instance of each per robot. Each module is built once and shared by every module that
invokes or reads it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

from taskhier.core.actions import Action, Concurrent, Invoke
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import InstancePolicy, Module
from taskhier.domains.soccer.runswift.body import body_module
from taskhier.domains.soccer.runswift.gait import WALK_REQUEST_SENSOR
from taskhier.domains.soccer.runswift.getup import getup_module
from taskhier.domains.soccer.runswift.goalie import goalie_module
from taskhier.domains.soccer.runswift.head import head_track_module, look_around_module
from taskhier.domains.soccer.runswift.perception import SENSE_SENSORS, game_state, senses
from taskhier.domains.soccer.runswift.player import player_module, situation_module
from taskhier.domains.soccer.runswift.role import algorithm_1, role_module
from taskhier.domains.soccer.runswift.striker import striker_module
from taskhier.domains.soccer.runswift.supporter import supporter_module
from taskhier.domains.soccer.runswift.walk import walk_module
from taskhier.domains.soccer.runswift.walk_to import walk_to_module
from taskhier.policies import ROLE_CONSTANTS, role_tree

#: Sensors every player reads (in its scope, e.g. ``P2.sightings``): what its hardware and
#: radio give, and the walk request its last command carried. The root reads the unscoped
#: ``game_packets`` and ``time``.
PLAYER_SENSORS: Final = (*SENSE_SENSORS, WALK_REQUEST_SENSOR)


def build_hierarchy(
    players: Sequence[int] = (1, 2, 3),
    *,
    thresholds: dict[str, float] | None = None,
    team_number: int = 0,
    attack_guess: float = 1.0,
    seed: int = 0,
    striker_policy: InstancePolicy | None = None,
) -> Hierarchy:
    """The team's task-hierarchy: a game controller over one scoped player per robot.

    ``thresholds`` are Algorithm 1's T1 and T2 (m); zeros remove its hysteresis. T2 may not
    exceed T1: a striker and a supporter would then both end through their goals. The robots
    play for ``team_number``, attack along ``attack_guess`` (+1: towards +x) until their
    first GameController packet says otherwise, and their filters draw from ``seed``.
    ``striker_policy`` replaces the Striker's hand-coded policy (a learned one)."""
    constants = thresholds or ROLE_CONSTANTS
    t1, t2 = constants.get("T1"), constants.get("T2")
    if t1 is None or t2 is None or t2 > t1:
        raise ValueError(f"thresholds: expected T1 >= T2 (metres), got {constants!r}")
    role_label = role_tree(constants).compile("attrs")
    pick = algorithm_1(role_label)

    own = senses(team_number, attack_guess=attack_guess, seed=seed)
    walk = walk_module(own.gait)
    head_track = head_track_module(own.ball)
    look_around = look_around_module()
    walk_to = walk_to_module(walk, own.pose, own.robots)
    body = body_module(walk, own)
    striker = striker_module(walk, head_track, look_around, body, own, pick, striker_policy)
    supporter = supporter_module(head_track, walk_to, own, pick)
    goalie = goalie_module(striker, head_track, walk_to, own)
    situation = situation_module(own)
    role = role_module(striker, supporter, goalie, own, situation, role_label)
    getup = getup_module(own.fallen)
    player = player_module(role, getup, walk, head_track, look_around, walk_to, situation, own)

    branches = [Invoke(player, instance=f"Player{n}", scope=f"P{n}") for n in players]
    launch: Action = branches[0] if len(branches) == 1 else Concurrent(*branches, name="players")
    root = Module(
        "GameController",
        inputs=(game_state(team_number),),
        actions=(launch,),
        doc="the game states; every state runs the players concurrently (paper Fig. 2)",
    )
    return Hierarchy(root, sensors=(*PLAYER_SENSORS, "game_packets"))
