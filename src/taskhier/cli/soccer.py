"""`taskhier soccer`: play a simulated RoboCup SPL 2010 match, in one process or one per
robot. Ctrl-C stops it cleanly: the score so far is printed and the exit status is 130."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from taskhier.cli.options import (
    JSON_LINES,
    PICTURES,
    check_output,
    number,
    positive,
    refuse,
    seed,
)

if TYPE_CHECKING:
    from taskhier.domains.soccer.match import MatchResult, TeamFactory
    from taskhier.domains.soccer.runswift.team import RunswiftTeam

#: The teams of `match.TEAMS`, named here so that the parser need not load the simulator;
#: the task-hierarchy teams, whose engines take --mode and write --trace.
TEAM_NAMES = ("runswift2010", "simple", "stand")
HIERARCHY_TEAMS = ("runswift2010",)
#: Defaults of the options that apply with some teams or modes only.
DEFAULT_MODE = "polling"
DEFAULT_TRACE_EVERY = 10
#: The record's default rate (Hz): `record.DEFAULT_RATE`, named here so that the parser
#: need not load the simulator (a test keeps the two equal).
DEFAULT_RECORD_RATE = 1.0
#: Where --gif writes by default, and its frames a second.
DEFAULT_GIF = Path("match.gif")
GIF_FPS = 10
#: The record is written line by line: it can be followed as it grows (tail -f), and what
#: stands in it at Ctrl-C is whole lines.
LINES = 1
#: Rows of the result table, beside the score.
ROWS = (
    "falls",
    "getups",
    "penalties",
    "outs",
    "clipped_joint_commands",
    "simulated_seconds",
    "wall_seconds",
    "realtime_factor",
)


def add(commands: Any) -> None:
    """Register the command."""
    soccer = commands.add_parser(
        "soccer",
        help="play a simulated RoboCup SPL 2010 match (3 v 3 Nao robots)",
        description="Play a match in one process, in lockstep at 100 Hz (or with --processes "
        "one process per robot), and print the score, falls, get-ups, penalties, wall time "
        "and the real-time factor. Ctrl-C stops the match and prints the result so far.",
    )
    soccer.add_argument("--halves", type=positive, default=2, help="halves (default: 2)")
    soccer.add_argument(
        "--half-seconds",
        type=number(above=0.0),
        default=600.0,
        help="length of a half in simulated seconds, > 0 (default: 600)",
    )
    soccer.add_argument("--seed", type=seed, default=0, help="random seed, ≥ 0 (default: 0)")
    soccer.add_argument(
        "--world",
        choices=("realistic", "benign"),
        default="realistic",
        help="how hostile the world is: realistic (slipping feet, one camera at a time, "
        "occlusion, false detections, the 2010 referee) or benign (default: realistic)",
    )
    soccer.add_argument(
        "--team-a",
        choices=TEAM_NAMES,
        default="simple",
        help="team A, attacking +x (default: simple; runswift2010 is the paper's team)",
    )
    soccer.add_argument(
        "--team-b", choices=TEAM_NAMES, default="simple", help="team B (default: simple)"
    )
    soccer.add_argument(
        "--mode",
        choices=("polling", "hierarchical"),
        help="execution mode of the runswift2010 robots' engines, in one process or in robot "
        "processes (default: polling)",
    )
    soccer.add_argument(
        "--trace",
        type=Path,
        metavar="FILE.jsonl",
        help="write the runswift2010 robots' execution trees (each kept tick: one per robot) "
        "for `taskhier tree` (in-process)",
    )
    soccer.add_argument(
        "--trace-every",
        type=positive,
        metavar="N",
        help=f"with --trace: keep every N-th 10 ms tick (default: {DEFAULT_TRACE_EVERY})",
    )
    soccer.add_argument(
        "--ready-seconds",
        type=number(0.0),
        default=45.0,
        help="time the robots get to reach their kick-off places, ≥ 0 (default: 45)",
    )
    soccer.add_argument(
        "--set-seconds",
        type=number(0.0),
        default=5.0,
        help="time in SET before the kick-off whistle, ≥ 0 (default: 5)",
    )
    soccer.add_argument(
        "--processes",
        action="store_true",
        help="run each robot's controller and the GameController in their own processes "
        "(pyzmq lockstep; the GameController broadcasts real UDP to the robots, and the "
        "robots send their team messages to each other over UDP)",
    )
    soccer.add_argument(
        "--realtime",
        action="store_true",
        default=None,
        help="with --processes: pace the match to wall time",
    )
    soccer.add_argument(
        "--record",
        type=Path,
        metavar="FILE.jsonl",
        help="write the match record: a header naming its fields and units, then the state "
        "(robots, ball, game, and each runswift2010 robot's belief) --record-rate "
        "times a second and every event (see docs/soccer.md, `record.read_record`); "
        "`taskhier replay FILE -o FILE.html` shows it in a browser",
    )
    soccer.add_argument(
        "--record-rate",
        type=number(maximum=100.0, above=0.0),
        metavar="HZ",
        help="with --record: state rows per simulated second, in (0, 100] (default: "
        f"{DEFAULT_RECORD_RATE:g}, small files; 10 looks smooth in `taskhier replay`)",
    )
    soccer.add_argument(
        "--picture",
        type=Path,
        metavar="FILE.png",
        help="write a top-down picture of the final moment (.png, .svg or .pdf; in-process), "
        "with a legend: team colours and the direction each attacks",
    )
    soccer.add_argument(
        "--gif",
        type=number(0.0),
        nargs=2,
        metavar=("FROM", "TO"),
        help="write an animated GIF (10 frames a second) of the match from FROM to TO "
        "simulated seconds (t as `taskhier replay` shows it) to --gif-file (in-process)",
    )
    soccer.add_argument(
        "--gif-file",
        type=Path,
        metavar="FILE.gif",
        help=f"with --gif: where to write it (default: {DEFAULT_GIF})",
    )
    soccer.add_argument("--json", action="store_true", help="print the result as one JSON object")
    soccer.set_defaults(handler=run)


def _check(args: argparse.Namespace) -> None:
    """Refuse options that do not apply, and output files that could not be written."""
    hierarchies = {args.team_a, args.team_b} & set(HIERARCHY_TEAMS)
    refuse(args, args.processes, "needs --processes", "--realtime")
    refuse(
        args,
        not args.processes,
        "not with --processes (in-process only)",
        "--trace",
        "--picture",
        "--gif",
    )
    refuse(args, args.gif is not None, "needs --gif FROM TO", "--gif-file")
    if args.gif is not None and args.gif[0] >= args.gif[1]:
        raise ValueError(f"--gif {args.gif[0]:g} {args.gif[1]:g}: FROM must come before TO")
    refuse(args, args.trace is not None, "needs --trace FILE.jsonl", "--trace-every")
    refuse(args, args.record is not None, "needs --record FILE.jsonl", "--record-rate")
    refuse(args, bool(hierarchies), "applies to a runswift2010 team only", "--mode", "--trace")
    check_output(args.record, "--record", JSON_LINES)
    check_output(args.trace, "--trace", JSON_LINES)
    check_output(args.picture, "--picture", PICTURES)
    if args.gif is not None:
        check_output(args.gif_file or DEFAULT_GIF, "--gif-file", (".gif",))


def run(args: argparse.Namespace) -> int:
    """Play the match and print its result (the partial one after Ctrl-C, exit 130)."""
    _check(args)
    from taskhier.domains.soccer.gamecontroller.controller import MatchRules

    rules = MatchRules(
        halves=args.halves,
        half_seconds=args.half_seconds,
        ready_seconds=args.ready_seconds,
        set_seconds=args.set_seconds,
    )
    if args.processes:
        return _run_processes(args, rules)
    return _run_in_process(args, rules)


def team(name: str, mode: str, trace: bool, made: list[RunswiftTeam]) -> TeamFactory:
    """The team called `name`; a runswift2010 team (its robots' controllers, with this
    `mode` and `trace`) is also collected in `made`, for its trees."""
    from taskhier.domains.soccer.match import TEAMS
    from taskhier.domains.soccer.runswift.team import RunswiftTeam

    if name not in HIERARCHY_TEAMS:
        return TEAMS[name]
    side = RunswiftTeam(mode=mode, trace=trace)
    made.append(side)
    return side


def _run_in_process(args: argparse.Namespace, rules: Any) -> int:
    from rich.progress import TextColumn

    from taskhier.cli.progress import Bar
    from taskhier.domains.soccer.gamecontroller.protocol import GameState
    from taskhier.domains.soccer.match import MatchInterrupted, play_match
    from taskhier.domains.soccer.sim.world import World
    from taskhier.execution.trace import TraceWriter

    mode = args.mode or DEFAULT_MODE
    every = args.trace_every or DEFAULT_TRACE_EVERY
    sides: list[RunswiftTeam] = []
    worlds: list[World] = []
    scenes: list[Any] = []
    if args.gif is not None:
        from taskhier.domains.soccer.sim.render import scene_of
    start, end = args.gif if args.gif is not None else (math.inf, -math.inf)
    gif_every = round(100 / GIF_FPS)
    interrupted = False
    trace = TraceWriter(args.trace) if args.trace is not None else None
    try:
        record = args.record.open("w", encoding="utf-8", buffering=LINES) if args.record else None
        try:
            with Bar(
                f"{args.team_a} v {args.team_b}",
                rules.halves * rules.half_seconds,
                hidden=args.json,
                columns=(TextColumn("{task.fields[score]}"),),
                score="",
            ) as bar:

                def tick(world: World) -> None:
                    if not worlds:
                        worlds.append(world)
                    if world.gc.state is GameState.PLAYING and round(world.time * 100) % 50 == 0:
                        played = world.gc.half * rules.half_seconds - world.gc.secs_remaining
                        score = world.score()
                        bar.set(played, score=f"A {score['A']} : {score['B']} B")
                    if start <= world.time <= end and round(world.time * 100) % gif_every == 0:
                        scenes.append(scene_of(world, team_names(args)))
                    if trace is not None and sides:
                        for _, robot in sorted(sides[0].robots.items()):
                            if robot.engine.tick_no % every == 0:
                                trace.write(robot.engine.record())

                try:
                    result = play_match(
                        team(args.team_a, mode, trace is not None, sides),
                        team(args.team_b, mode, trace is not None, sides),
                        rules=rules,
                        seed=args.seed,
                        record=record,
                        on_tick=tick,
                        profile=args.world,
                        record_rate=record_rate(args),
                        teams=team_names(args),
                    )
                    score = result.score
                    bar.finish(score=f"A {score['A']} : {score['B']} B")
                except MatchInterrupted as stop:
                    result, interrupted = stop.result, True
        finally:
            if record is not None:
                record.close()
    finally:
        if trace is not None:
            trace.close()
    data = result.to_json()
    data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b)
    if args.picture is not None and worlds:
        from taskhier.domains.soccer.sim.render import render

        render(worlds[0], args.picture, teams=team_names(args))
        data["picture"] = str(args.picture)
    if scenes:
        from taskhier.domains.soccer.sim.render import write_gif

        gif = write_gif(scenes, args.gif_file or DEFAULT_GIF, fps=GIF_FPS)
        data["gif"] = str(gif)
    report(args, result, data, interrupted, "", message_rows(result))
    return 130 if interrupted else 0


def _run_processes(args: argparse.Namespace, rules: Any) -> int:
    from taskhier.domains.soccer.match import MatchInterrupted
    from taskhier.domains.soccer.runtime.processes import play_match_processes, udp_rows

    opened = args.record.open("w", encoding="utf-8", buffering=LINES) if args.record else None
    with opened if opened is not None else contextlib.nullcontext() as record:
        try:
            mode = args.mode or DEFAULT_MODE
            outcome = play_match_processes(
                team(args.team_a, mode, False, []),
                team(args.team_b, mode, False, []),
                rules=rules,
                seed=args.seed,
                record=record,
                realtime=bool(args.realtime),
                profile=args.world,
                record_rate=record_rate(args),
                teams=team_names(args),
            )
        except MatchInterrupted as stop:
            data = stop.result.to_json()
            data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b, processes=True)
            report(args, stop.result, data, True, ", one process per robot")
            return 130
    data = outcome.to_json()
    data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b, processes=True)
    failures = ", ".join(f"{r} ({why} at {t} s)" for r, t, why in data["failures"]) or "none"
    extra = [("failed robot processes", failures), *message_rows(outcome.match)]
    extra += udp_rows(outcome)
    report(args, outcome.match, data, False, ", one process per robot", extra)
    return 0


def record_rate(args: argparse.Namespace) -> float:
    """The --record-rate given, or the default."""
    rate: float | None = getattr(args, "record_rate", None)
    return DEFAULT_RECORD_RATE if rate is None else rate


def traced_names(args: argparse.Namespace) -> tuple[str, ...]:
    """The robots whose trees a trace holds: the first runswift2010 team's (A before B)."""
    for label, name in (("A", args.team_a), ("B", args.team_b)):
        if name in HIERARCHY_TEAMS:
            return tuple(f"{label}{player}" for player in (1, 2, 3))
    return ()


