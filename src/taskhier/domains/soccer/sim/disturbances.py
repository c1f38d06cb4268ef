"""Disturbances of a match, for testing how a team recovers: pushes, kidnapping, lost
GameController and team packets, and camera (and foot sensor) dropouts.

Each kind comes to each disturbed robot (team blackouts: to its team) by its own Poisson
process on the *PLAYING clock*, the seconds of PLAYING so far, drawn from its own generator
seeded by the match seed, the robot and the kind. So the schedule is a function of the seed
alone: a team executed in another mode, playing differently, meets the same disturbances at
the same PLAYING times. Whether one is applied can depend on play: a push or kidnap due
while the robot lies or is penalised is skipped, and recorded as skipped.

- ``push``: the robot is pushed over (:attr:`DisturbanceRates.push_force`, at least
  :data:`~.body.PUSH_FALL_FORCE`) towards a random direction;
- ``kidnap``: the referee picks the robot up and puts it down, as it is, elsewhere on the
  field (:meth:`~.world.World.carry`): a random legal spot (inside the lines, outside both
  penalty areas) with a random heading, at least :data:`KIDNAP_DISTANCE` from where it was
  and clear of the other robots and the ball; 8 candidate spots are drawn with each kidnap
  and the first clear one is taken;
- ``gc_blackout``: for a burst the robot's frames carry no GameController packets;
- ``team_blackout``: for a burst every message the robot's team sends is lost
  (:meth:`~.comms.DeliveryModel.blackout`, through the match's team networks);
- ``dropout``: for a burst the robot's camera gives no images (no sightings, no camera
  frame) and, with :attr:`DisturbanceRates.dropout_feet`, its foot sensors read nothing.

A burst begins when the PLAYING clock reaches its time and lasts its duration (uniform in
:attr:`DisturbanceRates.burst`) of match time, whatever the game state does meanwhile; the
next burst of the same kind and robot is due an exponential gap after the PLAYING time its
predecessor ended. The controller is never told: a disturbance reaches it only as what a real
robot would sense (a fall, a new view, silence). Each one is logged in ``world.log`` (so in
the match record) and kept in :attr:`Disturbances.events`.

Use: ``play_match(..., disturbances=Disturbances(seed, DisturbanceRates()))``; the match
calls :meth:`Disturbances.step` after each world step.
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, fields, replace
from typing import Any, Final, Protocol

from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.sim.body import PUSH_FALL_FORCE
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD, FieldGeometry
from taskhier.domains.soccer.sim.interface import TICK, SensorFrame
from taskhier.domains.soccer.sim.world import World

#: The kinds of disturbance, in the order each robot's are drawn and applied in a tick.
KINDS: Final = ("push", "kidnap", "gc_blackout", "team_blackout", "dropout")
#: The kinds that last a burst of time.
BURSTS: Final = ("gc_blackout", "team_blackout", "dropout")
#: A kidnap moves the robot at least this far (m).
KIDNAP_DISTANCE: Final = 1.0
#: A kidnapped robot is put down at least this far (m) from every other robot on the field,
#: and from the ball.
ROBOT_CLEARANCE: Final = 0.5
BALL_CLEARANCE: Final = 0.3
#: How far inside the field lines and outside the penalty areas a kidnap spot lies (m).
SPOT_MARGIN: Final = 0.3
#: Candidate spots drawn with each kidnap.
KIDNAP_CANDIDATES: Final = 8
#: Team A's robots, the ones a benchmark disturbs by default.
TEAM_A: Final = ("A1", "A2", "A3")

Spot = tuple[float, float, float]


class TeamBlackouts(Protocol):
    """Where a team blackout goes: the match's team networks (``match.TeamWireless``)."""

    def blackout(self, team_number: int, start: float, end: float) -> None: ...


