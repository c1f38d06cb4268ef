"""The player's Situation: what the player's policy would choose in each game situation."""

import itertools

from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.runswift.perception import GameInfo, senses
from taskhier.domains.soccer.runswift.player import PLAYER_POLICY, PlayerState, situation_module
from taskhier.policies import DecisionTree


def test_the_situation_is_the_player_policys_label_in_every_situation() -> None:
    observe = situation_module(senses()).observe
    assert observe is not None
    labels = DecisionTree.parse(PLAYER_POLICY).compile("attrs")
    for _ in range(2):  # asked again, a situation gives what it gave the first time
        for state, penalised, fallen in itertools.product(
            GameState, (False, True), (None, "front")
        ):
            info = GameInfo(state, penalised, 1.0, (0.0, 0.0, 0.0), None)
            expected = labels(PlayerState(state.name, penalised, fallen is not None, ""))
            assert observe(info, fallen) == expected
