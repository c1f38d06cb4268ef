"""The match record (`taskhier soccer --record FILE`): a self-describing JSON Lines log.

Line 1 is a header naming the format and its version, the match rules, the robots, the
rate of the state rows and the fields of every kind of row with their units. Every further
line is one JSON object with a ``kind``: ``state`` (the ball and every robot, ``rate`` times a
simulated second), ``event`` (what the simulator saw: goals, falls, penalties, balls out) or
``game`` (the GameController's state changes). `read_record` reads a file back into typed
rows; any fault in it is a `RecordError` naming the file, the line and the field.

Version 2 (written now) adds to each state row every robot's ``status`` (up, fallen,
getting up, penalised, limp), the game (state, half, clock, score) and, for each robot whose
controller keeps one, its belief: the pose its localiser estimates and the ball its tracker
estimates, on the field. The beliefs come from the controllers' own perception modules,
read by the match runner after their tick (`belief_of`); nothing the robots get is changed,
so a record with beliefs is the same match as one without. Version 1 files (state rows with
poses and the ball only, once a second) are still read.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from taskhier.core.errors import RecordError
from taskhier.domains.soccer.sim.interface import TICK

if TYPE_CHECKING:
    from taskhier.domains.soccer.sim.world import World

FORMAT = "taskhier-match-record"
VERSION = 2
#: The versions `read_record` reads.
READS = (1, 2)
#: State rows a simulated second by default (`taskhier soccer --record-rate`): small files;
#: a replay looks smooth from about 10.
DEFAULT_RATE = 1.0
#: What a robot's ``status`` can be.
STATUSES = ("up", "fallen", "getting_up", "penalised", "limp")
#: The fields of each kind of row and their units; NAME stands for a robot's name.
FIELDS: dict[str, dict[str, str]] = {
    "state": {
        "t": "s",
        "ball.x": "m",
        "ball.y": "m",
        "ball.vx": "m/s",
        "ball.vy": "m/s",
        "robots.NAME.x": "m",
        "robots.NAME.y": "m",
        "robots.NAME.theta": "rad",
        "robots.NAME.status": "|".join(STATUSES),
        "game.state": "GameController state",
        "game.half": "count",
        "game.secs_remaining": "s",
        "game.score.A": "goals",
        "game.score.B": "goals",
        "game.attack.A": "+1 attacking +x, -1 attacking -x",
        "game.attack.B": "+1 attacking +x, -1 attacking -x",
        "beliefs.NAME.x": "m (localiser)",
        "beliefs.NAME.y": "m (localiser)",
        "beliefs.NAME.theta": "rad (localiser)",
        "beliefs.NAME.localiser": "lost|uncertain|localised",
        "beliefs.NAME.ball": "[x, y] m on the field (ball tracker), null when lost",
    },
    "event": {"t": "s", "text": "text"},
    "game": {"t": "s", "text": "text"},
}
#: Digits the positions, headings and velocities are rounded to (millimetres, milliradians).
DIGITS = 3


@dataclass(frozen=True)
class Robot:
    """A robot as the header lists it."""

    name: str
    team: str
    team_number: int
    player: int


@dataclass(frozen=True)
class Header:
    """The first line: format version, the tick length, the rules and the robots; from
    version 2 the state rows' rate (Hz) and, when the runner knew them, the team names."""

    version: int
    tick: float
    rules: dict[str, float]
    robots: tuple[Robot, ...]
    rate: float = DEFAULT_RATE
    teams: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Pose:
    """A robot's place on the field (m), heading (rad) and status (one of `STATUSES`;
    version 1 records say nothing, read as ``"up"``)."""

    x: float
    y: float
    theta: float
    status: str = "up"


@dataclass(frozen=True)
class Belief:
    """What a robot believes: its localiser's pose (m, rad) and how sure it is, and its
    ball tracker's ball on the field (m; None when lost)."""

    x: float
    y: float
    theta: float
    localiser: str
    ball: tuple[float, float] | None


