"""The players learn their teammates' ball distances only from the team's messages: late,
sometimes lost, at most 5 a second, and counted as infinitely far once stale."""

from __future__ import annotations

import math

from taskhier.domains.soccer.comms import IDEAL, STALE_AFTER, DeliveryModel
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.sim.world import World

RULES = MatchRules(halves=1, half_seconds=20.0, ready_seconds=4.0, set_seconds=1.0)


def heard(comms: DeliveryModel) -> tuple[dict[str, int], list[tuple[float, float, float]]]:
    """Play a short match; the team's message counts and, each tick: the time, what player 2
    heard of player 3's ball distance, and how old player 2's last message from player 3 is."""
    team = RunswiftTeam(seed=1)
    samples: list[tuple[float, float, float]] = []

    def tick(world: World) -> None:
        two = team.robots[2]
        board = two.board()
        age = None if board is None else board.age(3, world.time)
        samples.append(
            (
                world.time,
                two.engine.perception[("P2.", "Teammates")].state,
                math.inf if age is None else age,
            )
        )

    result = play_match(team, TEAMS["stand"], rules=RULES, seed=1, on_tick=tick, comms=comms)
    return result.messages["A"], samples


def test_a_blackout_makes_teammates_stale_and_infinitely_far() -> None:
    model = DeliveryModel(seed=1).blackout(12.0, 18.0)
    counts, samples = heard(model)
    before = [d for t, d, _ in samples if 8.0 <= t < 12.0]
    during = [d for t, d, _ in samples if 12.0 + STALE_AFTER + 0.1 <= t < 18.0]
    after = [d for t, d, _ in samples if 20.0 <= t < 25.0]
    assert any(math.isfinite(d) for d in before), "player 3's ball distance was heard"
    assert during and all(math.isinf(d) for d in during), "stale: counted as infinitely far"
    assert any(math.isfinite(d) for d in after), "heard again after the blackout"
    assert counts["lost"] > 0


def test_messages_are_rate_limited_and_arrive_late() -> None:
    ideal, instant = heard(IDEAL)
    limited, late = heard(DeliveryModel(seed=1, rate_hz=5.0, latency=0.2, jitter=0.0, loss=0.0))
    assert limited["sent"] < ideal["sent"] / 10, "5 a second"
    assert limited["lost"] == 0 and limited["refused"] == 0, "the robots keep the limit"
    played = [age for t, _, age in late if t > 6.0]
    # The board ages a message from its arrival: at 5 Hz the next one comes 0.2 s later (the
    # latency shifts every arrival alike), without limit one comes every tick.
    assert played and max(played) <= 0.2 + 0.01 + 1e-9
    assert max(age for t, _, age in instant if t > 6.0) <= 0.01 + 1e-9
