"""Falls from the IMU: a standing Nao's torso pitch reads about 0, a fallen one's about ±π/2."""

from __future__ import annotations

from typing import Final, Literal

#: Which way a fallen Nao lies: on its front or on its back.
FallSide = Literal["front", "back"]

#: |IMU pitch| (rad) beyond which the robot counts as fallen.
FALL_PITCH: Final = 0.7


class FallDetector:
    """Fallen front or back from the IMU pitch (positive leaning forwards)."""

    __slots__ = ("threshold",)

    def __init__(self, threshold: float = FALL_PITCH) -> None:
        self.threshold = float(threshold)

    def __call__(self, imu: tuple[float, float, float, float, float]) -> FallSide | None:
        pitch = imu[1]
        if pitch > self.threshold:
            return "front"
        if pitch < -self.threshold:
            return "back"
        return None
