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
every 10 ms tick. Perception modules (:mod:`.perception`) feed the ball and the pose to
whichever module reads them. Each module is built once and shared by every module that
invokes or reads it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

from taskhier.core.actions import Action, Concurrent, Invoke
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.soccer.runswift.body import body_module
from taskhier.domains.soccer.runswift.getup import getup_module
from taskhier.domains.soccer.runswift.goalie import goalie_module
from taskhier.domains.soccer.runswift.head import head_track_module, look_around_module
from taskhier.domains.soccer.runswift.perception import ball_tracker, localiser, obstacles
from taskhier.domains.soccer.runswift.player import player_module, situation_module
from taskhier.domains.soccer.runswift.role import algorithm_1, role_module
from taskhier.domains.soccer.runswift.striker import striker_module
from taskhier.domains.soccer.runswift.supporter import supporter_module
from taskhier.domains.soccer.runswift.walk import walk_module
from taskhier.domains.soccer.runswift.walk_to import walk_to_module
from taskhier.policies import ROLE_CONSTANTS, role_tree

#: Sensors every player reads (in its scope, e.g. ``P2.time``); the root reads ``game_state``.
PLAYER_SENSORS: Final = (
    "time",
    "motion",
    "perception",
    "cop",
    "fallen",
    "game_state",
    "penalised",
    "kickoff",
    "attack",
    "player",
    "other_ball_distance",
)


def build_hierarchy(
    players: Sequence[int] = (1, 2, 3),
    *,
    thresholds: dict[str, float] | None = None,
) -> Hierarchy:
    """The team's task-hierarchy: a game controller over one scoped player per robot.

    ``thresholds`` are Algorithm 1's T1 and T2 (m); zeros remove its hysteresis. T2 may not
    exceed T1: a striker and a supporter would then both end through their goals."""
    constants = thresholds or ROLE_CONSTANTS
    t1, t2 = constants.get("T1"), constants.get("T2")
    if t1 is None or t2 is None or t2 > t1:
        raise ValueError(f"thresholds: expected T1 >= T2 (metres), got {constants!r}")
    role_label = role_tree(constants).compile("attrs")
    pick = algorithm_1(role_label)

    ball = ball_tracker()
    pose = localiser()
    robots = obstacles()
    walk = walk_module()
    head_track = head_track_module(ball)
    look_around = look_around_module()
    walk_to = walk_to_module(walk, pose, robots)
    body = body_module(walk, ball, pose, robots)
    striker = striker_module(walk, head_track, look_around, body, ball, pose, pick)
    supporter = supporter_module(head_track, walk_to, ball, pose, pick)
    goalie = goalie_module(striker, head_track, walk_to, ball, pose)
    situation = situation_module()
    role = role_module(striker, supporter, goalie, ball, situation, role_label)
    getup = getup_module()
    player = player_module(role, getup, walk, head_track, look_around, walk_to, situation, ball)

    branches = [Invoke(player, instance=f"Player{n}", scope=f"P{n}") for n in players]
    launch: Action = branches[0] if len(branches) == 1 else Concurrent(*branches, name="players")
    root = Module(
        "GameController",
        inputs=("game_state",),
        observe=lambda state: state.name,
        actions=(launch,),
        doc="the game states; every state runs the players concurrently (paper Fig. 2)",
    )
    return Hierarchy(root, sensors=PLAYER_SENSORS)
