"""The 2010 fast walk's command limits: how far a step may go forward, sideways and round.

From ``FastWalkGenerator.cpp`` of the rUNSWift 2010 release (see docs/soccer.md, "Motions and
their sources"): ``forward`` at most :data:`MAX_FORWARD` (60 mm), ``left`` :data:`MAX_LEFT`
(30 mm), ``turn`` :data:`MAX_TURN` (0.35 rad), all per 0.38 s as in the source. ``power`` ≥
:data:`POWER_MODE` (0.5) is the source's power mode (its 50–100): ``forward`` may then reach
``power`` × :data:`POWER_FORWARD` (50–100 mm), a command asking for more than its limits in
total (``turn`` not counted) has each component scaled by its own share of the total, and a
sharp turn at speed first slows the walk down (:data:`POWER_SAFE_TURN`). The source scales
normal-mode commands too, beyond :data:`MAX_TOTAL` (turn counted); that is opt-in here
(``combined``), as the teams' behaviours are tuned to the plain clamp.
"""

from __future__ import annotations

import math
from typing import Final

#: Per-step command limits (m, m, rad), the 2010 fast walk's: 60 mm, 30 mm, 0.35 rad per 0.38 s.
MAX_FORWARD: Final = 0.06
MAX_LEFT: Final = 0.03
MAX_TURN: Final = 0.35
#: A command whose components add up to more than this many of their limits is scaled back.
MAX_TOTAL: Final = 1.3
#: From this ``power`` on the walk is in power mode: forward up to ``power`` × POWER_FORWARD.
POWER_MODE: Final = 0.5
POWER_FORWARD: Final = 0.10
#: In power mode a turn sharper than this (rad per step) at speed first slows the walk.
POWER_SAFE_TURN: Final = 0.1


def forward_limit(power: float = 0.0) -> float:
    """The most ``forward`` (m per step) the walk makes at ``power``: :data:`MAX_FORWARD`, or
    ``power`` × :data:`POWER_FORWARD` in power mode (so 0.05 m at 0.5, 0.10 m at 1)."""
    return power * POWER_FORWARD if power >= POWER_MODE else MAX_FORWARD


def _power_safe_forward(power: float, turn: float) -> float:
    """The forward (m per step) power mode allows while turning by ``turn``: the source's
    power/3 · (3.8 − 8·|turn|) mm, with power in its 50–100 scale."""
    return power * POWER_FORWARD / 3.0 * (3.8 - 8.0 * abs(turn))


def limit_command(
    forward: float,
    left: float,
    turn: float,
    power: float = 0.0,
    *,
    current: tuple[float, float, float] = (0.0, 0.0, 0.0),
    combined: bool = False,
) -> tuple[float, float, float]:
    """The ``(forward, left, turn)`` per step the walk makes for a command at ``power`` (0–1).

    Each component is clamped to its limit (:func:`forward_limit`, :data:`MAX_LEFT`,
    :data:`MAX_TURN`). In power mode, if the shares of ``forward`` and ``left`` in their limits
    add up to more than 1, each is multiplied by its own share over the total, as the 2010 fast
    walk does; with ``combined`` the same holds outside power mode for all three shares beyond
    :data:`MAX_TOTAL`, as the source does there too. In power mode a turn sharper than
    :data:`POWER_SAFE_TURN` is granted first: when the walk's ``current`` forward is faster
    than is safe for the turn asked, ``forward`` is cut to that safe speed, and while it is
    faster than is safe for the current turn, the turn is held at :data:`POWER_SAFE_TURN`.
    """
    if not 0.0 <= power <= 1.0:
        raise ValueError(f"walk power must be in [0, 1], got {power!r}")
    powered = power >= POWER_MODE
    lim_f = power * POWER_FORWARD if powered else MAX_FORWARD
    if powered and abs(turn) > POWER_SAFE_TURN:
        moving = abs(current[0])
        safe = _power_safe_forward(power, turn)
        if moving > safe:
            forward = math.copysign(min(abs(forward), safe), forward)
            if moving > _power_safe_forward(power, current[2]):
                turn = math.copysign(POWER_SAFE_TURN, turn)
    # The clamps written out: max(lo, min(hi, v)) to the bit, -0.0 and NaN included
    # (min keeps its first argument unless the second is smaller), without two calls each.
    forward = forward if forward < lim_f else lim_f
    forward = forward if forward > -lim_f else -lim_f
    left = left if left < MAX_LEFT else MAX_LEFT
    left = left if left > -MAX_LEFT else -MAX_LEFT
    turn = turn if turn < MAX_TURN else MAX_TURN
    turn = turn if turn > -MAX_TURN else -MAX_TURN
    if powered:
        sf = abs(forward) / lim_f
        sl = abs(left) / MAX_LEFT
        total = sf + sl
        if total > 1.0:
            forward *= sf / total
            left *= sl / total
    elif combined:
        sf = abs(forward) / lim_f
        sl = abs(left) / MAX_LEFT
        st = abs(turn) / MAX_TURN
        total = sf + sl + st
        if total > MAX_TOTAL:
            forward *= sf / total
            left *= sl / total
            turn *= st / total
    return forward, left, turn
