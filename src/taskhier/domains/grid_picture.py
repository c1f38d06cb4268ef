"""Pictures of grid worlds as RGB arrays (for Gymnasium's ``render_mode="rgb_array"``).

Drawn with numpy alone, so rendering needs no pygame or window: cells on a light ground,
walls as dark lines on the cells' edges, coloured marks on cells. Walls are segments on cell
corners, ``(x0, y0, x1, y1)`` with cell ``(x, y)`` spanning ``[x, x + 1] × [y, y + 1]``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Cell = tuple[int, int]
Segment = tuple[int, int, int, int]
Colour = tuple[int, int, int]

GROUND: Colour = (250, 250, 246)
LINES: Colour = (220, 220, 212)
WALL: Colour = (40, 40, 48)


@dataclass(frozen=True)
class Mark:
    """A coloured square on a cell; `size` is its side as a fraction of the cell."""

    cell: Cell
    colour: Colour
    size: float = 0.6


def walls_between(
    width: int,
    height: int,
    blocked_next_x: Callable[[int, int], bool],
    blocked_next_y: Callable[[int, int], bool],
) -> tuple[Segment, ...]:
    """Every wall segment of a grid, read off two predicates: whether a move from (x, y)
    to x + 1 is blocked (also at the far edge) and whether one to y + 1 is; the x = 0 and
    y = 0 edges are closed."""
    segments: list[Segment] = []
    for y in range(height):
        segments.append((0, y, 0, y + 1))
        for x in range(width):
            if blocked_next_x(x, y):
                segments.append((x + 1, y, x + 1, y + 1))
    for x in range(width):
        segments.append((x, 0, x + 1, 0))
        for y in range(height):
            if blocked_next_y(x, y):
                segments.append((x, y + 1, x + 1, y + 1))
    return tuple(segments)


def draw(
    width: int,
    height: int,
    walls: Iterable[Segment],
    marks: Sequence[Mark],
    *,
    y_up: bool,
    cell: int = 32,
    margin: int | None = None,
) -> NDArray[np.uint8]:
    """An RGB picture [H, W, 3] of the grid, its walls and marks (later marks on top);
    with `y_up` row 0 is at the bottom. The margin (default one cell) leaves room for a
    mark just outside the grid, such as a robot that has left the house."""
    pad = cell if margin is None else margin
    image = np.empty((height * cell + 2 * pad, width * cell + 2 * pad, 3), dtype=np.uint8)
    image[:] = GROUND

    def py(y: float) -> int:
        return round(pad + ((height - y) if y_up else y) * cell)

    def px(x: float) -> int:
        return round(pad + x * cell)

    for x in range(width + 1):
        image[py(height if y_up else 0) : py(0 if y_up else height) + 1, px(x)] = LINES
    for y in range(height + 1):
        image[py(y), px(0) : px(width) + 1] = LINES
    for mark in marks:
        x, y = mark.cell
        inset = (1.0 - mark.size) / 2
        rows = sorted((py(y + inset), py(y + 1 - inset)))
        columns = (px(x + inset), px(x + 1 - inset))
        image[max(rows[0], 0) : max(rows[1], 0), max(columns[0], 0) : max(columns[1], 0)] = (
            mark.colour
        )
    thick = max(1, cell // 10)
    for x0, y0, x1, y1 in walls:
        top, bottom = sorted((py(y0), py(y1)))
        left, right = sorted((px(x0), px(x1)))
        half = thick // 2
        image[top - half : bottom + thick - half, left - half : right + thick - half] = WALL
    return image
