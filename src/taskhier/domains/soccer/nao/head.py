"""Where a Nao's head looks: at a ball (yaw at it, pitched so that one camera centres it), in
a sweep to find the ball or the goal posts, or straight ahead."""

from __future__ import annotations

import math
from typing import Final

from taskhier.domains.soccer.nao.geometry import clip
from taskhier.domains.soccer.nao.joints import LIMITS

#: The head looking straight ahead, level.
HEAD_CENTRE: Final[dict[str, float]] = {"HeadYaw": 0.0, "HeadPitch": 0.0}

_YAW_LIMIT: Final = 1.9
_PITCH_LOW, _PITCH_HIGH = LIMITS["HeadPitch"]
_CAMERA_HEIGHT: Final = 0.48
_TOP_TILT: Final = math.radians(1.2)
_BOTTOM_TILT: Final = math.radians(40.0)


def head_targets(distance: float, bearing: float) -> dict[str, float]:
    """Head angles that look at a ball: yaw at it, pitch so that one camera centres it."""
    below = math.atan2(_CAMERA_HEIGHT, max(distance, 0.05))
    tilt = _TOP_TILT if below < math.radians(25.0) else _BOTTOM_TILT
    return {
        "HeadYaw": clip(bearing, -_YAW_LIMIT, _YAW_LIMIT),
        "HeadPitch": clip(below - tilt, _PITCH_LOW, _PITCH_HIGH),
    }


def scan_targets(time: float) -> dict[str, float]:
    """A head sweep: yaw ±1.6 rad every 3 s; pitch between down (the bottom camera sees
    0.05–0.4 m, the top one 0.4–2.4 m) and level (0.3 m to the horizon) every 6 s."""
    return {
        "HeadYaw": 1.6 * math.sin(2.0 * math.pi * time / 3.0),
        "HeadPitch": 0.25 + 0.25 * math.cos(2.0 * math.pi * time / 6.0),
    }
