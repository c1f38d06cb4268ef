"""`taskhier monitor`: a match played while the viewer shows it live in a browser, served on
localhost (Server-Sent Events). The monitor only reads the match record as it is written,
so the match is the one `taskhier soccer` plays with the same options."""

from __future__ import annotations

import argparse
import contextlib
import time
from pathlib import Path
from typing import Any

from taskhier.cli import soccer
from taskhier.cli.options import JSON_LINES, check_output, integer, number, positive, refuse, seed

#: The record rate of a live match (Hz): smooth in the browser.
LIVE_RATE = 10.0
#: The port asked for by default (0 would be any free one).
DEFAULT_PORT = 8765


def add(commands: Any) -> None:
    """Register the command."""
    monitor = commands.add_parser(
        "monitor",
        help="play a match and watch it live in a browser (served on localhost)",
        description="Play a match as `taskhier soccer` does (in one process, or with "
        "--processes one per robot) and serve the replay viewer live at "
        "http://127.0.0.1:PORT/: the field, robots, ball, beliefs, game state, and with "
        "--trees (in-process) the runswift2010 robots' execution trees, streamed as the "
        "match runs. The match is paced to --speed times real time; the monitor never "
        "changes it (a lockstep match gives the same record with or without one). When it "
        "ends the page stays served until Ctrl-C (or --linger seconds). To watch your own "
        "Engine, see taskhier.viewer.monitor.watch (docs/viewer.md).",
    )
    monitor.add_argument("--halves", type=positive, default=2, help="halves (default: 2)")
    monitor.add_argument(
        "--half-seconds",
        type=number(above=0.0),
        default=600.0,
        help="length of a half in simulated seconds (default: 600)",
    )
    monitor.add_argument(
        "--ready-seconds", type=number(0.0), default=45.0, help="READY time (default: 45)"
    )
    monitor.add_argument(
        "--set-seconds", type=number(0.0), default=5.0, help="SET time (default: 5)"
    )
    monitor.add_argument("--seed", type=seed, default=0, help="random seed (default: 0)")
    monitor.add_argument(
        "--world", choices=("realistic", "benign"), default="realistic", help="world profile"
    )
    monitor.add_argument(
        "--team-a", choices=soccer.TEAM_NAMES, default="runswift2010", help="team A (+x)"
    )
    monitor.add_argument("--team-b", choices=soccer.TEAM_NAMES, default="simple", help="team B")
    monitor.add_argument(
        "--mode", choices=("polling", "hierarchical"), help="runswift2010 engines' mode"
    )
    monitor.add_argument(
        "--processes", action="store_true", help="one process per robot (no trees)"
    )
    monitor.add_argument(
        "--trees",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="in-process: stream the first runswift2010 team's execution trees, so that "
        "clicking a robot shows its tree (default: on)",
    )
    monitor.add_argument("--record", type=Path, metavar="FILE.jsonl", help="also write the record")
    monitor.add_argument(
        "--record-rate",
        type=number(maximum=100.0, above=0.0),
        default=LIVE_RATE,
        metavar="HZ",
        help=f"frames per simulated second streamed (and recorded) (default: {LIVE_RATE:g})",
    )
    monitor.add_argument(
        "--port",
        type=integer(0, 65535),
        default=DEFAULT_PORT,
        help=f"port on 127.0.0.1, 0 for any free one (default: {DEFAULT_PORT})",
    )
    monitor.add_argument(
        "--speed",
        type=number(0.0),
        default=1.0,
        help="simulated seconds per wall second, 0 for as fast as it runs (default: 1)",
    )
    monitor.add_argument(
        "--linger",
        type=number(0.0),
        metavar="SECONDS",
        help="after the match, serve this long and stop (default: until Ctrl-C)",
    )
    monitor.add_argument("--json", action="store_true", help="print the result as one JSON object")
    monitor.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Serve the page, play the match streaming it, then linger."""
    hierarchies = {args.team_a, args.team_b} & set(soccer.HIERARCHY_TEAMS)
    refuse(args, bool(hierarchies), "applies to a runswift2010 team only", "--mode")
    check_output(args.record, "--record", JSON_LINES)
    from taskhier.domains.soccer.gamecontroller.controller import MatchRules
    from taskhier.domains.soccer.match import MatchInterrupted
    from taskhier.viewer.monitor import Hub, MatchFeed, Tee

    rules = MatchRules(
        halves=args.halves,
        half_seconds=args.half_seconds,
        ready_seconds=args.ready_seconds,
        set_seconds=args.set_seconds,
    )
    try:
        hub = Hub(port=args.port)
    except OSError as error:
        raise ValueError(f"--port {args.port}: cannot serve there ({error.strerror})") from None
    print(f"monitor: {hub.url} (open it in a browser; Ctrl-C stops)", flush=True)
    trees = args.trees and not args.processes and bool(hierarchies)
    traced = soccer.traced_names(args) if trees else ()
    feed = MatchFeed(hub, speed=args.speed, traced=traced)
    opened = args.record.open("w", encoding="utf-8", buffering=1) if args.record else None
    with hub, opened if opened is not None else contextlib.nullcontext() as file:
        sink = Tee(file, feed) if file is not None else feed
        try:
            result, data, how = _play(args, rules, sink, feed, trees)
        except MatchInterrupted as stop:
            feed.end()
            data = stop.result.to_json()
            data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b)
            soccer.report(args, stop.result, data, True, ", live")
            return 130
        feed.end()
        soccer.report(args, result, data, False, how)
        _linger(args.linger, hub.url)
    return 0


def _play(
    args: argparse.Namespace, rules: Any, sink: Any, feed: Any, trees: bool
) -> tuple[Any, dict[str, Any], str]:
    mode = args.mode or soccer.DEFAULT_MODE
    names = soccer.team_names(args)
    if args.processes:
        from taskhier.domains.soccer.runtime.processes import play_match_processes

        outcome = play_match_processes(
            soccer.team(args.team_a, mode, False, []),
            soccer.team(args.team_b, mode, False, []),
            rules=rules,
            seed=args.seed,
            record=sink,
            profile=args.world,
            record_rate=args.record_rate,
            teams=names,
        )
        data = outcome.to_json()
        data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b, processes=True)
        return outcome.match, data, ", one process per robot, live"
    from taskhier.domains.soccer.match import play_match
    from taskhier.domains.soccer.sim.world import World

    sides: list[Any] = []
    every = max(1, round(100 / args.record_rate))
    first = args.team_a in soccer.HIERARCHY_TEAMS  # only the first hierarchy team is traced
    team_a = soccer.team(args.team_a, mode, trees, sides)
    team_b = soccer.team(args.team_b, mode, trees and not first, sides)
    label = "A" if first else "B"

    def tick(world: World) -> None:
        if trees and sides and round(world.time * 100) % every == 0:
            for player, robot in sorted(sides[0].robots.items()):
                feed.tree(f"{label}{player}", robot.engine.record())

    result = play_match(
        team_a,
        team_b,
        rules=rules,
        seed=args.seed,
        record=sink,
        on_tick=tick,
        profile=args.world,
        record_rate=args.record_rate,
        teams=names,
    )
    data = result.to_json()
    data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b)
    return result, data, ", live"


def _linger(seconds: float | None, url: str) -> None:
    """Keep serving after the match: `seconds`, or until Ctrl-C."""
    if seconds is None:
        print(f"match over: still serving {url} until Ctrl-C", flush=True)
        with contextlib.suppress(KeyboardInterrupt):
            while True:
                time.sleep(3600)
    elif seconds > 0:
        time.sleep(seconds)
