"""The team's wireless as a model: latency with jitter, loss, blackouts and a rate limit.

The fate of a message to one teammate is a pure function of the seed, the sender's team and
player, the receiver, the message's sequence number and its (wire) send time: any process
that knows the model computes the same fate, so the in-process :class:`TeamNetwork` and the
UDP radios of the multi-process runtime lose and delay the same messages. The rules:

- a message sent at ``t`` arrives at ``t + latency + u * jitter`` (``u`` uniform in [0, 1)),
  never before ``t + latency``; it is readable in the first tick at or after that time and,
  whatever the latency, never in the tick that sent it (a tick reads, then sends);
- it is lost with probability ``loss``, or whenever its send time falls in a blackout that
  covers its sender or receiver;
- a robot sends at most ``rate_hz`` messages a second: two messages at least ``1 / rate_hz``
  apart; one sent sooner is refused and counted.
"""

from __future__ import annotations

import hashlib
import heapq
import math
import struct
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Final

from taskhier.domains.soccer.comms.message import decode

#: Rounding of simulated clocks that advance in 10 ms ticks (as the GameController's).
TOLERANCE: Final = 1e-9
#: Default rate limit (messages per robot per second): the 2010 field's wireless carried a
#: few messages a second per robot, not one per 10 ms tick.
RATE_HZ: Final = 5.0
#: Default one-way latency (s) and its jitter (s): 802.11 on a crowded venue.
LATENCY: Final = 0.03
JITTER: Final = 0.02
#: Default probability that a message to one teammate is lost.
LOSS: Final = 0.05
_KEY: Final = struct.Struct("<QBBBI")


@dataclass(frozen=True)
class Blackout:
    """No message sent in [``start``, ``end``) s gets through, from or to any of ``players``
    (None: every robot): a burst of loss for the disturbance experiments."""

    start: float
    end: float
    players: frozenset[int] | None = None

    def covers(self, sent: float, sender: int, receiver: int) -> bool:
        """Whether a message sent at ``sent`` from ``sender`` to ``receiver`` is lost to it."""
        if not self.start <= sent < self.end:
            return False
        return self.players is None or sender in self.players or receiver in self.players


@dataclass(frozen=True)
class DeliveryModel:
    """The options of the team's wireless (see the module); ``seed`` picks the losses and
    the jitter. Picklable, so a multi-process match hands the same model to every robot."""

    latency: float = LATENCY
    jitter: float = JITTER
    loss: float = LOSS
    rate_hz: float = RATE_HZ
    blackouts: tuple[Blackout, ...] = ()
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("latency", "jitter"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"delivery {name} must be a finite number of s >= 0, got {value}")
        if not 0.0 <= self.loss <= 1.0:
            raise ValueError(f"delivery loss must be a probability in [0, 1], got {self.loss}")
        if not self.rate_hz > 0.0:
            raise ValueError(
                f"delivery rate_hz must be > 0 (math.inf: no limit), got {self.rate_hz}"
            )
        for blackout in self.blackouts:
            if not blackout.start <= blackout.end:
                raise ValueError(f"blackout must start before it ends, got {blackout}")

    @property
    def period(self) -> float:
        """The shortest time (s) between two messages of one robot."""
        return 1.0 / self.rate_hz

    def blackout(
        self, start: float, end: float, players: Iterable[int] | None = None
    ) -> DeliveryModel:
        """This model with one more blackout (see :class:`Blackout`)."""
        chosen = None if players is None else frozenset(players)
        return replace(self, blackouts=(*self.blackouts, Blackout(start, end, chosen)))

    def _draws(self, team: int, sender: int, receiver: int, seq: int) -> tuple[float, float]:
        key = _KEY.pack(self.seed % 2**64, team, sender, receiver, seq)
        loss, jitter = struct.unpack("<QQ", hashlib.blake2b(key, digest_size=16).digest())
        return loss / 2**64, jitter / 2**64

    def lost(self, team: int, sender: int, receiver: int, seq: int, sent: float) -> bool:
        """Whether message ``seq`` of ``sender`` (team ``team``), sent at ``sent``, is lost
        on its way to ``receiver``."""
        if any(b.covers(sent, sender, receiver) for b in self.blackouts):
            return True
        return self._draws(team, sender, receiver, seq)[0] < self.loss

    def arrival(self, team: int, sender: int, receiver: int, seq: int, sent: float) -> float:
        """When that message reaches ``receiver`` if it is not lost."""
        return sent + self.latency + self._draws(team, sender, receiver, seq)[1] * self.jitter


#: A wireless without delay, loss or rate limit: every message arrives the next tick.
IDEAL: Final = DeliveryModel(latency=0.0, jitter=0.0, loss=0.0, rate_hz=math.inf)


class RateLimiter:
    """One robot's sending budget: at most ``rate_hz`` messages a second, evenly spaced."""

    def __init__(self, rate_hz: float) -> None:
        self.period = 1.0 / rate_hz
        self.last: float | None = None

    def ready(self, now: float) -> bool:
        """Whether a message may be sent at ``now``."""
        return self.last is None or now - self.last >= self.period - TOLERANCE

    def take(self, now: float) -> bool:
        """Spend the budget for a message at ``now``; False (nothing spent) if too soon."""
        if not self.ready(now):
            return False
        self.last = now
        return True


