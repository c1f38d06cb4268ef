"""A precomputed grid of the distance from any field point to the nearest painted line.

Scoring a line point then costs one table look-up per particle instead of a search over the
lines, the way rUNSWift's 2010 field-line localisation scored its candidate poses. Grids are
cached by their inputs, so every robot that uses the same field shares one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
import numpy.typing as npt

__all__ = ["DistanceMap", "line_distance_map"]

FloatArray = npt.NDArray[np.float64]


class DistanceMap:
    """Distance (m) to the nearest of some segments and circles, sampled on a square grid.

    The grid covers ``bounds`` widened by ``margin`` on every side, with cells ``resolution``
    m wide; a look-up returns the value of the cell a point falls in. Points beyond the grid
    read its nearest edge cell (for lines within ``bounds``, at least ``margin`` away).
    """

    def __init__(
        self,
        segments: Sequence[tuple[float, float, float, float]],
        circles: Sequence[tuple[float, float, float]],
        bounds: tuple[float, float, float, float],
        resolution: float,
        margin: float,
    ) -> None:
        """Compute the grid (tens of milliseconds for a 6 × 4 m field at 2 cm)."""
        if not (segments or circles):
            raise ValueError("a distance map needs at least one segment or circle")
        if resolution <= 0.0:
            raise ValueError(f"resolution must be positive, got {resolution!r}")
        x_min, x_max, y_min, y_max = bounds
        self.x0 = x_min - margin
        self.y0 = y_min - margin
        self.resolution = float(resolution)
        self.width = math.ceil((x_max - x_min + 2.0 * margin) / resolution) + 1
        self.height = math.ceil((y_max - y_min + 2.0 * margin) / resolution) + 1
        xs = self.x0 + resolution * np.arange(self.width)
        ys = self.y0 + resolution * np.arange(self.height)
        gx, gy = np.meshgrid(xs, ys)
        best = np.full(gx.shape, np.inf)
        for x0, y0, x1, y1 in segments:
            dx, dy = x1 - x0, y1 - y0
            length2 = dx * dx + dy * dy
            t = np.zeros_like(gx) if length2 == 0.0 else ((gx - x0) * dx + (gy - y0) * dy) / length2
            t = np.clip(t, 0.0, 1.0)
            np.minimum(best, np.hypot(gx - (x0 + t * dx), gy - (y0 + t * dy)), out=best)
        for cx, cy, radius in circles:
            np.minimum(best, np.abs(np.hypot(gx - cx, gy - cy) - radius), out=best)
        self._grid: FloatArray = best.ravel()
        self._origin: FloatArray = np.array([self.x0, self.y0])
        self._last: FloatArray = np.array([self.width - 1.0, self.height - 1.0])

    def __call__(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """Distance to the nearest line at each point ``(x[i], y[i])`` (any array shape)."""
        return self.at(np.stack((x, y)))

    def at(self, points: FloatArray) -> FloatArray:
        """Distance to the nearest line at each point of ``points``, whose first axis holds x
        and y (any shape after it): both coordinates in one pass of numpy calls."""
        shape = (2,) + (1,) * (points.ndim - 1)
        cells = points - self._origin.reshape(shape)
        cells *= 1.0 / self.resolution
        cells += 0.5
        np.maximum(cells, 0.0, out=cells)
        np.minimum(cells, self._last.reshape(shape), out=cells)
        index = cells.astype(np.intp)
        flat = index[1]
        flat *= self.width
        flat += index[0]
        found: FloatArray = self._grid[flat]
        return found


@lru_cache(maxsize=8)
def line_distance_map(
    segments: tuple[tuple[float, float, float, float], ...],
    circles: tuple[tuple[float, float, float], ...],
    bounds: tuple[float, float, float, float],
    resolution: float,
    margin: float,
) -> DistanceMap:
    """The :class:`DistanceMap` of these lines, built on first use and then shared."""
    return DistanceMap(segments, circles, bounds, resolution, margin)
