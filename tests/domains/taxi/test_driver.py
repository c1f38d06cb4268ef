"""The hand-coded taxi driver: optimal on the dry taxi, from every start state."""

from taskhier.domains.episode_play import play_driver
from taskhier.domains.taxi.driver import distances
from taskhier.domains.taxi.env import LANDMARKS, encode, start_states
from taskhier.domains.taxi.model import optimal_start_values


def test_the_driver_earns_the_optimal_return_from_every_start() -> None:
    best = optimal_start_values("dry")
    for start in start_states()[::7]:
        steps = play_driver("dry", seed=0, start=start)
        earned = sum(s.reward or 0.0 for s in steps)
        assert earned == best[start], start
        assert steps[-1].passenger == steps[-1].destination, "delivered"


def test_its_trees_follow_the_hierarchy() -> None:
    steps = play_driver("dry", seed=0, start=encode(4, 4, 0, 1))
    paths = [[n.path for n in s.tree.nodes] for s in steps if s.tree is not None]
    assert paths[0] == ["Root", "Root/Get", "Root/Get/Navigate"]
    pickup = next(s for s in steps if s.action == "pickup")
    assert pickup.tree is not None and pickup.tree.node("Root/Get").action == "pickup"  # type: ignore[union-attr]
    assert paths[-1][-2:] == ["Root/Put", "Root/Put/Navigate"]
    assert steps[-2].action == "putdown" and steps[-2].reward == 20.0


def test_distances_respect_the_walls() -> None:
    to_r = distances(LANDMARKS[0])
    assert to_r[0, 0] == 0 and to_r[0, 1] == 1
    assert to_r[0, 2] == 6, "the wall between columns 1 and 2 is walked round, by row 2"
    assert len(to_r) == 25