@dataclass(order=True)
class _Held:
    arrival: float
    order: int
    sent: float = field(compare=False)
    packet: bytes = field(compare=False)


class Inbox:
    """Messages on their way to one robot, held until their arrival time."""

    def __init__(self) -> None:
        self._held: list[_Held] = []
        self._count = 0

    def __len__(self) -> int:
        return len(self._held)

    def hold(self, packet: bytes, sent: float, arrival: float) -> None:
        """Keep ``packet`` (sent at ``sent``) until ``arrival``."""
        heapq.heappush(self._held, _Held(arrival, self._count, sent, packet))
        self._count += 1

    def due(self, now: float) -> tuple[bytes, ...]:
        """The packets readable at ``now``, in arrival order (ties: in the order held): those
        that arrived by ``now`` and were not sent in the tick at ``now``."""
        if not self._held or self._held[0].arrival > now + TOLERANCE:
            return ()
        ready: list[_Held] = []
        later: list[_Held] = []
        while self._held and self._held[0].arrival <= now + TOLERANCE:
            held = heapq.heappop(self._held)
            (ready if held.sent < now - TOLERANCE else later).append(held)
        for held in later:
            heapq.heappush(self._held, held)
        return tuple(held.packet for held in ready)


class TeamNetwork:
    """The wireless of one team in one process (lockstep): each robot's messages reach its
    teammates as the model says. Used by an in-process team, and by the simulator of a
    multi-process match, which passes each robot the bytes delivered to it."""

    def __init__(
        self, team: int, players: Sequence[int], model: DeliveryModel | None = None
    ) -> None:
        self.team = team
        self.players = tuple(players)
        self.model = model if model is not None else DeliveryModel()
        self._limits = {p: RateLimiter(self.model.rate_hz) for p in self.players}
        self._inboxes = {p: Inbox() for p in self.players}
        #: ``sent`` (accepted messages), ``refused`` (over the rate limit), ``lost`` and
        #: ``delivered`` (one per teammate), ``read`` (taken out of an inbox).
        self.counts: Counter[str] = Counter()

    def ready(self, player: int, now: float) -> bool:
        """Whether ``player`` may send at ``now`` (the rate limit)."""
        return self._limits[player].ready(now)

    def send(self, packet: bytes, now: float) -> bool:
        """Take one robot's message, sent at ``now``; False if refused by the rate limit.
        Raises MessageError for bytes that are not a message, ValueError for a sender that
        is not a player of this team."""
        message = decode(packet)
        if message.team != self.team or message.player not in self._limits:
            raise ValueError(
                f"team network {self.team} {self.players}: message from team {message.team} "
                f"player {message.player} is not from one of its players"
            )
        if not self._limits[message.player].take(now):
            self.counts["refused"] += 1
            return False
        self.counts["sent"] += 1
        model, sent = self.model, message.time
        for receiver in self.players:
            if receiver == message.player:
                continue
            if model.lost(self.team, message.player, receiver, message.seq, sent):
                self.counts["lost"] += 1
                continue
            arrival = model.arrival(self.team, message.player, receiver, message.seq, sent)
            self._inboxes[receiver].hold(packet, sent, arrival)
            self.counts["delivered"] += 1
        return True

    def deliver(self, player: int, now: float) -> tuple[bytes, ...]:
        """The messages readable by ``player`` at ``now`` (each once)."""
        packets = self._inboxes[player].due(now)
        self.counts["read"] += len(packets)
        return packets

    def add_blackout(self, start: float, end: float, players: Iterable[int] | None = None) -> None:
        """From now on lose every message sent in [``start``, ``end``) from or to ``players``
        (None: every robot), as :meth:`DeliveryModel.blackout` (a burst decided mid-match)."""
        self.model = self.model.blackout(start, end, players)

    def port(self, player: int) -> NetworkPort:
        """``player``'s end of the network, a transport for :class:`~.link.TeamLink`."""
        return NetworkPort(self, player)


@dataclass(frozen=True)
class NetworkPort:
    """One robot's end of a :class:`TeamNetwork` (the transport of an in-process team)."""

    network: TeamNetwork
    player: int

    def ready(self, now: float) -> bool:
        """Whether this robot may send at ``now``."""
        return self.network.ready(self.player, now)

    def send(self, packet: bytes, now: float) -> bool:
        """Send this robot's message; False if refused by the rate limit."""
        return self.network.send(packet, now)

    def receive(self, now: float) -> tuple[bytes, ...]:
        """The messages readable at ``now``."""
        return self.network.deliver(self.player, now)


class LockstepPort:
    """A robot's transport when the match carries its messages (lockstep): it applies the
    model's rate limit only; the robot returns the bytes it sent with its joint command, and
    reads what its next frames carry (``SensorFrame.team_packets``)."""

    def __init__(self, model: DeliveryModel | None = None) -> None:
        self.model = model if model is not None else DeliveryModel()
        self._limit = RateLimiter(self.model.rate_hz)

    def ready(self, now: float) -> bool:
        """Whether the rate limit lets this robot send at ``now``."""
        return self._limit.ready(now)

    def send(self, packet: bytes, now: float) -> bool:
        """Spend the rate limit on ``packet``; False if too soon (the match carries it)."""
        return self._limit.take(now)

    def receive(self, now: float) -> tuple[bytes, ...]:
        """Nothing: in lockstep the frames carry what arrived."""
        return ()