@dataclass(frozen=True)
class Game:
    """The GameController as the simulator runs it: state, half, clock (s) and score."""

    state: str
    half: int
    secs_remaining: float
    score: dict[str, int]
    #: Per team, +1 when it attacks +x this half, -1 when it attacks -x.
    attack: dict[str, int]


@dataclass(frozen=True)
class Ball:
    """The ball's place (m) and velocity (m/s)."""

    x: float
    y: float
    vx: float
    vy: float


@dataclass(frozen=True)
class StateRow:
    """The physical state at simulated time `t` (s)."""

    t: float
    ball: Ball
    robots: dict[str, Pose]
    game: Game | None = None
    beliefs: dict[str, Belief] = field(default_factory=dict)


@dataclass(frozen=True)
class EventRow:
    """Something the simulator saw at time `t` (a goal, a fall, a penalty, a ball out)."""

    t: float
    text: str


@dataclass(frozen=True)
class GameRow:
    """A GameController state change at time `t`."""

    t: float
    text: str


Row = StateRow | EventRow | GameRow


@dataclass(frozen=True)
class MatchRecord:
    """A whole record read back: its header and its rows in file order."""

    header: Header
    rows: tuple[Row, ...]

    def states(self) -> list[StateRow]:
        """The state rows alone."""
        return [r for r in self.rows if isinstance(r, StateRow)]


class Sink(Protocol):
    """Where a record is written: a text file, or anything with ``write`` (the live
    monitor's `viewer.monitor.MatchFeed`)."""

    def write(self, text: str, /) -> Any: ...


def _line(out: Sink, data: Mapping[str, Any]) -> None:
    out.write(json.dumps(data, separators=(",", ":")) + "\n")


@runtime_checkable
class Perceiving(Protocol):
    """A controller whose perception modules a record can read (the rUNSWift robot):
    ``pose()`` its localiser's estimate (``x``, ``y``, ``theta``, ``block``), ``ball()`` its
    tracker's ball with an ``estimate`` relative to the robot (``x``, ``y``, ``block``)."""

    def pose(self) -> Any: ...

    def ball(self) -> Any: ...


def belief_of(controller: object) -> Belief | None:
    """The belief a controller's perception modules hold after its last tick, or None for
    a controller without them (a standing or a simple robot) or before its first tick."""
    if not isinstance(controller, Perceiving):
        return None
    pose, ball = controller.pose(), controller.ball()
    if pose is None or ball is None:
        return None
    seen = None
    estimate = ball.estimate
    if estimate.block != "lost":
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        seen = (pose.x + c * estimate.x - s * estimate.y, pose.y + s * estimate.x + c * estimate.y)
    return Belief(pose.x, pose.y, pose.theta, str(pose.block), seen)


#: What the runner asks for the beliefs of the robots, by name, after each tick.
Beliefs = Callable[[], Mapping[str, Belief]]


def _status(robot: Any) -> str:
    if robot.penalised:
        return "penalised"
    if robot.limp:
        return "limp"
    if robot.body.fallen is not None:
        return "getting_up" if robot.body.getup_progress > 0 else "fallen"
    return "up"


def _round(value: float) -> float:
    return round(value, DIGITS)