@dataclass(frozen=True)
class DisturbanceRates:
    """How often each kind comes: the mean seconds of PLAYING between two of one robot's
    (one team's, for team blackouts); None: never. The defaults are the mixed condition of
    ``benchmarks/runswift_disturbances.py``."""

    push: float | None = 60.0
    kidnap: float | None = 120.0
    gc_blackout: float | None = 60.0
    team_blackout: float | None = 60.0
    dropout: float | None = 60.0
    #: A burst's shortest and longest duration (s).
    burst: tuple[float, float] = (2.0, 6.0)
    push_force: float = 1.5 * PUSH_FALL_FORCE
    dropout_feet: bool = False

    def __post_init__(self) -> None:
        for kind in KINDS:
            interval = self.interval(kind)
            if interval is not None and not (math.isfinite(interval) and interval > 0.0):
                raise ValueError(
                    f"disturbance rate {kind} must be None or a mean interval of s > 0, "
                    f"got {interval!r}"
                )
        low, high = self.burst
        if not 0.0 < low <= high or not math.isfinite(high):
            raise ValueError(
                f"disturbance burst must be (shortest, longest) s with 0 < shortest <= "
                f"longest, got {self.burst!r}"
            )
        if not self.push_force >= PUSH_FALL_FORCE:
            raise ValueError(
                f"disturbance push_force must be >= PUSH_FALL_FORCE ({PUSH_FALL_FORCE} N), so "
                f"that a push fells a standing robot; got {self.push_force!r}"
            )

    def interval(self, kind: str) -> float | None:
        """The mean interval of ``kind`` (one of :data:`KINDS`)."""
        if kind not in KINDS:
            raise ValueError(f"disturbance kind must be one of {', '.join(KINDS)}, got {kind!r}")
        value: float | None = getattr(self, kind)
        return value

    def only(self, *kinds: str) -> DisturbanceRates:
        """These rates with every kind but ``kinds`` turned off."""
        for kind in kinds:
            self.interval(kind)
        off: dict[str, Any] = {k: None for k in KINDS if k not in kinds}
        return replace(self, **off)

    def as_json(self) -> dict[str, object]:
        """The rates as plain values (for a benchmark's report)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class Disturbance:
    """One disturbance as it fell due: its ``kind``, its ``target`` (a robot's name; a
    team's label for a team blackout), when (``playing``: on the PLAYING clock; ``time``:
    match time), until when a burst lasts (``end``, match time), why it was ``skipped`` (None
    if applied), and a push's ``direction`` or a kidnap's ``spot``."""

    kind: str
    target: str
    playing: float
    time: float
    end: float | None = None
    skipped: str | None = None
    direction: float | None = None
    spot: Spot | None = None

    @property
    def applied(self) -> bool:
        """Whether it happened (it was not skipped)."""
        return self.skipped is None

    def active(self, time: float) -> bool:
        """Whether an applied burst covers match time ``time``."""
        return self.applied and self.end is not None and self.time <= time < self.end


@dataclass
class _Draw:
    """The next disturbance of one stream: when it is due and what it will do."""

    due: float
    direction: float = 0.0
    spots: tuple[Spot, ...] = ()
    duration: float = 0.0


class _Stream:
    """One target's disturbances of one kind, drawn from a generator of its own."""

    def __init__(
        self, kind: str, target: str, seed: int, rates: DisturbanceRates, geometry: FieldGeometry
    ) -> None:
        self.kind = kind
        self.target = target
        self.interval = rates.interval(kind) or math.inf
        self.rates = rates
        self.geometry = geometry
        # A str seed is hashed by random itself (SHA-512), not by hash(): stable everywhere.
        self.rng = random.Random(f"{kind}/{target}/{seed}")
        self.next = self._draw(0.0)

    def _draw(self, after: float) -> _Draw:
        rng = self.rng
        draw = _Draw(after + rng.expovariate(1.0 / self.interval))
        if self.kind == "push":
            draw.direction = rng.uniform(-math.pi, math.pi)
        elif self.kind == "kidnap":
            draw.spots = tuple(legal_spot(rng, self.geometry) for _ in range(KIDNAP_CANDIDATES))
        else:
            draw.duration = rng.uniform(*self.rates.burst)
        return draw

    def pop(self) -> _Draw:
        """The due disturbance; draws the next one (a burst's: after it ends)."""
        due = self.next
        self.next = self._draw(due.due + due.duration)
        return due


def legal_spot(rng: random.Random, geometry: FieldGeometry = DEFAULT_FIELD) -> Spot:
    """A uniformly random (x, y, heading) where any robot may legally stand: inside the field
    lines and outside both penalty areas, :data:`SPOT_MARGIN` clear of both."""
    half_x = geometry.half_length - SPOT_MARGIN
    half_y = geometry.half_width - SPOT_MARGIN
    box_x = geometry.half_length - geometry.penalty_box_depth - SPOT_MARGIN
    box_y = geometry.penalty_box_width / 2.0 + SPOT_MARGIN
    while True:
        x, y = rng.uniform(-half_x, half_x), rng.uniform(-half_y, half_y)
        if abs(x) <= box_x or abs(y) >= box_y:
            return x, y, rng.uniform(-math.pi, math.pi)


