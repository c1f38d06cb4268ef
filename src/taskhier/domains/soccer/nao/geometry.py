"""Two small helpers every controller's geometry uses: clamping a value and wrapping an angle."""

from __future__ import annotations

import math


def clip(value: float, lo: float, hi: float) -> float:
    """``value`` limited to ``[lo, hi]``."""
    return lo if value < lo else hi if value > hi else value


def wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [−π, π]."""
    return math.remainder(angle, 2.0 * math.pi)
