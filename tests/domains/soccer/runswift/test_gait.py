"""The walk generator as a perception module: it moves on the walk the robot asked for in
its last tick, holds without a request, and starts again after a fall or a placement."""

from __future__ import annotations

from typing import Any

from taskhier import Engine, Hierarchy, Module, Primitive
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.runswift.gait import STANDING_FEET, WALK_REQUEST_SENSOR, gait
from taskhier.domains.soccer.runswift.perception import GameInfo, Placement

PLAYING = GameInfo(GameState.PLAYING, False, 1.0, (0.0, 0.0, 0.0), None)
PLACED = PLAYING._replace(placed=Placement((0.0, -3.0, 1.57), 0.1))


def generator() -> Engine:
    """An engine whose root reads only the gait, fed the game, the fall and the COP as
    sensors through stand-in perception modules."""
    game = Module("Game", inputs=("game",))
    fallen = Module("Fallen", inputs=("fallen",))
    cop = Module("Cop", inputs=("cop",))

    root = Module("Robot", inputs=(gait(game, fallen, cop),), actions=(Primitive("noop", 0),))
    sensors = (WALK_REQUEST_SENSOR, "game", "fallen", "cop")
    return Engine(Hierarchy(root, sensors=sensors))


def tick(engine: Engine, request: Any, **overrides: Any) -> Any:
    values = {WALK_REQUEST_SENSOR: request, "game": PLAYING, "fallen": None, "cop": None}
    values.update(overrides)
    engine.tick(values)
    return engine.instance("Robot/Gait").state


def test_a_request_makes_the_feet_move_and_a_tick_without_one_starts_again_from_standing() -> None:
    """Without a request a keyframe motion (a kick, a get-up) had the legs: the old step is
    meaningless afterwards (a robot that went on with it fell at once after each get-up)."""
    engine = generator()
    assert tick(engine, None).feet == STANDING_FEET
    for _ in range(60):
        moving = tick(engine, (0.04, 0.0, 0.0, 0.0))
    assert not moving.standing and moving.feet != STANDING_FEET
    again = tick(engine, None)
    assert again.standing and again.feet == STANDING_FEET
    assert tick(engine, (0.04, 0.0, 0.0, 0.0)).phase < moving.phase


def test_a_fall_or_a_placement_starts_the_gait_again_from_standing() -> None:
    for overrides in ({"fallen": "front"}, {"game": PLACED}):
        engine = generator()
        for _ in range(60):
            tick(engine, (0.04, 0.0, 0.1, 0.0))
        again = tick(engine, (0.04, 0.0, 0.1, 0.0), **overrides)
        assert again.standing and again.feet == STANDING_FEET
