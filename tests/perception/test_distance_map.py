"""The line-distance grid: agrees with the exact distance to the nearest line or the circle,
and is built once per field."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.perception import DistanceMap, field_map


def exact(x: float, y: float) -> float:
    """Distance to the nearest of the field's lines, by brute force."""
    best = abs(math.hypot(x, y) - DEFAULT_FIELD.centre_circle_radius)
    for x0, y0, x1, y1 in DEFAULT_FIELD.line_segments():
        dx, dy = x1 - x0, y1 - y0
        t = min(1.0, max(0.0, ((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)))
        best = min(best, math.hypot(x - x0 - t * dx, y - y0 - t * dy))
    return best


def test_the_grid_agrees_with_the_exact_distance() -> None:
    grid = field_map(DEFAULT_FIELD).distance_map
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-3.5, 3.5, 500), rng.uniform(-2.5, 2.5, 500)
    truth = np.array([exact(a, b) for a, b in zip(x, y, strict=True)])
    # A look-up reads the cell centre: at most half a diagonal (1.4 cm at 2 cm) away.
    assert np.max(np.abs(grid(x, y) - truth)) <= grid.resolution / math.sqrt(2) + 1e-9
    assert grid(np.array([0.0, 3.0, 0.3]), np.array([0.0, 0.0, 0.0])) == pytest.approx(
        [0.0, 0.0, 0.3], abs=0.011
    )
    assert grid(np.array([20.0]), np.array([20.0]))[0] >= 1.0, "far off the grid: far from lines"


def test_points_stacked_in_any_shape_read_the_grid_one_by_one() -> None:
    grid = field_map(DEFAULT_FIELD).distance_map
    rng = np.random.default_rng(1)
    points = np.stack((rng.uniform(-5.0, 5.0, (3, 7)), rng.uniform(-4.0, 4.0, (3, 7))))
    found = grid.at(points)
    assert found.shape == (3, 7)
    for i, j in np.ndindex(3, 7):
        x, y = points[:, i, j]
        assert found[i, j] == grid(np.array([x]), np.array([y]))[0]
        assert abs(found[i, j] - exact(x, y)) <= grid.resolution / math.sqrt(2) + 1e-9 or (
            abs(x) > 3.5 or abs(y) > 2.5
        )


def test_one_grid_serves_every_map_of_the_same_field() -> None:
    assert field_map(DEFAULT_FIELD).distance_map is field_map(DEFAULT_FIELD).distance_map


def test_a_grid_needs_something_to_measure_from() -> None:
    with pytest.raises(ValueError, match="segment or circle"):
        DistanceMap((), (), (-1.0, 1.0, -1.0, 1.0), 0.02, 0.5)
    with pytest.raises(ValueError, match="resolution"):
        DistanceMap(((0.0, 0.0, 1.0, 0.0),), (), (-1.0, 1.0, -1.0, 1.0), 0.0, 0.5)
