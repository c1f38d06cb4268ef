"""The four-room controller of paper Fig. 3: a House module over concurrent X and Y children.

X and Y each read one coordinate and partition it into two blocks; the House's state is the
room, the product of the two blocks. In each room the House takes a concurrent action that
gives X and Y goal exits, e.g. (x=2, null) ⊗ (y=9, up) in the upper-left room to leave.
"""

from __future__ import annotations

from taskhier.core.actions import NULL, Action, Concurrent, Invoke, Primitive, Scheme
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.fourroom.env import ROOM

LEFT = Primitive("x", -1, name="left")
RIGHT = Primitive("x", +1, name="right")
DOWN = Primitive("y", -1, name="down")
UP = Primitive("y", +1, name="up")

ROOMS = {
    (0, 0): "lower-left",
    (1, 0): "lower-right",
    (0, 1): "upper-left",
    (1, 1): "upper-right",
}

#: The goal of each room's concurrent action: ((x goal, x exit action), (y goal, y exit action)).
ROUTE: dict[str, tuple[tuple[int, Action], tuple[int, Action]]] = {
    "lower-left": ((2, NULL), (4, UP)),
    "lower-right": ((7, NULL), (4, UP)),
    "upper-right": ((5, LEFT), (7, NULL)),
    "upper-left": ((2, NULL), (9, UP)),
}


def axis_module(name: str, sensor: str, lower: Primitive, higher: Primitive) -> Module:
    """A child that moves one coordinate to its goal, then takes the goal's exit action."""

    def move_to_goal(position: int, call: Invoke) -> Action:
        goal = call.goal
        if goal is None:
            return NULL
        target = goal.when
        if position < target:
            return higher
        if position > target:
            return lower
        return goal.action if goal.action is not None else NULL

    return Module(
        name,
        inputs=(sensor,),
        partition=lambda v: v // ROOM,
        actions=(lower, higher, NULL),
        policy=move_to_goal,
        doc=f"Moves {sensor} to a goal coordinate; its block is the half of the house.",
    )


def build_house(scheme: Scheme | str = Scheme.ALL) -> Hierarchy:
    """The House → X ⊗ Y hierarchy with the hand-coded route out, under one ⊗ scheme."""
    x_module = axis_module("X", "x", LEFT, RIGHT)
    y_module = axis_module("Y", "y", DOWN, UP)
    per_room = {
        room: Concurrent(x_module, y_module, scheme=scheme, exit=goals)
        for room, goals in ROUTE.items()
    }
    house = Module(
        "House",
        inputs=("X", "Y"),
        observe=lambda bx, by: ROOMS[bx, by],
        actions=tuple(per_room.values()),
        policy=per_room,
        exits=(Exit("upper-left", per_room["upper-left"]),),
        doc="Picks the room's concurrent action; exits after leaving from the upper-left room.",
    )
    return Hierarchy(house, sensors=("x", "y"))
