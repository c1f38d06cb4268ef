"""The soccer replay page: a match record (and optionally a trace of execution trees) as
one HTML file drawn by ``field.js`` on the player shell.

The page carries each state row as one compact frame (`frame`): integers in millimetres and
milliradians, a status letter per robot, each believing robot's pose and ball, and the game;
the live monitor sends the same frames. Trees are interned (`trees.TreeTable`), each robot
referring to them by frame, and each traced robot's task graph is its hierarchy unrolled.
"""

from __future__ import annotations

import bisect
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from taskhier.domains.soccer.record import (
    STATUSES,
    EventRow,
    GameRow,
    Header,
    MatchRecord,
    StateRow,
    read_record,
)
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.execution.trace import TickRecord, read_trace
from taskhier.viewer.page import asset, page
from taskhier.viewer.trees import TreeTable, task_graph

#: Team colours (the 2010 jerseys: team A blue, team B red) and the goals' colours.
COLOURS = {"A": "#1f5fbf", "B": "#c0392b"}
GOALS = {"A": "#5dade2", "B": "#f1c40f"}
ROBOT_RADIUS = 0.1
#: One letter per status in a frame, in `record.STATUSES` order.
LETTERS = "ufgpl"
#: The GameController states, by the index a frame carries.
GAME_STATES = ("INITIAL", "READY", "SET", "PLAYING", "FINISHED", "STANDBY")
#: The traced team's robot from a tree's player branch (``GameController/Player2``).
_PLAYER = re.compile(r"^[^/]+/Player(\d+)$")


def _mm(value: float) -> int:
    return round(value * 1000)


def frame(row: StateRow, names: Sequence[str]) -> list[Any]:
    """A state row as the page carries it: ``[t, ball_x, ball_y, poses, statuses, beliefs,
    game]`` with ``poses`` x, y (mm), theta (mrad) per robot in `names` order, ``statuses``
    one letter each (`LETTERS`), ``beliefs`` per robot null or ``[x, y, theta, ball_x,
    ball_y, localised]`` (ball null when lost; localised 2, uncertain 1, lost 0) and
    ``game`` null (version 1) or ``[state, half, secs_remaining, score_A, score_B,
    attack_A]``."""
    poses: list[int] = []
    for name in names:
        pose = row.robots[name]
        poses += (_mm(pose.x), _mm(pose.y), _mm(pose.theta))
    statuses = "".join(LETTERS[STATUSES.index(row.robots[n].status)] for n in names)
    beliefs: list[list[Any] | None] = []
    for name in names:
        belief = row.beliefs.get(name)
        if belief is None:
            beliefs.append(None)
            continue
        ball = belief.ball
        sure = ("lost", "uncertain", "localised").index(belief.localiser)
        beliefs.append(
            [
                _mm(belief.x),
                _mm(belief.y),
                _mm(belief.theta),
                None if ball is None else _mm(ball[0]),
                None if ball is None else _mm(ball[1]),
                sure,
            ]
        )
    game = row.game
    packed = None
    if game is not None:
        state = GAME_STATES.index(game.state) if game.state in GAME_STATES else 0
        packed = [
            state,
            game.half,
            round(game.secs_remaining),
            game.score["A"],
            game.score["B"],
            game.attack["A"],
        ]
    return [
        round(row.t, 2),
        _mm(row.ball.x),
        _mm(row.ball.y),
        poses,
        statuses,
        beliefs,
        packed,
    ]


def header_data(header: Header) -> dict[str, Any]:
    """What the page needs from a record's header: the robots, teams, field and rules."""
    return {
        "robots": [asdict(r) for r in header.robots],
        "teams": header.teams,
        "rate": header.rate,
        "rules": header.rules,
        "field": asdict(DEFAULT_FIELD),
        "colours": COLOURS,
        "goals": GOALS,
        "robot_radius": ROBOT_RADIUS,
        "ball_radius": 0.0325,
        "letters": LETTERS,
        "states": GAME_STATES,
    }


def traced_team(header: Header) -> str:
    """The team whose trees `taskhier soccer --trace` writes: the first runswift2010 team
    (team A when the header does not name the teams)."""
    for team in ("A", "B"):
        if header.teams.get(team) == "runswift2010":
            return team
    return "A"


def tree_data(
    records: Iterable[TickRecord], times: Sequence[float], header: Header, team: str
) -> dict[str, Any]:
    """Trees for the page: ``table`` (distinct trees), ``robots`` (per robot name, pairs
    ``[frame, tree]`` in frame order: the tree shown from that frame on) and ``graphs``
    (per traced robot, its task graph)."""
    names = {(r.team, r.player): r.name for r in header.robots}
    latest: dict[str, dict[int, TickRecord]] = {}
    for record in records:
        player = next((m for n in record.nodes if (m := _PLAYER.match(n.path))), None)
        if player is None or not times:
            continue
        name = names.get((team, int(player.group(1))))
        if name is not None:
            index = max(0, bisect.bisect_right(times, record.time + 1e-6) - 1)
            latest.setdefault(name, {})[index] = record
    table = TreeTable()
    robots = {
        name: [[index, table.add(record)] for index, record in sorted(kept.items())]
        for name, kept in latest.items()
    }
    return {"table": table.data(), "robots": robots, "graphs": graphs(header, robots)}


def graphs(header: Header, robots: Iterable[str]) -> dict[str, list[dict[str, str]]]:
    """The task graph of each of `robots` (rUNSWift robots: its own player branch)."""
    wanted = list(robots)
    if not wanted:
        return {}
    from taskhier.domains.soccer.runswift import build_hierarchy

    players = {r.name: r.player for r in header.robots}
    return {name: task_graph(build_hierarchy((players[name],))) for name in wanted}


def page_data(record: MatchRecord, trace: Iterable[TickRecord] | None = None) -> dict[str, Any]:
    """The page's data: the header's, the frames, the events and (with a trace) the trees."""
    names = [r.name for r in record.header.robots]
    states = record.states()
    frames = [frame(row, names) for row in states]
    events = [[round(r.t, 2), r.text] for r in record.rows if isinstance(r, EventRow | GameRow)]
    data = header_data(record.header)
    data.update(frames=frames, events=events, live=False)
    times = [row.t for row in states]
    team = traced_team(record.header)
    data["trees"] = tree_data(trace or (), times, record.header, team)
    return data


def scripts() -> list[str]:
    """The page's scripts after the player shell."""
    return [asset("field.js")]


def soccer_page(data: Mapping[str, Any], title: str) -> str:
    """The HTML text of a soccer page with `data` (see `page_data`)."""
    return page(title, scripts(), data)


def match_page(record: Path, trace: Path | None = None) -> str:
    """The HTML text of the replay of the match record at `record`, with the trees of the
    trace at `trace` (from `taskhier soccer --trace`) if given."""
    match = read_record(record)
    data = page_data(match, read_trace(trace) if trace is not None else None)
    teams = match.header.teams
    title = f"{teams.get('A', 'A')} v {teams.get('B', 'B')}: {record.name}"
    return soccer_page(data, title)
