import math
import pickle

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.learned import StrikerPolicy, TablePolicy, TreePolicy
from taskhier.domains.soccer.learned.features import KickView
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.nao.kick_spot import KICK_X, KICK_Y
from taskhier.domains.soccer.runswift import RunswiftTeam

TREE = """
if side <= 0.0:
    if ahead <= 0.04: 'kick(R)'
    else: approach
else: approach
"""


def view(feet_x: float, feet_y: float) -> KickView:
    return KickView(feet_x, feet_y, 0.2, 0.0, True, "approach", "R")


def test_a_table_is_greedy_and_approaches_where_it_knows_nothing() -> None:
    here = view(KICK_X, -KICK_Y)
    policy = TablePolicy({here.cell(): [0.5, -math.inf, 1.0]})
    assert policy(here) == "kick(R)"
    assert policy(view(KICK_X, KICK_Y)) == "approach"  # a cell never visited
    assert TablePolicy({here.cell(): [1.0, 1.0, 1.0]})(here) == "approach"  # ties
    assert pickle.loads(pickle.dumps(policy))(here) == "kick(R)"


def test_a_tree_in_the_text_form_decides_and_pickles_as_text() -> None:
    tree = TreePolicy(TREE)
    assert tree(view(KICK_X, -KICK_Y)) == "kick(R)"
    assert tree(view(KICK_X + 0.1, -KICK_Y)) == "approach"
    assert tree(view(KICK_X, KICK_Y)) == "approach"
    again = pickle.loads(pickle.dumps(tree))
    assert again.text == TREE and again(view(KICK_X, -KICK_Y)) == "kick(R)"


def test_a_striker_policy_that_always_approaches_plays_the_hand_coded_match() -> None:
    """With no learned values the chooser approaches everywhere; in the ready phase that is
    the kick with the Striker's foot: the hand-coded Striker, decision for decision."""
    rules = MatchRules(halves=1, half_seconds=20.0, ready_seconds=2.0, set_seconds=1.0)
    snapshots: dict[str, list[tuple[float, ...]]] = {"hand": [], "table": []}

    def play(name: str, team: RunswiftTeam) -> None:
        def watch(world: object) -> None:
            snapshots[name].append(world.snapshot())  # type: ignore[attr-defined]

        play_match(team, TEAMS["simple"], rules=rules, seed=4, on_tick=watch)

    play("hand", RunswiftTeam(seed=4))
    play("table", RunswiftTeam(seed=4, striker_policy=StrikerPolicy(TablePolicy({}))))
    assert len(snapshots["hand"]) > 2000
    assert snapshots["table"] == snapshots["hand"]
