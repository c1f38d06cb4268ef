"""The four-room house (paper Fig. 4) as a Gymnasium environment.

A 10 × 10 grid of cells (x, y), x to the right and y up, split into four 5 × 5 rooms. A wall
runs between x = 4 and x = 5 with doorways at y = 2 and y = 7, and between y = 4 and y = 5
with doorways at x = 2 and x = 7. The only way out of the house is moving up from (2, 9).

The robot has two effectors moved in the same step: `x` (−1 left, 0 none, +1 right) and `y`
(−1 down, 0 none, +1 up). The x move is applied first, then the y move; walls block each.
The Gymnasium action is MultiDiscrete([3, 3]) holding delta + 1 for x and y.
Render modes: "ansi" (text) and "rgb_array" (a picture of the house and the robot).
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from taskhier.domains import grid_picture

SIZE = 10
ROOM = 5
VERTICAL_DOORS = frozenset({2, 7})
HORIZONTAL_DOORS = frozenset({2, 7})
EXIT_CELL = (2, 9)
#: The reward of every step, the last (leaving) one included.
STEP_REWARD = -1.0
#: The robot's colour in pictures.
ROBOT_COLOUR = (214, 72, 48)

Cell = tuple[int, int]


def blocked_x(x: int, y: int, dx: int) -> bool:
    """Whether a wall (or the outer wall) stops a move of dx from (x, y)."""
    nx = x + dx
    if dx == 0:
        return False
    if not 0 <= nx < SIZE:
        return True
    crosses = {x, nx} == {ROOM - 1, ROOM}
    return crosses and y not in VERTICAL_DOORS


def blocked_y(x: int, y: int, dy: int) -> bool:
    """Whether a wall stops a move of dy from (x, y); up from the exit cell leaves the house."""
    ny = y + dy
    if dy == 0:
        return False
    if ny == SIZE and (x, y) == EXIT_CELL:
        return False
    if not 0 <= ny < SIZE:
        return True
    crosses = {y, ny} == {ROOM - 1, ROOM}
    return crosses and x not in HORIZONTAL_DOORS


def walls() -> tuple[grid_picture.Segment, ...]:
    """The house's walls as segments on cell corners (the exit is a gap above (2, 9))."""
    return grid_picture.walls_between(
        SIZE, SIZE, lambda x, y: blocked_x(x, y, +1), lambda x, y: blocked_y(x, y, +1)
    )


def room_of(x: int, y: int) -> int:
    """Room number 0..3: 2 × (y block) + (x block); 2 is the upper-left room."""
    return 2 * (y // ROOM) + (x // ROOM)


class FourRoomEnv(gym.Env[np.ndarray, np.ndarray]):
    """Leave the house as fast as possible: −1 per step, terminated on leaving.

    `perturb` is the probability per step of teleporting the robot to a uniformly random
    cell after its move (the paper's catastrophic, unmodelled transitions). `max_steps`
    truncates an episode. Reset options: ``{"start": (x, y)}``.
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        perturb: float = 0.0,
        max_steps: int = 200,
        render_mode: str | None = None,
    ) -> None:
        if not 0.0 <= perturb <= 1.0:
            raise ValueError(f"perturb must be a probability in [0, 1], got {perturb}")
        if max_steps < 1:
            raise ValueError(f"max_steps must be at least 1, got {max_steps}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None, 'ansi' or 'rgb_array', got {render_mode!r}"
            )
        self.perturb = perturb
        self.max_steps = max_steps
        self.render_mode = render_mode
        self.observation_space = spaces.MultiDiscrete([SIZE, SIZE])
        self.action_space = spaces.MultiDiscrete([3, 3])
        self.position: Cell = (0, 0)
        self.steps = 0
        self.teleports = 0
        self.escaped = False

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        start = (options or {}).get("start")
        if start is None:
            start = tuple(int(v) for v in self.np_random.integers(0, SIZE, size=2))
        x, y = (int(v) for v in start)
        if not (0 <= x < SIZE and 0 <= y < SIZE):
            raise ValueError(f"start cell must lie in the 10 × 10 house, got {start!r}")
        self.position = (x, y)
        self.steps = 0
        self.teleports = 0
        self.escaped = False
        return self._observation(), self._info()

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        if self.escaped:
            raise RuntimeError("the robot has left the house; call reset()")
        ax, ay = (int(v) for v in action)
        if not (0 <= ax < 3 and 0 <= ay < 3):
            raise ValueError(f"action entries must be 0, 1 or 2 (delta + 1), got {action!r}")
        x, y = self.position
        dx, dy = ax - 1, ay - 1
        if not blocked_x(x, y, dx):
            x += dx
        if not blocked_y(x, y, dy):
            y += dy
        self.steps += 1
        if y == SIZE:
            self.escaped = True
            self.position = (x, y)
            return self._observation(), STEP_REWARD, True, False, self._info()
        self.position = (x, y)
        if self.perturb and self.np_random.random() < self.perturb:
            self.teleport(tuple(int(v) for v in self.np_random.integers(0, SIZE, size=2)))
        truncated = self.steps >= self.max_steps
        return self._observation(), STEP_REWARD, False, truncated, self._info()

    def teleport(self, cell: tuple[int, ...]) -> None:
        """Move the robot to a cell at once (a perturbation outside the transition model)."""
        x, y = cell
        if not (0 <= x < SIZE and 0 <= y < SIZE):
            raise ValueError(f"teleport target must lie in the house, got {cell!r}")
        self.position = (x, y)
        self.teleports += 1

    def sensors(self) -> dict[str, int]:
        """The GPS-like sensor values the hierarchy reads."""
        return {"x": self.position[0], "y": self.position[1]}

    @staticmethod
    def encode(command: dict[str, int]) -> np.ndarray:
        """A joint command keyed by effector (`x`, `y` in −1..1) as a Gymnasium action."""
        return np.array([command.get("x", 0) + 1, command.get("y", 0) + 1], dtype=np.int64)

    def render(self) -> str | NDArray[np.uint8] | None:
        """The house as text ("ansi") or as an RGB picture [H, W, 3] ("rgb_array"), with
        the robot drawn above the exit once it has left."""
        if self.render_mode == "rgb_array":
            robot = grid_picture.Mark(self.position, ROBOT_COLOUR)
            return grid_picture.draw(SIZE, SIZE, walls(), [robot], y_up=True)
        if self.render_mode != "ansi":
            return None
        rows = []
        for y in range(SIZE - 1, -1, -1):
            cells = []
            for x in range(SIZE):
                cells.append("R" if (x, y) == self.position else ".")
                if x == ROOM - 1:
                    cells.append(" " if y in VERTICAL_DOORS else "|")
            rows.append("".join(cells))
            if y == ROOM:
                wall = [" " if x in HORIZONTAL_DOORS else "-" for x in range(SIZE)]
                wall.insert(ROOM, "+")
                rows.append("".join(wall))
        return "\n".join(rows)

    def _observation(self) -> np.ndarray:
        x, y = self.position
        return np.array((x, min(y, SIZE - 1)), dtype=np.int64)

    def _info(self) -> dict[str, Any]:
        return {
            "position": self.position,
            "room": room_of(*self.position) if not self.escaped else None,
            "escaped": self.escaped,
            "teleports": self.teleports,
        }
