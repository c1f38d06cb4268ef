"""The 2010 fast walk's command limits: the clamp, power mode and the combined limit."""

from __future__ import annotations

import pytest

from taskhier.domains.soccer.nao.walk_limits import (
    MAX_FORWARD,
    MAX_LEFT,
    MAX_TURN,
    POWER_SAFE_TURN,
    forward_limit,
    limit_command,
)


def test_the_limits_are_the_2010_fast_walks() -> None:
    assert (MAX_FORWARD, MAX_LEFT, MAX_TURN) == (0.06, 0.03, 0.35)
    assert limit_command(0.2, -0.2, 0.9) == (0.06, -0.03, 0.35)
    # Power mode from 0.5: the forward limit is power x 100 mm (below 60 mm at 0.5, as there).
    assert [forward_limit(p) for p in (0.0, 0.49, 0.5, 0.8, 1.0)] == pytest.approx(
        [0.06, 0.06, 0.05, 0.08, 0.10]
    )
    assert limit_command(0.2, 0.0, 0.0, 1.0) == pytest.approx((0.10, 0.0, 0.0))
    with pytest.raises(ValueError, match="walk power"):
        limit_command(0.05, 0.0, 0.0, 1.5)


def test_combined_commands_are_scaled_by_their_shares() -> None:
    # Power mode: forward and left shares add up to 2, each is scaled by its share over 2.
    assert limit_command(0.10, 0.03, 0.0, 1.0) == pytest.approx((0.05, 0.015, 0.0))
    assert limit_command(0.05, 0.0, 0.1, 1.0) == pytest.approx((0.05, 0.0, 0.1))  # turn free
    # Normal mode scales beyond 1.3 (turn counted) only when asked to.
    assert limit_command(0.06, 0.0, 0.35) == (0.06, 0.0, 0.35)
    assert limit_command(0.06, 0.0, 0.35, combined=True) == pytest.approx((0.03, 0.0, 0.175))
    assert limit_command(0.06, 0.0, 0.1, combined=True) == pytest.approx((0.06, 0.0, 0.1))


def test_power_mode_slows_down_before_a_sharp_turn() -> None:
    # At full stride a 0.3 rad turn is only safe at 100/3 * (3.8 - 2.4) mm = 46.7 mm.
    f, _, t = limit_command(0.10, 0.0, 0.3, 1.0, current=(0.10, 0.0, 0.0))
    assert (f, t) == pytest.approx((0.1 / 3 * 1.4, 0.3))
    # ...and while it is faster than is safe for the turn it makes, the turn is held back.
    f, _, t = limit_command(0.10, 0.0, 0.3, 1.0, current=(0.10, 0.0, 0.2))
    assert t == POWER_SAFE_TURN
    assert limit_command(0.10, 0.0, 0.3, 1.0, current=(0.04, 0.0, 0.3)) == pytest.approx(
        (0.10, 0.0, 0.3)
    )


def test_the_clamps_are_max_of_min_to_the_bit() -> None:
    import math
    import random

    def reference(f: float, le: float, t: float, power: float) -> tuple[float, float, float]:
        lim = forward_limit(power)
        return (
            max(-lim, min(lim, f)),
            max(-MAX_LEFT, min(MAX_LEFT, le)),
            max(-MAX_TURN, min(MAX_TURN, t)),
        )

    rng = random.Random(12)
    odd = [0.0, -0.0, math.nan, math.inf, -math.inf, MAX_LEFT, -MAX_TURN]
    for _ in range(3000):
        f, le, t = (
            rng.choice(odd) if rng.random() < 0.2 else rng.uniform(-0.5, 0.5) for _ in "flt"
        )
        got = limit_command(f, le, t, 0.3)
        for a, b in zip(got, reference(f, le, t, 0.3), strict=True):
            assert repr(a) == repr(b) and math.copysign(1.0, a) == math.copysign(1.0, b)
