"""The rUNSWift ``Player``: how a robot reacts to its game state (paper §III), by a decision
tree over game state, penalty and fall, and ``Situation``, what that tree would choose now.

::

    Player ─┬─ GetUp            fallen
            ├─ StandStill       penalised
            ├─ Ready            READY: walk to the kick-off position
            ├─ Stand            INITIAL, SET, FINISHED: stand, the head tracks the ball
            └─ Role             PLAYING

Every mode but ``GetUp`` and ``Role`` ends when ``Situation`` changes, and the Role ends on
it too, so that hierarchical execution, too, follows the game.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Final, NamedTuple

from taskhier.core.actions import Concurrent, Invoke
from taskhier.core.exits import Exit
from taskhier.core.module import Module
from taskhier.domains.soccer.nao.head import HEAD_CENTRE
from taskhier.domains.soccer.nao.joints import HEAD_JOINTS
from taskhier.domains.soccer.runswift.motors import hold
from taskhier.domains.soccer.runswift.perception import GameInfo, Senses
from taskhier.domains.soccer.runswift.walk import still
from taskhier.policies import DecisionTree

PLAYER_POLICY: Final = """\
if getting_up: getup  [fallen]
elif penalised: stand_still  [penalised]
elif game_state == 'READY': ready  [ready]
elif game_state == 'PLAYING': role  [playing]
else: stand  [waiting]
"""
"""The player module's policy: how it reacts to its game state (paper §III)."""


class PlayerState(NamedTuple):
    """What the player reacts to (and the ball's block: reading the tracker every tick keeps
    the robot's filters running on every image and step whatever the player does)."""

    game_state: str
    penalised: bool
    getting_up: bool
    ball: str


def situation_module(senses: Senses) -> Module:
    """``Situation``: what the player's policy would choose now, a fall counting as getting
    up; the modes exit when it changes."""
    player_labels = DecisionTree.parse(PLAYER_POLICY).compile("attrs")
    # The label depends on three small values only: each combination is worked out once
    # (not a throwaway PlayerState and a tree walk every tick).
    known: dict[tuple[str, bool, bool], str] = {}

    def observe(info: GameInfo, fallen: str | None) -> str:
        key = (info.state._name_, info.penalised, fallen is not None)
        label = known.get(key)
        if label is None:
            label = known[key] = player_labels(PlayerState(*key, ""))
        return label

    return Module(
        "Situation",
        inputs=(senses.game, senses.fallen),
        observe=observe,
        doc="the player's mode by its policy: getup, stand_still, ready, role or stand",
    )


def player_module(
    role: Module,
    getup: Module,
    walk: Module,
    head_track: Module,
    look_around: Module,
    walk_to: Module,
    situation: Module,
    senses: Senses,
) -> Module:
    """``Player`` over ``getup``, ``StandStill``, ``Ready``, ``Stand`` and ``role``; the stand
    and walk-in modes are built here on ``walk``, ``head_track``, ``look_around`` and
    ``walk_to``, ending when the ``situation`` changes. It reads the game from the robot's
    GameController packets, and the ball tracker too."""
    stand = Module(
        "Stand",
        inputs=(situation,),
        actions=(Concurrent(Invoke(head_track), still(walk), name="stand⊗look"),),
        exits=(Exit(lambda mode: mode != "stand"),),
        doc="stand; the head may move (SET)",
    )
    stand_still = Module(
        "StandStill",
        inputs=(situation,),
        actions=(Concurrent(*hold(HEAD_JOINTS, HEAD_CENTRE, "centre"), still(walk), name="still"),),
        exits=(Exit(lambda mode: mode != "stand_still"),),
        doc="penalised: stand still, head centred",
    )
    ready = Module(
        "Ready",
        inputs=(senses.game, situation),
        observe=lambda info, mode: (info.kickoff, mode),
        actions=(
            Concurrent(Invoke(look_around), Invoke(walk_to, target=lambda s: s[0]), name="go"),
        ),
        exits=(Exit(lambda s: s[1] != "ready"),),
        doc="READY: walk to the kick-off position, looking around to localise",
    )
    modes: dict[Hashable, Invoke] = {
        "getup": Invoke(getup),
        "stand_still": Invoke(stand_still),
        "ready": Invoke(ready),
        "role": Invoke(role),
        "stand": Invoke(stand),
    }
    player_tree = DecisionTree.parse(PLAYER_POLICY).bind(modes)
    return Module(
        "Player",
        inputs=(senses.game, "GetUp", senses.ball),
        observe=lambda info, busy, b: PlayerState(
            info.state._name_, info.penalised, busy, b.estimate.block
        ),
        actions=tuple(modes.values()),
        policy=player_tree.as_policy(),
        doc="react to the robot's game state: walk in, stand, play, get up",
    )