def team_names(args: argparse.Namespace) -> dict[str, str]:
    """The team names for the record's header."""
    return {"A": args.team_a, "B": args.team_b}


def message_rows(result: MatchResult) -> list[tuple[str, str]]:
    """Table rows (label, value): each talking team's messages, as its network counted."""
    return [
        (f"team messages {label}", f"{c['sent']} sent, {c['lost']} lost, {c['read']} read")
        for label, c in sorted(result.messages.items())
        if c["sent"]
    ]


def report(
    args: argparse.Namespace,
    result: MatchResult,
    data: dict[str, Any],
    interrupted: bool,
    how: str,
    extra: list[tuple[str, str]] | None = None,
) -> None:
    """Print the result as JSON or as a table; an interrupted match says when it stopped."""
    from rich.console import Console
    from rich.table import Table

    if interrupted:
        data["interrupted"] = True
    if args.json:
        print(json.dumps(data))
        return
    table = Table(title=f"{args.team_a} (A) v {args.team_b} (B){how}", show_header=False)
    if interrupted:
        table.add_row("interrupted", f"at {result.simulated_seconds:.2f} s (Ctrl-C): so far")
    table.add_row("score", f"A {result.score['A']} : {result.score['B']} B")
    for key in ROWS:
        table.add_row(key.replace("_", " "), str(data[key]))
    for label, value in extra or []:
        table.add_row(label, value)
    Console().print(table)