class Recorder:
    """Writes a match record of `world` to `out` as the match is played: the header now,
    then `tick` after every tick. State rows come `rate` times a simulated second (a
    divisor of the 100 Hz tick rate is exact), and `finish` adds the final state;
    `beliefs` (if given) adds each robot's
    belief; `teams` names the teams in the header (e.g. ``{"A": "runswift2010"}``)."""

    def __init__(
        self,
        out: Sink,
        world: World,
        *,
        rate: float = DEFAULT_RATE,
        beliefs: Beliefs | None = None,
        teams: Mapping[str, str] | None = None,
    ) -> None:
        if not (math.isfinite(rate) and 0 < rate <= 1 / TICK):
            raise ValueError(f"record rate must be in (0, {1 / TICK:g}] Hz, got {rate}")
        self.out = out
        self.world = world
        self.every = max(1, round(1 / (TICK * rate)))
        self.beliefs = beliefs
        self.logged = 0
        self.ticks = 0
        robots = [
            asdict(Robot(r.name, r.team, r.team_number, r.player)) for r in world.robots.values()
        ]
        rules = {k: v for k, v in asdict(world.rules).items() if isinstance(v, int | float)}
        _line(
            out,
            {
                "format": FORMAT,
                "version": VERSION,
                "tick": TICK,
                "rate": 1 / (TICK * self.every),
                "teams": dict(teams or {}),
                "rules": rules,
                "robots": robots,
                "fields": FIELDS,
            },
        )

    def tick(self) -> None:
        """The rows of the tick just played: new events, game changes, and the state when
        its time has come."""
        world, out = self.world, self.out
        self.ticks += 1
        for when, what in world.log[self.logged :]:
            _line(out, {"kind": "event", "t": round(when, 2), "text": what})
        self.logged = len(world.log)
        for when, what in world.gc.events:
            if abs(when - world.time) < TICK / 2:
                _line(out, {"kind": "game", "t": round(when, 2), "text": what})
        if self.ticks % self.every == 0:
            _line(out, self.state())

    def finish(self) -> None:
        """The state at the end of the match, unless the last tick's row holds it."""
        if self.ticks % self.every != 0:
            _line(self.out, self.state())

    def state(self) -> dict[str, Any]:
        """The state row of the world as it is now."""
        world, ball, gc = self.world, self.world.ball, self.world.gc
        row: dict[str, Any] = {
            "kind": "state",
            "t": round(world.time, 2),
            "ball": {k: _round(getattr(ball, k)) for k in ("x", "y", "vx", "vy")},
            "robots": {
                r.name: {
                    "x": _round(r.body.x),
                    "y": _round(r.body.y),
                    "theta": _round(r.body.theta),
                    "status": _status(r),
                }
                for r in world.robots.values()
            },
            "game": {
                "state": gc.state.name,
                "half": gc.half,
                "secs_remaining": round(gc.secs_remaining, 2),
                "score": world.score(),
                "attack": {t: -round(world.own_goal_sign(t)) for t in ("A", "B")},
            },
        }
        if self.beliefs is not None:
            row["beliefs"] = {
                name: {
                    "x": _round(b.x),
                    "y": _round(b.y),
                    "theta": _round(b.theta),
                    "localiser": b.localiser,
                    "ball": None if b.ball is None else [_round(v) for v in b.ball],
                }
                for name, b in self.beliefs().items()
            }
        return row


class _Fields:
    """Typed reads from one line's JSON, each fault a `RecordError` for that line."""

    def __init__(self, path: Path, line: int) -> None:
        self.path = path
        self.line = line

    def fail(self, field: str, problem: str) -> RecordError:
        return RecordError(self.path, self.line, field, problem)

    def mapping(self, data: Any, field: str) -> dict[str, Any]:
        if not isinstance(data, dict):
            raise self.fail(field, f"expected an object, got {_kind(data)}")
        return data

    def get(self, data: dict[str, Any], key: str, field: str) -> Any:
        if key not in data:
            raise self.fail(field, "missing")
        return data[key]

    def number(self, data: dict[str, Any], key: str, field: str) -> float:
        value = self.get(data, key, field)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(field, f"expected a number, got {_kind(value)}")
        if not math.isfinite(value):
            raise self.fail(field, f"expected a finite number, got {value}")
        return float(value)

    def time(self, data: dict[str, Any], field: str = "t") -> float:
        value = self.number(data, "t", field)
        if value < 0:
            raise self.fail(field, f"expected a time of at least 0 s, got {value}")
        return value

    def integer(self, data: dict[str, Any], key: str, field: str) -> int:
        value = self.get(data, key, field)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"expected an integer, got {_kind(value)}")
        return value

    def text(self, data: dict[str, Any], key: str, field: str) -> str:
        value = self.get(data, key, field)
        if not isinstance(value, str):
            raise self.fail(field, f"expected a string, got {_kind(value)}")
        return value


