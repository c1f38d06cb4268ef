from taskhier.domains.soccer.learned.features import (
    AHEAD_EDGES,
    DECISION_DISTANCE,
    GOAL_EDGES,
    SIDE_EDGES,
    KickView,
    cell_of,
)
from taskhier.domains.soccer.nao.kick_spot import KICK_X, KICK_Y


def view(phase: str = "approach", distance: float = 0.3, **kw: float) -> KickView:
    values = {"feet_x": KICK_X, "feet_y": -KICK_Y, "goal": 0.0, **kw}
    return KickView(values["feet_x"], values["feet_y"], distance, values["goal"], True, phase, "R")


def test_cells_split_at_the_edges() -> None:
    assert cell_of(KICK_X + AHEAD_EDGES[0] - 1e-6, 0.0, 0.0)[0] == 0
    assert cell_of(KICK_X + AHEAD_EDGES[-1] + 1e-6, 0.0, 0.0)[0] == len(AHEAD_EDGES)
    assert cell_of(0.0, SIDE_EDGES[3] + 1e-6, 0.0)[1] == 4
    assert cell_of(0.0, 0.0, GOAL_EDGES[-1] + 0.1)[2] == len(GOAL_EDGES)
    # the two kick spots fall in different, mirrored cells
    left, right = cell_of(KICK_X, KICK_Y, 0.0), cell_of(KICK_X, -KICK_Y, 0.0)
    assert left[1] != right[1] and left[1] + right[1] == len(SIDE_EDGES)


def test_the_decision_applies_near_the_ball_only() -> None:
    assert view(distance=DECISION_DISTANCE).decides
    assert not view(distance=DECISION_DISTANCE + 0.01).decides
    assert view("ready", distance=0.2).decides
    assert not view("search").decides and not view("kick").decides


def test_variables_are_what_a_tree_reads() -> None:
    v = view(feet_x=KICK_X + 0.01, goal=0.2).variables()
    assert set(v) == {"ahead", "side", "goal", "ball_dist"}
    assert abs(v["ahead"] - 0.01) < 1e-12 and v["goal"] == 0.2
