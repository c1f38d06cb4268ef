"""Dietterich's taxi hierarchy: Root → Get, Put; Get → Navigate(t), Pickup;
Put → Navigate(t), Putdown; Navigate(t) → north, south, east, west.

Every module reads the four taxi sensors, so its state is (row, col, passenger, destination);
`TaxiAbstraction` then says which of those variables each learned value depends on.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

from taskhier.core.actions import Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.taxi.env import (
    ACTION_NAMES,
    EAST,
    IN_TAXI,
    LANDMARKS,
    NORTH,
    PICKUP,
    PUTDOWN,
    SOUTH,
    WEST,
)
from taskhier.learning.policy import LearnedPolicy

SENSORS = ("row", "col", "passenger", "destination")
MOVES = tuple(Primitive("taxi", a, name=ACTION_NAMES[a]) for a in (NORTH, SOUTH, EAST, WEST))
PICKUP_ACTION = Primitive("taxi", PICKUP, name="pickup")
PUTDOWN_ACTION = Primitive("taxi", PUTDOWN, name="putdown")
TaxiState = tuple[int, int, int, int]


def _at(target: int) -> Exit:
    def at_landmark(state: TaxiState) -> bool:
        return (state[0], state[1]) == LANDMARKS[target]

    at_landmark.__name__ = f"at_{'RGYB'[target]}"
    return Exit(at_landmark)


def _carrying(state: TaxiState) -> bool:
    return state[2] == IN_TAXI


def _not_carrying(state: TaxiState) -> bool:
    return state[2] != IN_TAXI


def build_taxi() -> Hierarchy:
    """The four learned modules of Dietterich's taxi task, each with a `LearnedPolicy`."""
    navigate = Module(
        "Navigate",
        inputs=SENSORS,
        actions=MOVES,
        policy=LearnedPolicy(),
        doc="Drive to landmark `target`; ends there (its goal).",
    )

    def go(target: int) -> Invoke:
        return Invoke(navigate, _at(target), target=target)

    get = Module(
        "Get",
        inputs=SENSORS,
        actions=(*(go(t) for t in range(4)), PICKUP_ACTION),
        policy=LearnedPolicy(),
        exits=(Exit(_carrying),),
        doc="Fetch the passenger; ends once the passenger is in the taxi.",
    )
    put = Module(
        "Put",
        inputs=SENSORS,
        actions=(*(go(t) for t in range(4)), PUTDOWN_ACTION),
        policy=LearnedPolicy(),
        exits=(Exit(_not_carrying),),
        doc="Deliver the passenger; ends once the passenger is out of the taxi.",
    )
    root = Module(
        "Root",
        inputs=SENSORS,
        actions=(Invoke(get), Invoke(put)),
        policy=LearnedPolicy(),
        doc="Get, then Put.",
    )
    return Hierarchy(root, sensors=SENSORS)


def build_flat_taxi() -> Module:
    """One module over all six primitives, for flat Q-learning."""
    return Module(
        "Flat",
        inputs=SENSORS,
        actions=(*MOVES, PICKUP_ACTION, PUTDOWN_ACTION),
        policy=LearnedPolicy(),
    )


class TaxiAbstraction:
    """Dietterich-style state abstraction of the taxi values.

    Navigate's completions depend on the taxi's position and the target; Get's on where the
    passenger is, Put's on the destination, Root's on both; after a Pickup or Putdown only
    whether it was legal matters. Primitive rewards depend on nothing for moves, on whether
    the taxi is at the passenger for Pickup, and on the landmark for Putdown.
    """

    def completion_key(
        self, module: str, params: tuple[Any, ...], action: str, state: Any
    ) -> Hashable:
        row, col, passenger, dest = state
        if module == "Navigate":
            return (row, col, params, action)
        if action == "pickup":
            return (action, _at_passenger(state))
        if action == "putdown":
            return (action, (row, col) == LANDMARKS[dest])
        if module == "Get":
            return (passenger, action)
        if module == "Put":
            return (dest, action)
        if action == "Get":
            return (passenger, dest, action)
        return (action,)

    def leaf_key(self, module: str, action: str, state: Any) -> Hashable:
        row, col, _, dest = state
        if action == "pickup":
            return (action, _at_passenger(state))
        if action == "putdown":
            return (action, (row, col) == LANDMARKS[dest], (row, col) in LANDMARKS)
        return (action,)


def _at_passenger(state: TaxiState) -> bool:
    row, col, passenger, _ = state
    return passenger < IN_TAXI and (row, col) == LANDMARKS[passenger]