def _kind(value: Any) -> str:
    names = {dict: "an object", list: "a list", str: "a string", bool: "a boolean"}
    if value is None:
        return "null"
    return names.get(type(value), f"{type(value).__name__} {value!r}")


def _header(fields: _Fields, data: Any) -> Header:
    data = fields.mapping(data, "header")
    if data.get("format") != FORMAT:
        raise fields.fail("format", f"expected {FORMAT!r}: not a taskhier match record")
    version = fields.integer(data, "version", "version")
    if version not in READS:
        known = " and ".join(map(str, READS))
        raise fields.fail("version", f"version {version}, this taskhier reads {known}")
    tick = fields.number(data, "tick", "tick")
    rules_data = fields.mapping(fields.get(data, "rules", "rules"), "rules")
    rules = {k: fields.number(rules_data, k, f"rules.{k}") for k in rules_data}
    robots_data = fields.get(data, "robots", "robots")
    if not isinstance(robots_data, list):
        raise fields.fail("robots", f"expected a list, got {_kind(robots_data)}")
    robots = []
    for index, item in enumerate(robots_data):
        where = f"robots[{index}]"
        entry = fields.mapping(item, where)
        robots.append(
            Robot(
                fields.text(entry, "name", f"{where}.name"),
                fields.text(entry, "team", f"{where}.team"),
                fields.integer(entry, "team_number", f"{where}.team_number"),
                fields.integer(entry, "player", f"{where}.player"),
            )
        )
    names = [r.name for r in robots]
    if len(set(names)) != len(names):
        raise fields.fail("robots", "robot names repeat")
    if version == 1:
        return Header(version, tick, rules, tuple(robots))
    rate = fields.number(data, "rate", "rate")
    if rate <= 0:
        raise fields.fail("rate", f"expected a rate above 0 Hz, got {rate}")
    teams_data = fields.mapping(fields.get(data, "teams", "teams"), "teams")
    teams = {k: fields.text(teams_data, k, f"teams.{k}") for k in teams_data}
    return Header(version, tick, rules, tuple(robots), rate, teams)


def _game(fields: _Fields, data: Any) -> Game:
    game = fields.mapping(data, "game")
    state = fields.text(game, "state", "game.state")
    half = fields.integer(game, "half", "game.half")
    secs = fields.number(game, "secs_remaining", "game.secs_remaining")
    score_data = fields.mapping(fields.get(game, "score", "game.score"), "game.score")
    score = {k: fields.integer(score_data, k, f"game.score.{k}") for k in ("A", "B")}
    attack_data = fields.mapping(fields.get(game, "attack", "game.attack"), "game.attack")
    attack = {k: fields.integer(attack_data, k, f"game.attack.{k}") for k in ("A", "B")}
    return Game(state, half, secs, score, attack)


def _belief(fields: _Fields, data: Any, where: str) -> Belief:
    entry = fields.mapping(data, where)
    x, y, theta = (fields.number(entry, k, f"{where}.{k}") for k in ("x", "y", "theta"))
    localiser = fields.text(entry, "localiser", f"{where}.localiser")
    ball = fields.get(entry, "ball", f"{where}.ball")
    if ball is None:
        return Belief(x, y, theta, localiser, None)
    if not isinstance(ball, list) or len(ball) != 2:
        raise fields.fail(f"{where}.ball", f"expected [x, y] or null, got {_kind(ball)}")
    pair = {"x": ball[0], "y": ball[1]}
    return Belief(
        x,
        y,
        theta,
        localiser,
        (
            fields.number(pair, "x", f"{where}.ball[0]"),
            fields.number(pair, "y", f"{where}.ball[1]"),
        ),
    )


