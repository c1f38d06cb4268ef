"""The four-room Gymnasium environment: walls, doorways, the exit and perturbations."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from taskhier.domains.fourroom.env import FourRoomEnv, blocked_x, blocked_y, room_of


def step_to(env: FourRoomEnv, dx: int, dy: int) -> tuple[int, int]:
    env.step(env.encode({"x": dx, "y": dy}))
    return env.position


def test_it_passes_gymnasiums_checker() -> None:
    check_env(FourRoomEnv(), skip_render_check=True)


def test_walls_block_and_doorways_let_through() -> None:
    assert blocked_x(4, 0, +1) and not blocked_x(4, 2, +1) and not blocked_x(4, 7, +1)
    assert blocked_y(0, 4, +1) and not blocked_y(2, 4, +1) and not blocked_y(7, 4, +1)
    assert blocked_x(0, 0, -1) and blocked_y(0, 0, -1)
    assert blocked_y(3, 9, +1) and not blocked_y(2, 9, +1)


def test_both_effectors_move_in_one_step_x_first() -> None:
    env = FourRoomEnv()
    env.reset(options={"start": (3, 3)})
    assert step_to(env, +1, +1) == (4, 4)
    assert step_to(env, +1, 0) == (4, 4), "the wall between the lower rooms"
    env.reset(options={"start": (4, 1)})
    assert step_to(env, +1, +1) == (4, 2), "x blocked at y=1, y still moves"
    env.reset(options={"start": (1, 4)})
    assert step_to(env, +1, +1) == (2, 5), "x moves onto the doorway column, then y passes"


def test_leaving_by_the_exit_terminates_the_episode() -> None:
    env = FourRoomEnv()
    env.reset(options={"start": (2, 9)})
    obs, reward, terminated, truncated, info = env.step(env.encode({"y": 1}))
    assert terminated and not truncated and info["escaped"] and reward == -1.0
    assert list(obs) == [2, 9]
    with pytest.raises(RuntimeError, match="reset"):
        env.step(env.encode({}))


def test_episodes_are_truncated_at_the_step_limit() -> None:
    env = FourRoomEnv(max_steps=3)
    env.reset(options={"start": (0, 0)})
    flags = [env.step(np.array([1, 1]))[3] for _ in range(3)]
    assert flags == [False, False, True]


def test_perturbation_teleports_with_the_given_probability() -> None:
    env = FourRoomEnv(perturb=1.0)
    env.reset(seed=1, options={"start": (0, 0)})
    for _ in range(20):
        env.step(np.array([1, 1]))
    assert env.teleports == 20
    calm = FourRoomEnv(perturb=0.0)
    calm.reset(seed=1, options={"start": (0, 0)})
    for _ in range(20):
        calm.step(np.array([1, 1]))
    assert calm.teleports == 0


def test_rooms_and_bad_arguments() -> None:
    assert [room_of(0, 0), room_of(9, 0), room_of(0, 9), room_of(9, 9)] == [0, 1, 2, 3]
    with pytest.raises(ValueError, match="probability"):
        FourRoomEnv(perturb=2.0)
    env = FourRoomEnv()
    with pytest.raises(ValueError, match="10 × 10"):
        env.reset(options={"start": (10, 0)})
    env.reset(options={"start": (0, 0)})
    with pytest.raises(ValueError, match="delta \\+ 1"):
        env.step(np.array([3, 0]))


def test_ansi_rendering_shows_robot_walls_and_doors() -> None:
    env = FourRoomEnv(render_mode="ansi")
    env.reset(options={"start": (0, 9)})
    text = env.render()
    assert text is not None
    rows = text.splitlines()
    assert rows[0].startswith("R")
    assert len(rows) == 11 and "+" in rows[5]


def test_it_is_registered_with_gymnasium() -> None:
    import gymnasium

    from taskhier.domains.fourroom import ENV_ID

    env = gymnasium.make(ENV_ID, perturb=0.1, max_steps=50)
    obs, info = env.reset(seed=4, options={"start": (3, 3)})
    assert list(obs) == [3, 3] and info["room"] == 0
    env.close()


def _robot_cells(image: np.ndarray, cell: int = 32) -> list[tuple[int, int]]:
    """The cells (x, y up, with a one-cell margin) whose centre pixel is the robot's colour."""
    from taskhier.domains.fourroom.env import ROBOT_COLOUR, SIZE

    found = []
    for row in range(image.shape[0] // cell):
        for column in range(image.shape[1] // cell):
            pixel = image[row * cell + cell // 2, column * cell + cell // 2]
            if tuple(int(v) for v in pixel) == ROBOT_COLOUR:
                found.append((column - 1, SIZE - row))
    return found


def test_rgb_array_draws_the_robot_in_its_cell_and_above_the_exit_once_out() -> None:
    env = FourRoomEnv(render_mode="rgb_array")
    env.reset(options={"start": (7, 3)})
    image = env.render()
    assert isinstance(image, np.ndarray) and image.dtype == np.uint8
    assert image.shape == (12 * 32, 12 * 32, 3)
    assert _robot_cells(image) == [(7, 3)]
    env.reset(options={"start": (2, 9)})
    env.step(env.encode({"y": 1}))
    out = env.render()
    assert isinstance(out, np.ndarray) and _robot_cells(out) == [(2, 10)]


def test_rgb_array_walls_leave_the_doorways_open() -> None:
    from taskhier.domains.grid_picture import WALL

    env = FourRoomEnv(render_mode="rgb_array")
    env.reset(options={"start": (0, 0)})
    image = env.render()
    assert isinstance(image, np.ndarray)
    wall_x = 32 + 5 * 32  # the inner vertical wall, at x = 5 between the rooms
    door_row = 32 + (10 - 2) * 32 - 16  # the middle of cell row y = 2 (a doorway)
    wall_row = 32 + (10 - 1) * 32 - 16  # the middle of cell row y = 1 (a wall)
    assert tuple(image[wall_row, wall_x]) == WALL
    assert tuple(image[door_row, wall_x]) != WALL


def test_rgb_array_passes_gymnasiums_render_checks() -> None:
    import gymnasium

    from taskhier.domains.fourroom import ENV_ID

    assert FourRoomEnv.metadata["render_modes"] == ["ansi", "rgb_array"]
    assert FourRoomEnv.metadata["render_fps"] > 0
    env = gymnasium.make(ENV_ID, render_mode="rgb_array")
    check_env(env.unwrapped)
    env.close()
    with pytest.raises(ValueError, match="'rgb_array'"):
        FourRoomEnv(render_mode="human")
