"""Gymnasium's own Taxi-v4, in the variants the experiments use.

Nothing is re-implemented: every variant is `gymnasium.make("Taxi-v4", ...)`. The Dietterich
rules variant edits the environment's own transition table `P` so that a delivering Putdown
nets +19 (−1 for the action, +20 for the delivery) and a Putdown anywhere but the destination
is illegal (−10, passenger stays in the taxi), as in Dietterich (2000).

``make(render_mode="rgb_array")`` draws the taxi with numpy (`TaxiPicture`), so a picture
needs neither pygame nor a window.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from taskhier.domains import grid_picture

#: Landmarks R, G, Y, B as (row, col), indexed as Gymnasium's passenger / destination index.
LANDMARKS: tuple[tuple[int, int], ...] = ((0, 0), (0, 4), (4, 0), (4, 3))
IN_TAXI = 4
SOUTH, NORTH, EAST, WEST, PICKUP, PUTDOWN = range(6)
ACTION_NAMES = ("south", "north", "east", "west", "pickup", "putdown")
#: Colours of the landmarks R, G, Y, B in pictures, and of the taxi.
LANDMARK_COLOURS: tuple[grid_picture.Colour, ...] = (
    (214, 72, 48),
    (60, 160, 80),
    (222, 180, 40),
    (60, 110, 200),
)
TAXI_COLOUR: grid_picture.Colour = (40, 40, 48)


@dataclass(frozen=True)
class TaxiVariant:
    """One configuration of Gymnasium's Taxi-v4."""

    name: str
    is_rainy: bool = False
    fickle_passenger: bool = False
    dietterich_rules: bool = False
    description: str = ""

    def make(self, **kwargs: Any) -> gym.Env[Any, Any]:
        """A fresh environment (with Gymnasium's 200-step TimeLimit); with
        ``render_mode="rgb_array"`` its pictures are drawn by `TaxiPicture`."""
        env: gym.Env[Any, Any] = gym.make(
            "Taxi-v4",
            is_rainy=self.is_rainy,
            fickle_passenger=self.fickle_passenger,
            **kwargs,
        )
        if self.dietterich_rules:
            apply_dietterich_rules(env.unwrapped)
        if kwargs.get("render_mode") == "rgb_array":
            env = TaxiPicture(env)
        return env


def walls(desc: Any) -> tuple[grid_picture.Segment, ...]:
    """The walls of a taxi map (the environment's `desc`, or its text lines) as segments on
    cell corners, x the column and y the row counted down from the top."""
    lines = ["".join(c.decode() if isinstance(c, bytes) else str(c) for c in row) for row in desc]
    rows, columns = len(lines) - 2, (len(lines[0]) - 1) // 2
    return grid_picture.walls_between(
        columns,
        rows,
        lambda x, y: lines[1 + y][2 * x + 2] != ":",
        lambda x, y: y == rows - 1,
    )


def picture(state: int, desc: Any) -> NDArray[np.uint8]:
    """An RGB picture [H, W, 3] of a taxi state: the landmarks in their colours, the
    destination framed larger, the passenger as a small square, the taxi dark."""
    row, col, passenger, dest = decode(state)
    columns = (len(desc[0]) - 1) // 2
    rows = len(desc) - 2

    def cell(landmark: int) -> tuple[int, int]:
        r, c = LANDMARKS[landmark]
        return c, r

    marks = [grid_picture.Mark(cell(dest), LANDMARK_COLOURS[dest], 0.95)]
    marks += [
        grid_picture.Mark(cell(i), tuple(int(v + (255 - v) * 0.6) for v in colour), 0.8)  # type: ignore[arg-type]
        for i, colour in enumerate(LANDMARK_COLOURS)
    ]
    marks.append(grid_picture.Mark((col, row), TAXI_COLOUR, 0.6))
    if passenger == IN_TAXI:
        marks.append(grid_picture.Mark((col, row), LANDMARK_COLOURS[dest], 0.25))
    else:
        marks.append(grid_picture.Mark(cell(passenger), LANDMARK_COLOURS[passenger], 0.3))
    return grid_picture.draw(columns, rows, walls(desc), marks, y_up=False, cell=48)


class TaxiPicture(gym.Wrapper[Any, Any, Any, Any], gym.utils.RecordConstructorArgs):
    """Taxi whose ``render()`` returns `picture` of the current state (rgb_array mode)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}  # noqa: RUF012

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)

    def render(self) -> NDArray[np.uint8]:
        taxi: Any = self.env.unwrapped
        return picture(int(taxi.s), taxi.desc)


VARIANTS: dict[str, TaxiVariant] = {
    v.name: v
    for v in (
        TaxiVariant("dry", description="Taxi-v4 as registered: deterministic moves"),
        TaxiVariant("rainy", is_rainy=True, description="moves succeed with 0.8, 0.1 each side"),
        TaxiVariant(
            "fickle", fickle_passenger=True, description="destination may change after pickup"
        ),
        TaxiVariant(
            "rainy-fickle",
            is_rainy=True,
            fickle_passenger=True,
            description="Dietterich's fickle taxi dynamics with Gymnasium's rewards",
        ),
        TaxiVariant(
            "dietterich",
            dietterich_rules=True,
            description="dry moves with Dietterich's rewards (+20 −1 on delivery, −10 illegal)",
        ),
        TaxiVariant(
            "dietterich-fickle",
            is_rainy=True,
            fickle_passenger=True,
            dietterich_rules=True,
            description="Dietterich's fickle taxi: rain, the fickle passenger and his rewards",
        ),
    )
}


def variant(name: str) -> TaxiVariant:
    """Look up a variant by name, with the known names in the error."""
    try:
        return VARIANTS[name]
    except KeyError:
        known = ", ".join(VARIANTS)
        raise ValueError(f"unknown taxi variant {name!r} (known: {known})") from None


def decode(state: int) -> tuple[int, int, int, int]:
    """(taxi row, taxi col, passenger index 0..4, destination index 0..3) of an observation."""
    dest = state % 4
    state //= 4
    passenger = state % 5
    state //= 5
    return state // 5, state % 5, passenger, dest


def encode(row: int, col: int, passenger: int, dest: int) -> int:
    """The observation number of (row, col, passenger, destination)."""
    return ((row * 5 + col) * 5 + passenger) * 4 + dest


def sensors(state: int) -> dict[str, int]:
    """The named sensor values a taxi hierarchy reads."""
    row, col, passenger, dest = decode(state)
    return {"row": row, "col": col, "passenger": passenger, "destination": dest}


def apply_dietterich_rules(taxi: Any) -> None:
    """Rewrite Putdown in the environment's table P to Dietterich's rules (in place)."""
    for state, actions in taxi.P.items():
        row, col, passenger, dest = decode(state)
        if passenger != IN_TAXI:
            continue
        if (row, col) == LANDMARKS[dest]:
            delivered = encode(row, col, dest, dest)
            actions[PUTDOWN] = [(1.0, delivered, 19, True)]
        else:
            actions[PUTDOWN] = [(1.0, state, -10, False)]


def start_states() -> list[int]:
    """The 300 start states of Taxi-v4: passenger at a landmark, destination elsewhere."""
    return [
        encode(row, col, p, d)
        for row in range(5)
        for col in range(5)
        for p in range(4)
        for d in range(4)
        if p != d
    ]