def _row(fields: _Fields, data: Any, robots: tuple[str, ...], version: int) -> Row:
    data = fields.mapping(data, "row")
    kind = fields.text(data, "kind", "kind")
    if kind in ("event", "game"):
        t, text = fields.time(data), fields.text(data, "text", "text")
        return EventRow(t, text) if kind == "event" else GameRow(t, text)
    if kind != "state":
        raise fields.fail("kind", f"expected state, event or game, got {kind!r}")
    t = fields.time(data)
    ball_data = fields.mapping(fields.get(data, "ball", "ball"), "ball")
    ball = Ball(*(fields.number(ball_data, k, f"ball.{k}") for k in ("x", "y", "vx", "vy")))
    robots_data = fields.mapping(fields.get(data, "robots", "robots"), "robots")
    if sorted(robots_data) != sorted(robots):
        raise fields.fail(
            "robots", f"expected the header's robots {', '.join(robots)}, got {sorted(robots_data)}"
        )
    poses = {}
    for name in robots:
        pose = fields.mapping(robots_data[name], f"robots.{name}")
        x, y, theta = (fields.number(pose, k, f"robots.{name}.{k}") for k in ("x", "y", "theta"))
        status = "up"
        if version > 1:
            status = fields.text(pose, "status", f"robots.{name}.status")
            if status not in STATUSES:
                raise fields.fail(
                    f"robots.{name}.status",
                    f"expected one of {', '.join(STATUSES)}, got {status!r}",
                )
        poses[name] = Pose(x, y, theta, status)
    if version == 1:
        return StateRow(t, ball, poses)
    game = _game(fields, fields.get(data, "game", "game"))
    beliefs_data = fields.mapping(data.get("beliefs", {}), "beliefs")
    beliefs = {}
    for name, item in beliefs_data.items():
        if name not in robots:
            raise fields.fail(f"beliefs.{name}", "not one of the header's robots")
        beliefs[name] = _belief(fields, item, f"beliefs.{name}")
    return StateRow(t, ball, poses, game, beliefs)


class LineReader:
    """Reads a record line by line as it is written (the live monitor follows one so):
    `feed` the first line gives the `Header`, each further one its `Row`. Faults are
    `RecordError`s naming `source` and the line number."""

    def __init__(self, source: str | Path = "<stream>") -> None:
        self.source = Path(source)
        self.header: Header | None = None
        self.number = 0
        self._names: tuple[str, ...] = ()

    def feed(self, line: str) -> Header | Row | None:
        """The header or the row on `line` (None for a blank line)."""
        self.number += 1
        if not line.strip():
            return None
        fields = _Fields(self.source, self.number)
        try:
            data = json.loads(line)
        except (ValueError, RecursionError) as error:  # JSON syntax, or absurd numbers/nesting
            raise fields.fail("line", f"not JSON ({error})") from None
        if self.header is None:
            self.header = _header(fields, data)
            self._names = tuple(r.name for r in self.header.robots)
            return self.header
        return _row(fields, data, self._names, self.header.version)


def read_record(path: str | Path) -> MatchRecord:
    """Read a match record written by `taskhier soccer --record`, checking every field.

    Raises `RecordError` for a file that is missing, unreadable, not a match record, or
    holds a line that is not JSON or lacks a field or has one of the wrong type."""
    source = Path(path)
    try:
        text = source.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise RecordError(source, 0, "file", f"cannot be read ({error})") from None
    reader = LineReader(source)
    rows: list[Row] = []
    for line in text.splitlines():
        item = reader.feed(line)
        if item is not None and not isinstance(item, Header):
            rows.append(item)
    if reader.header is None:
        raise RecordError(source, 0, "header", "the file is empty")
    return MatchRecord(reader.header, tuple(rows))