class Disturbances:
    """The disturbances of one match (see the module): ``rates`` for the robots named in
    ``targets``, and team blackouts for their teams, drawn from ``seed``."""

    def __init__(
        self,
        seed: int,
        rates: DisturbanceRates | None = None,
        targets: Iterable[str] = TEAM_A,
        geometry: FieldGeometry = DEFAULT_FIELD,
    ) -> None:
        self.rates = rates if rates is not None else DisturbanceRates()
        self.targets = tuple(targets)
        #: Seconds of PLAYING so far.
        self.playing = 0.0
        #: Every disturbance that fell due, applied or skipped, in order.
        self.events: list[Disturbance] = []
        self._streams: list[_Stream] = []
        teams = sorted({name[0] for name in self.targets})
        for kind in KINDS:
            if self.rates.interval(kind) is None:
                continue
            for target in teams if kind == "team_blackout" else self.targets:
                self._streams.append(_Stream(kind, target, seed, self.rates, geometry))
        self._bursts: list[Disturbance] = []

    def step(
        self,
        world: World,
        frames: Mapping[str, SensorFrame],
        wireless: TeamBlackouts | None = None,
    ) -> dict[str, SensorFrame]:
        """After a world step: advance the PLAYING clock, apply what fell due, and return
        the frames as the robots get them (blacked out, dropped out)."""
        if world.gc.state is GameState.PLAYING:
            self.playing = round(self.playing + TICK, 9)
            for stream in self._streams:
                while stream.next.due <= self.playing:
                    self._apply(world, stream, stream.pop(), wireless)
        now = world.time
        self._bursts = [b for b in self._bursts if b.end is not None and now < b.end]
        if not self._bursts:
            return dict(frames)
        out = dict(frames)
        for burst in self._bursts:
            if burst.kind == "gc_blackout" and burst.target in out:
                out[burst.target] = replace(out[burst.target], game_packets=())
            elif burst.kind == "dropout" and burst.target in out:
                out[burst.target] = self._dropped(out[burst.target])
        return out

    def active(self, kind: str, target: str, time: float) -> bool:
        """Whether a burst of ``kind`` covers ``target`` at match time ``time``."""
        return any(e.kind == kind and e.target == target and e.active(time) for e in self.events)

    def _dropped(self, frame: SensorFrame) -> SensorFrame:
        dropped = replace(frame, sightings=(), camera_frame=False, camera=None)
        if self.rates.dropout_feet:
            nothing = (0.0, 0.0, 0.0, 0.0)
            dropped = replace(dropped, foot_sensors={"L": nothing, "R": nothing})
        return dropped

    def _apply(
        self, world: World, stream: _Stream, draw: _Draw, wireless: TeamBlackouts | None
    ) -> None:
        kind, target, now = stream.kind, stream.target, world.time
        event = Disturbance(kind, target, round(draw.due, 9), now)
        if kind == "push":
            event = self._push(world, event, draw.direction)
        elif kind == "kidnap":
            event = self._kidnap(world, event, draw.spots)
        else:
            event = replace(event, end=round(now + draw.duration, 9))
            if kind == "team_blackout":
                if wireless is None:
                    event = replace(event, skipped="no team network")
                else:
                    wireless.blackout(world.team_numbers[target], now, now + draw.duration)
            if event.applied:
                self._bursts.append(event)
                what = {
                    "gc_blackout": "loses its GameController packets",
                    "team_blackout": "loses its team messages",
                    "dropout": "gets no images" + (" or foot sensors" * self.rates.dropout_feet),
                }[kind]
                world.log.append((now, f"{target} {what} for {draw.duration:.2f} s (disturbance)"))
        self.events.append(event)

    def _push(self, world: World, event: Disturbance, direction: float) -> Disturbance:
        event = replace(event, direction=direction)
        robot = world.robots[event.target]
        if robot.penalised:
            return replace(event, skipped="penalised")
        if not robot.body.push(self.rates.push_force, direction):
            return replace(event, skipped="lying")
        world.log.append((world.time, f"{event.target} pushed over (disturbance)"))
        return event

    def _kidnap(self, world: World, event: Disturbance, spots: tuple[Spot, ...]) -> Disturbance:
        robot = world.robots[event.target]
        if robot.penalised:
            return replace(event, skipped="penalised")
        if robot.body.fallen is not None:
            return replace(event, skipped="lying")
        body = robot.body
        others = [
            (r.body.x, r.body.y)
            for r in world.robots.values()
            if r.name != robot.name and not r.penalised
        ]
        for x, y, theta in spots:
            if (
                math.hypot(x - body.x, y - body.y) >= KIDNAP_DISTANCE
                and all(math.hypot(x - ox, y - oy) >= ROBOT_CLEARANCE for ox, oy in others)
                and math.hypot(x - world.ball.x, y - world.ball.y) >= BALL_CLEARANCE
            ):
                world.carry(robot.name, x, y, theta, "moved by the referee (disturbance)")
                return replace(event, spot=(x, y, theta))
        return replace(event, skipped="no clear spot")
