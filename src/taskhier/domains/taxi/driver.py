"""A hand-coded taxi driver on Dietterich's hierarchy, to record an episode without learning.

Root → Get, Put; Get → Navigate(t), Pickup; Put → Navigate(t), Putdown, as in
`build_taxi`, with written policies: Root gets the passenger until it is in the taxi, then
puts it; Get and Put drive to the landmark and act there; Navigate takes a move that
shortens the way to its target, the distances found by breadth-first search over the
moves of Gymnasium's own dry Taxi-v4 (so the walls are the environment's, not retyped).
"""

from __future__ import annotations

from collections import deque
from functools import cache
from typing import Any

from taskhier.core.actions import Action, Invoke, Primitive
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, decode, encode, variant
from taskhier.domains.taxi.hierarchy import MOVES, PICKUP_ACTION, PUTDOWN_ACTION, SENSORS

Cell = tuple[int, int]
TaxiState = tuple[int, int, int, int]


@cache
def _neighbours() -> dict[Cell, list[tuple[Primitive, Cell]]]:
    """Where each move leads from each cell, read off the dry environment's table `P`."""
    env = variant("dry").make()
    table: Any = env.unwrapped.P  # type: ignore[attr-defined]
    env.close()
    moves: dict[Cell, list[tuple[Primitive, Cell]]] = {}
    for row in range(5):
        for col in range(5):
            state = encode(row, col, 0, 0)
            moves[row, col] = []
            for move in MOVES:
                new_row, new_col, _, _ = decode(table[state][move.value][0][1])
                moves[row, col].append((move, (new_row, new_col)))
    return moves


@cache
def distances(target: Cell) -> dict[Cell, int]:
    """Moves needed from every cell to `target` (breadth-first, backwards from it)."""
    into: dict[Cell, list[Cell]] = {}
    for cell, moves in _neighbours().items():
        for _, reached in moves:
            into.setdefault(reached, []).append(cell)
    found = {target: 0}
    queue = deque([target])
    while queue:
        cell = queue.popleft()
        for before in into.get(cell, []):
            if before not in found:
                found[before] = found[cell] + 1
                queue.append(before)
    return found


def _drive(state: TaxiState, call: Invoke) -> Action:
    """Navigate's policy: the first move (in MOVES order) that brings the taxi closer."""
    row, col = state[0], state[1]
    far = distances(LANDMARKS[call.params["target"]])
    return min(_neighbours()[row, col], key=lambda option: far[option[1]])[0]


def _at(target: int) -> Exit:
    def at_landmark(state: TaxiState) -> bool:
        return (state[0], state[1]) == LANDMARKS[target]

    at_landmark.__name__ = f"at_{'RGYB'[target]}"
    return Exit(at_landmark)


def build_driver() -> Hierarchy:
    """Dietterich's taxi hierarchy with the hand-coded policies above."""
    navigate = Module(
        "Navigate",
        inputs=SENSORS,
        actions=MOVES,
        policy=_drive,
        doc="Drive to landmark `target` along a shortest way; ends there.",
    )
    go = [Invoke(navigate, _at(t), target=t) for t in range(len(LANDMARKS))]

    def fetch(state: TaxiState) -> Action:
        row, col, passenger, _ = state
        return PICKUP_ACTION if (row, col) == LANDMARKS[passenger] else go[passenger]

    def deliver(state: TaxiState) -> Action:
        row, col, _, dest = state
        return PUTDOWN_ACTION if (row, col) == LANDMARKS[dest] else go[dest]

    get = Module(
        "Get",
        inputs=SENSORS,
        actions=(*go, PICKUP_ACTION),
        policy=fetch,
        exits=(Exit(lambda s: s[2] == IN_TAXI),),
        doc="Drive to the passenger and pick it up; ends once it is in the taxi.",
    )
    put = Module(
        "Put",
        inputs=SENSORS,
        actions=(*go, PUTDOWN_ACTION),
        policy=deliver,
        exits=(Exit(lambda s: s[2] != IN_TAXI),),
        doc="Drive to the destination and put the passenger down; ends once it is out.",
    )
    fetching, delivering = Invoke(get), Invoke(put)
    root = Module(
        "Root",
        inputs=SENSORS,
        actions=(fetching, delivering),
        policy=lambda s: delivering if s[2] == IN_TAXI else fetching,
        doc="Get the passenger, then put it down at the destination.",
    )
    return Hierarchy(root, sensors=SENSORS)
