"""What a robot last heard from each teammate, and how old it is.

:class:`TeammateBoard` is pure (no sockets, no clock): feed it the bytes that arrived with
the time they arrived. Per teammate it keeps the newest message and when it came; the
message is *stale* once nothing newer has arrived for ``stale_after`` seconds, and a stale or
missing teammate counts as not knowing where the ball is.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Iterable
from typing import Final

from taskhier.domains.soccer.comms.message import MessageError, TeamMessage, decode

_LOG = logging.getLogger(__name__)
#: Default seconds after which a teammate's last message is stale: five periods of the
#: default 5 Hz rate limit, so that only a run of losses (or a silent robot) makes it stale.
STALE_AFTER: Final = 1.0


class TeammateBoard:
    """The last message from each teammate of robot ``player`` of team ``team``.

    A datagram is rejected, counted in ``rejected`` under its reason, when it does not decode
    (the :class:`MessageError` reasons), comes from another team (``"team"``) or from this
    robot (``"self"``), or is not newer than the one kept (``"old"``: by sender time, then
    sequence number, so a reordered message cannot replace a newer one, and a restarted
    sender, whose numbers start again at 0, is heard). The first rejection of each reason is
    logged; later ones are only counted.
    """

    def __init__(self, team: int, player: int, stale_after: float = STALE_AFTER) -> None:
        if not stale_after > 0.0:
            raise ValueError(f"stale_after must be a positive number of s, got {stale_after}")
        self.team = team
        self.player = player
        self.stale_after = stale_after
        self.accepted = 0
        self.rejected: Counter[str] = Counter()
        self._last: dict[int, TeamMessage] = {}
        self._received_at: dict[int, float] = {}

    def feed(self, packet: bytes, now: float) -> bool:
        """Take one datagram received at ``now``; True if it was kept. Never raises on bad
        bytes."""
        try:
            message = decode(packet)
        except MessageError as error:
            return self._reject(error.reason, error.detail)
        if message.team != self.team:
            return self._reject("team", f"from team {message.team}, not ours ({self.team})")
        if message.player == self.player:
            return self._reject("self", f"from this robot (player {self.player})")
        last = self._last.get(message.player)
        if last is not None and (message.time, message.seq) <= (last.time, last.seq):
            return self._reject("old", f"player {message.player} seq {message.seq} is not newer")
        self._last[message.player] = message
        self._received_at[message.player] = now
        self.accepted += 1
        return True

    def _reject(self, reason: str, detail: str) -> bool:
        if not self.rejected[reason]:
            _LOG.warning("ignoring team messages (%s), counting them: %s", reason, detail)
        self.rejected[reason] += 1
        return False

    @property
    def teammates(self) -> tuple[int, ...]:
        """The players heard from so far, in order."""
        return tuple(sorted(self._last))

    def last(self, player: int) -> TeamMessage | None:
        """The newest message from ``player``, stale or not; None if none came yet."""
        return self._last.get(player)

    def age(self, player: int, now: float) -> float | None:
        """Seconds since the newest message from ``player`` arrived; None if none did."""
        received = self._received_at.get(player)
        return None if received is None else now - received

    def stale(self, player: int, now: float) -> bool:
        """Whether nothing (or nothing for over ``stale_after`` s) was heard from ``player``."""
        age = self.age(player, now)
        return age is None or age > self.stale_after

    def fresh(self, player: int, now: float) -> TeamMessage | None:
        """The newest message from ``player`` if it is not stale, else None."""
        return None if self.stale(player, now) else self._last[player]

    def ball_distance(self, player: int, now: float) -> float:
        """``player``'s ball distance (m) for the role decision: infinity if its message is
        stale or missing, its ball not seen, or it is fallen or penalised."""
        message = self.fresh(player, now)
        if message is None:
            return math.inf
        report = message.report
        if report.ball is None or report.fallen or report.penalised:
            return math.inf
        return report.ball.distance

    def nearest_ball_distance(self, now: float, among: Iterable[int] | None = None) -> float:
        """The smallest :meth:`ball_distance` of the teammates ``among`` (default: all heard
        from); infinity if none knows."""
        players = self._last if among is None else among
        # ball_distance written out (the role decision asks every tick); ``best`` follows
        # min(): the first value, then any smaller one, so NaN and -0.0 come out as there.
        best: float | None = None
        received_at, last, stale_after = self._received_at, self._last, self.stale_after
        for p in players:
            if p == self.player:
                continue
            received = received_at.get(p)
            distance = math.inf
            if received is not None and not now - received > stale_after:
                report = last[p].report
                if report.ball is not None and not report.fallen and not report.penalised:
                    distance = report.ball.distance
            if best is None or distance < best:
                best = distance
        return math.inf if best is None else best
