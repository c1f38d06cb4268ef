"""Taxi-v4's pictures: `make(render_mode="rgb_array")` draws with numpy, no pygame."""

import numpy as np
from gymnasium.utils.env_checker import check_env

from taskhier.domains.taxi.env import (
    LANDMARK_COLOURS,
    TAXI_COLOUR,
    TaxiPicture,
    encode,
    picture,
    variant,
    walls,
)

CELL = 48


def centre(image: np.ndarray, col: int, row: int) -> tuple[int, ...]:
    return tuple(
        int(v) for v in image[CELL + row * CELL + CELL // 2, CELL + col * CELL + CELL // 2]
    )


def test_rgb_array_draws_the_taxi_passenger_and_destination() -> None:
    env = variant("dry").make(render_mode="rgb_array")
    assert isinstance(env, TaxiPicture)
    env.reset(seed=0)
    env.unwrapped.s = encode(2, 3, 1, 2)  # type: ignore[attr-defined]
    image = env.render()
    assert image.shape == (7 * CELL, 7 * CELL, 3) and image.dtype == np.uint8
    assert centre(image, 3, 2) == TAXI_COLOUR
    assert centre(image, 4, 0) == LANDMARK_COLOURS[1], "the passenger waits at G"
    corner = image[CELL + 4 * CELL + 2, CELL + 0 * CELL + CELL // 2]
    assert tuple(int(v) for v in corner) == LANDMARK_COLOURS[2], "Y framed as destination"
    env.unwrapped.s = encode(2, 3, 4, 2)  # type: ignore[attr-defined]
    riding = env.render()
    assert centre(riding, 3, 2) == LANDMARK_COLOURS[2], "the passenger rides in the taxi"
    env.close()


def test_walls_are_read_off_the_map() -> None:
    env = variant("dry").make()
    desc = env.unwrapped.desc  # type: ignore[attr-defined]
    found = set(walls(desc))
    assert (2, 0, 2, 1) in found and (2, 1, 2, 2) in found, "R | G: between col 1 and 2"
    assert (1, 3, 1, 4) in found and (3, 4, 3, 5) in found
    assert (2, 2, 2, 3) not in found, "the middle row is open"
    assert len([w for w in found if w[0] == w[2] == 0]) == 5, "the left edge is closed"
    waiting = picture(encode(0, 0, 0, 1), desc)
    assert centre(waiting, 0, 0) == LANDMARK_COLOURS[0], "the passenger shows above the taxi"
    assert centre(picture(encode(0, 0, 1, 2), desc), 0, 0) == TAXI_COLOUR
    env.close()


def test_it_passes_gymnasiums_checker_with_rgb_array() -> None:
    env = variant("rainy").make(render_mode="rgb_array")
    check_env(env)
    env.close()
