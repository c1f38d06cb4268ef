"""The `taskhier` command line: run domains, draw hierarchies, replay execution traces."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from taskhier import __version__
from taskhier.core.hierarchy import Hierarchy
from taskhier.domains.fourroom.env import FourRoomEnv
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.domains.fourroom.run import run_episode
from taskhier.domains.learning_domains import DOMAINS
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import SQUADS, TEAMS, SquadTeam, Team, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.runswift import build_hierarchy as build_runswift
from taskhier.domains.soccer.runswift.team import robot_branch
from taskhier.domains.soccer.runtime.processes import play_match_processes, udp_rows
from taskhier.domains.soccer.sim.render import render
from taskhier.domains.soccer.sim.world import World
from taskhier.domains.taxi.hierarchy import build_taxi
from taskhier.execution.trace import TickRecord, TraceWriter, read_trace
from taskhier.learning import checkpoint
from taskhier.learning.experiment import (
    METHODS,
    RunConfig,
    RunResult,
    Summary,
    result_from_json,
    save_progress,
    train,
)
from taskhier.viz.dot import hierarchy_to_dot
from taskhier.viz.plots import plot_curves
from taskhier.viz.svg import hierarchy_to_svg
from taskhier.viz.terminal import print_tick

#: Hierarchies that `taskhier graph NAME` can draw.
GRAPHS: dict[str, Callable[[], Hierarchy]] = {
    "fourroom": build_house,
    "taxi": build_taxi,
    "runswift2010": build_runswift,
}
#: Every team `taskhier soccer` can field.
TEAM_NAMES = sorted((*TEAMS, *SQUADS))


def _cell(text: str) -> int:
    value = int(text)
    if not 0 <= value <= 9:
        raise argparse.ArgumentTypeError(f"a coordinate must be 0..9, got {value}")
    return value


def _probability(text: str) -> float:
    value = float(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"a probability must be in [0, 1], got {value}")
    return value


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="taskhier",
        description="Task-hierarchies of modules with concurrent abstract actions, "
        "executed by polling or hierarchically.",
    )
    parser.add_argument("--version", action="version", version=f"taskhier {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    four = commands.add_parser(
        "fourroom",
        help="run the four-room house (paper Fig. 3/4) and print its execution trees",
        description="Run House → X ⊗ Y in the four-room house until the robot leaves or the "
        "step limit passes. Prints the execution tree every N ticks and a summary.",
    )
    four.add_argument(
        "--start",
        nargs=2,
        type=_cell,
        metavar=("X", "Y"),
        help="start cell (default: random from --seed)",
    )
    four.add_argument(
        "--mode",
        choices=("polling", "hierarchical"),
        default="polling",
        help="polling re-decides every level every tick; hierarchical lets a "
        "running child keep control until its exit (default: polling)",
    )
    four.add_argument(
        "--scheme",
        choices=("all", "any", "continue"),
        default="all",
        help="termination scheme of the House's concurrent actions (default: all)",
    )
    four.add_argument(
        "--perturb",
        type=_probability,
        default=0.0,
        metavar="P",
        help="probability per step of teleporting the robot to a random cell",
    )
    four.add_argument(
        "--teleport",
        nargs=3,
        type=int,
        action="append",
        default=[],
        metavar=("STEP", "X", "Y"),
        help="teleport the robot to (X, Y) right after step STEP (repeatable)",
    )
    four.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    four.add_argument(
        "--max-steps", type=_positive, default=200, help="step limit of the episode (default: 200)"
    )
    four.add_argument(
        "--every",
        type=_positive,
        default=1,
        metavar="N",
        help="print the execution tree every N-th tick (default: 1)",
    )
    four.add_argument("--quiet", action="store_true", help="print no execution trees")
    four.add_argument(
        "--trace",
        type=Path,
        metavar="FILE",
        help="record every tick's execution tree to FILE as JSON Lines",
    )
    four.add_argument(
        "--json", action="store_true", help="print one JSON object with the result instead of text"
    )
    four.set_defaults(handler=_run_fourroom)

    graph = commands.add_parser(
        "graph",
        help="print a hierarchy as Graphviz DOT (⊕ / ⊗ actions marked)",
        description="Print the static task-hierarchy as Graphviz DOT: modules as boxes, "
        "⊕ / ⊗ actions as diamonds, dashed edges for output→input links.",
    )
    graph.add_argument("name", choices=sorted(GRAPHS), help="which hierarchy")
    graph.add_argument(
        "--output",
        "-o",
        type=Path,
        metavar="FILE",
        help="write the DOT to FILE instead of standard output; FILE.svg draws the graph as "
        "SVG without Graphviz (for Graphviz's own layout: dot -Tsvg FILE.dot)",
    )
    graph.set_defaults(handler=_run_graph)

    show = commands.add_parser(
        "show",
        help="replay a recorded JSON Lines trace as execution trees",
        description="Print the execution trees of a trace written with --trace.",
    )
    show.add_argument("file", type=Path, help="a JSON Lines trace")
    show.add_argument(
        "--every", type=_positive, default=1, metavar="N", help="print every N-th tick (default: 1)"
    )
    show.add_argument("--tick", type=int, metavar="T", help="print only tick T")
    show.set_defaults(handler=_run_show)
    _add_learning_commands(commands)
    _add_soccer_command(commands)
    return parser


def _add_soccer_command(commands: Any) -> None:
    soccer = commands.add_parser(
        "soccer",
        help="play a simulated RoboCup SPL 2010 match (3 v 3 Nao robots)",
        description="Play a match in one process, in lockstep at 100 Hz, and print the score, "
        "falls, get-ups, penalties, wall time and the real-time factor.",
    )
    soccer.add_argument("--halves", type=_positive, default=2, help="halves (default: 2)")
    soccer.add_argument(
        "--half-seconds",
        type=float,
        default=600.0,
        help="length of a half in simulated seconds (default: 600)",
    )
    soccer.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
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
        default="polling",
        help="execution mode of the runswift2010 team's engine (default: polling)",
    )
    soccer.add_argument(
        "--trace",
        type=Path,
        metavar="FILE",
        help="write the runswift2010 team's execution trees (JSON Lines) for `taskhier tree`",
    )
    soccer.add_argument(
        "--trace-every",
        type=_positive,
        default=10,
        metavar="N",
        help="with --trace: keep every N-th 10 ms tick (default: 10)",
    )
    soccer.add_argument(
        "--ready-seconds",
        type=float,
        default=45.0,
        help="time the robots get to reach their kick-off places (default: 45)",
    )
    soccer.add_argument(
        "--set-seconds",
        type=float,
        default=5.0,
        help="time in SET before the kick-off whistle (default: 5)",
    )
    soccer.add_argument(
        "--processes",
        action="store_true",
        help="run each robot's controller and the GameController in their own processes "
        "(pyzmq lockstep; the GameController broadcasts real UDP to the robots)",
    )
    soccer.add_argument(
        "--realtime", action="store_true", help="with --processes: pace the match to wall time"
    )
    soccer.add_argument(
        "--record",
        type=Path,
        metavar="FILE",
        help="write the match log (JSON Lines: states every second, events)",
    )
    soccer.add_argument(
        "--picture",
        type=Path,
        metavar="FILE.png",
        help="write a top-down picture of the final moment",
    )
    soccer.add_argument("--json", action="store_true", help="print the result as one JSON object")
    soccer.set_defaults(handler=_run_soccer)

    tree = commands.add_parser(
        "tree",
        help="print one robot's active execution tree at a moment (paper Fig. 7)",
        description="Print the active execution tree of one robot of the runswift2010 team: "
        "the branch from the game controller down to the leg motors, with ⊗ branches. Read "
        "it from a trace written by `taskhier soccer --trace FILE`, or play a match live.",
    )
    tree.add_argument(
        "file", type=Path, nargs="?", help="a trace from `taskhier soccer --trace` (else: live)"
    )
    tree.add_argument(
        "--team", choices=sorted(SQUADS), default="runswift2010", help="the team (live)"
    )
    tree.add_argument("--robot", type=int, default=2, help="player number 1-3 (default: 2)")
    tree.add_argument("--at", type=float, metavar="SECONDS", help="the match time to show")
    tree.add_argument(
        "--every",
        type=_positive,
        metavar="N",
        help="instead of --at: show the tree every N ticks (of the trace, or live)",
    )
    tree.add_argument(
        "--seconds", type=float, default=30.0, help="live: length of the match (default: 30)"
    )
    tree.add_argument("--seed", type=int, default=0, help="live: random seed (default: 0)")
    tree.add_argument(
        "--opponent", choices=TEAM_NAMES, default="simple", help="live: team B (default: simple)"
    )
    tree.add_argument("--json", action="store_true", help="print the tree(s) as JSON")
    tree.set_defaults(handler=_run_tree)


def _add_learning_commands(commands: Any) -> None:
    learn = commands.add_parser(
        "learn",
        help="learn a hierarchy's policies (MAXQ-Q, SMDP-Q or flat Q) over seeds",
        description="Train on a domain over several seeds, evaluating the greedy policy every "
        "--eval-every primitive steps (exact mean over the start states where the domain is "
        "deterministic), and print a summary against the exact optimum.",
    )
    learn.add_argument("domain", choices=sorted(DOMAINS), help="which domain")
    learn.add_argument(
        "--variant",
        help="domain variant (taxi: "
        + ", ".join(DOMAINS["taxi"].variants)
        + "; fourroom: "
        + ", ".join(DOMAINS["fourroom"].variants)
        + "; default: the first)",
    )
    learn.add_argument(
        "--method",
        choices=METHODS,
        default="maxq",
        help="maxq (value decomposition), smdp (Q per module) or flat",
    )
    learn.add_argument(
        "--abstraction",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="use the domain's state abstraction (MAXQ; default: on)",
    )
    learn.add_argument(
        "--execution",
        choices=("polling", "strict"),
        default="polling",
        help="how the greedy policy is executed when evaluated (default: polling)",
    )
    learn.add_argument(
        "--steps", type=_positive, default=50_000, help="primitive steps per seed (default: 50000)"
    )
    learn.add_argument(
        "--seeds", type=_positive, default=1, metavar="K", help="number of seeds (default: 1)"
    )
    learn.add_argument("--seed", type=int, default=0, help="first seed (default: 0)")
    learn.add_argument(
        "--eval-every",
        type=_positive,
        default=2_000,
        metavar="N",
        help="evaluate the greedy policy every N steps (default: 2000)",
    )
    learn.add_argument("--alpha", type=float, default=0.25, help="learning rate (default: 0.25)")
    learn.add_argument(
        "--exploration",
        choices=("epsilon", "boltzmann"),
        default="epsilon",
        help="ε-greedy, or Boltzmann cooled when a subtask ends",
    )
    learn.add_argument("--epsilon", type=_probability, default=0.1, help="ε (default: 0.1)")
    learn.add_argument(
        "--temperature",
        type=float,
        default=50.0,
        help="initial Boltzmann temperature (default: 50)",
    )
    learn.add_argument(
        "--cooling",
        type=float,
        default=0.99,
        help="Boltzmann temperature factor per ended subtask (default: 0.99)",
    )
    learn.add_argument(
        "--no-all-states",
        action="store_true",
        help="MAXQ: update only the state a child started in",
    )
    learn.add_argument(
        "--checkpoint",
        type=Path,
        metavar="FILE",
        help="save progress to FILE after every evaluation and on Ctrl-C",
    )
    learn.add_argument(
        "--resume",
        action="store_true",
        help="continue from --checkpoint FILE (same configuration required)",
    )
    learn.add_argument(
        "--plot",
        type=Path,
        metavar="FILE.png",
        help="write the learning curve with its 95 %% band to FILE.png",
    )
    learn.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    learn.set_defaults(handler=_run_learn)

    solve = commands.add_parser(
        "solve",
        help="exact optimum of a domain by value iteration",
        description="Solve a domain exactly (value iteration, undiscounted) and print the "
        "optimal mean return over its start states.",
    )
    solve.add_argument("domain", choices=sorted(DOMAINS), help="which domain")
    solve.add_argument(
        "--variant",
        action="append",
        metavar="NAME",
        help="variant to solve (repeatable; default: all)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.set_defaults(handler=_run_solve)


def _run_fourroom(args: argparse.Namespace) -> int:
    console = Console()
    writer = TraceWriter(args.trace) if args.trace else None
    printing = not (args.quiet or args.json)

    def on_tick(record: TickRecord, env: FourRoomEnv) -> None:
        if writer is not None:
            writer.write(record)
        if printing and (record.tick - 1) % args.every == 0:
            console.print(f"[dim]robot at {env.position}[/dim]")
            print_tick(record, console)

    try:
        result = run_episode(
            tuple(args.start) if args.start else None,
            mode=args.mode,
            scheme=args.scheme,
            perturb=args.perturb,
            seed=args.seed,
            max_steps=args.max_steps,
            teleports={step: (x, y) for step, x, y in args.teleport},
            on_tick=on_tick if (writer is not None or printing) else None,
        )
    finally:
        if writer is not None:
            writer.close()
    if args.json:
        data = result.to_json()
        data["seed"] = args.seed
        data["perturb"] = args.perturb
        if args.trace:
            data["trace"] = str(args.trace)
        print(json.dumps(data))
        return 0
    table = Table(title="four-room house", show_header=False)
    for key, value in (
        ("escaped", "yes" if result.escaped else "no"),
        ("steps", result.steps),
        ("mode / scheme", f"{result.mode} / {result.scheme}"),
        ("start", result.start),
        ("interruptions", result.interruptions),
        ("teleports", result.teleports),
        ("hierarchy exited", "yes" if result.hierarchy_exited else "no"),
    ):
        table.add_row(key, str(value))
    if result.locked_in:
        table.add_row(
            "locked in",
            f"no move for the last {result.final_stall} ticks at "
            f"{result.path[-1]}: the running child cannot reach its exit",
        )
    if args.trace:
        table.add_row("trace", str(args.trace))
    console.print(table)
    return 0


def _run_graph(args: argparse.Namespace) -> int:
    text = hierarchy_to_dot(GRAPHS[args.name]())
    if args.output is None:
        sys.stdout.write(text)
    elif args.output.suffix == ".svg":
        args.output.write_text(hierarchy_to_svg(GRAPHS[args.name]()), encoding="utf-8")
    else:
        args.output.write_text(text, encoding="utf-8")
    return 0


def _team(name: str, *, mode: str = "polling", trace: bool = False) -> Team:
    """The team called `name`; runswift2010 built with an engine mode and tracing."""
    if name not in SQUADS:
        return TEAMS[name]
    return SquadTeam(lambda number, attack: RunswiftTeam(number, attack, mode=mode, trace=trace))


def _run_tree(args: argparse.Namespace) -> int:
    if not 1 <= args.robot <= 3:
        raise ValueError(f"--robot must be 1, 2 or 3, got {args.robot}")
    if (args.at is None) == (args.every is None):
        raise ValueError("give either --at SECONDS or --every N")
    records = _tree_records(args)
    console = Console()
    shown = 0
    for record in records:
        branch = robot_branch(record, args.robot)
        if args.json:
            print(json.dumps(branch.to_json()))
        else:
            print_tick(branch, console)
        shown += 1
    if shown == 0:
        raise ValueError(f"no execution tree at {args.at} s (the match or trace is shorter)")
    return 0


def _tree_records(args: argparse.Namespace) -> Iterator[TickRecord]:
    """The trees to show: from a trace file, or from a live match."""
    if args.file is not None:
        if args.at is not None:
            best = min(read_trace(args.file), key=lambda r: abs(r.time - args.at), default=None)
            if best is not None and abs(best.time - args.at) <= 0.5:
                yield best
            return
        yield from (r for i, r in enumerate(read_trace(args.file)) if i % args.every == 0)
        return
    kept: list[TickRecord] = []
    teams: list[RunswiftTeam] = []

    def make(number: int, attack: float) -> RunswiftTeam:
        teams.append(RunswiftTeam(number, attack, trace=True))
        return teams[-1]

    def watch(world: World) -> None:
        record = teams[0].engine.record()
        if args.at is not None:
            if abs(world.time - args.at) < 0.005:
                kept.append(record)
        elif record.tick % args.every == 0:
            kept.append(record)

    rules = MatchRules(halves=1, half_seconds=args.seconds, ready_seconds=10.0, set_seconds=2.0)
    play_match(SquadTeam(make), _team(args.opponent), rules=rules, seed=args.seed, on_tick=watch)
    yield from kept


def _run_show(args: argparse.Namespace) -> int:
    console = Console()
    for record in read_trace(args.file):
        if args.tick is not None:
            if record.tick == args.tick:
                print_tick(record, console)
        elif (record.tick - 1) % args.every == 0:
            print_tick(record, console)
    return 0


def _run_learn(args: argparse.Namespace) -> int:
    if args.resume and args.checkpoint is None:
        raise ValueError("--resume needs --checkpoint FILE")
    domain = DOMAINS[args.domain]
    args.variant = args.variant or domain.variants[0]
    domain.check(args.domain, args.variant)
    make_problem = domain.require_learnable(args.domain)
    config = RunConfig(
        domain=args.domain,
        variant=args.variant,
        method=args.method,
        abstraction=args.abstraction,
        execution=args.execution,
        steps=args.steps,
        eval_every=args.eval_every,
        alpha=args.alpha,
        exploration=args.exploration,
        epsilon=args.epsilon,
        temperature=args.temperature,
        cooling=args.cooling,
        all_states=not args.no_all_states,
    )
    seeds = list(range(args.seed, args.seed + args.seeds))
    finished: list[RunResult] = []
    current: dict[str, Any] | None = None
    if args.resume:
        saved = checkpoint.load(args.checkpoint, asdict(config))
        finished = [result_from_json(r) for r in saved.get("finished", [])]
        current = saved.get("current")
    done = {r.seed for r in finished}
    console = Console(stderr=True)
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, disable=args.json) as progress:
        task = progress.add_task(
            f"{args.method} on {args.domain}-{args.variant}", total=config.steps * len(seeds)
        )
        progress.advance(task, config.steps * len(done))
        for seed in seeds:
            if seed in done:
                continue
            resume = current if current is not None and current["seed"] == seed else None
            if resume is not None:
                progress.advance(task, int(resume["learner"]["steps"]))

            def save_now(result: RunResult, state: dict[str, Any]) -> None:
                if args.checkpoint is not None:
                    save_progress(args.checkpoint, config, finished, result, state)

            problem = make_problem(args.variant, args.abstraction)
            try:
                result = train(
                    config,
                    problem,
                    seed,
                    resume=resume,
                    on_progress=lambda n: progress.advance(task, n),
                    on_checkpoint=save_now,
                )
            except KeyboardInterrupt:
                where = f"; progress saved to {args.checkpoint}" if args.checkpoint else ""
                console.print(f"interrupted during seed {seed}{where}")
                return 130
            finished.append(result)
            if args.checkpoint is not None:
                save_progress(args.checkpoint, config, finished, None, None)
    summary = Summary(config, finished, domain.optimum(args.variant))
    data = summary.to_json()
    if args.plot is not None:
        title = f"{args.domain}-{args.variant}: {args.method}"
        plot_curves(
            {args.method: [r.curve for r in finished]},
            args.plot,
            title=title,
            optimum=summary.optimum,
        )
        data["plot"] = str(args.plot)
    if args.json:
        print(json.dumps(data))
        return 0
    table = Table(title=f"{args.method} on {args.domain}-{args.variant}", show_header=False)
    for key in (
        "optimum",
        "final_return",
        "final_return_ci95",
        "steps_to_within_0.5",
        "steps_to_within_0.1",
        "stored_values",
        "steps_per_second",
    ):
        value = data.get(key)
        table.add_row(key.replace("_", " "), "—" if value is None else f"{value:.6g}")
    table.add_row("seeds", str(len(finished)))
    Console().print(table)
    return 0


def _run_soccer(args: argparse.Namespace) -> int:
    if args.half_seconds <= 0:
        raise ValueError(f"--half-seconds must be positive, got {args.half_seconds}")
    if args.realtime and not args.processes:
        raise ValueError("--realtime needs --processes")
    rules = MatchRules(
        halves=args.halves,
        half_seconds=args.half_seconds,
        ready_seconds=args.ready_seconds,
        set_seconds=args.set_seconds,
    )
    if args.processes:
        for name in (args.team_a, args.team_b):
            if name in SQUADS:
                raise ValueError(
                    f"{name} runs its three robots in one engine, in-process; "
                    "--processes needs teams of independent robots (simple, stand)"
                )
        return _run_soccer_processes(args, rules)
    if args.trace is not None and not {args.team_a, args.team_b} & SQUADS.keys():
        raise ValueError("--trace records a runswift2010 team's execution trees: field one")
    console = Console(stderr=True)
    total = rules.halves * rules.half_seconds
    record = args.record.open("w", encoding="utf-8") if args.record else None
    trace = TraceWriter(args.trace) if args.trace is not None else None
    last: list[World] = []
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.fields[score]}"),
        TimeRemainingColumn(),
    )
    try:
        with Progress(*columns, console=console, disable=args.json) as progress:
            task = progress.add_task(f"{args.team_a} v {args.team_b}", total=total, score="")

            def show(world: World) -> None:
                if not last:
                    last.append(world)
                if world.gc.state is GameState.PLAYING and round(world.time * 100) % 50 == 0:
                    played = (world.gc.half - 1) * rules.half_seconds + (
                        rules.half_seconds - world.gc.secs_remaining
                    )
                    score = world.score()
                    progress.update(
                        task, completed=played, score=f"A {score['A']} : {score['B']} B"
                    )

            teams: list[RunswiftTeam] = []

            def make(number: int, attack: float) -> RunswiftTeam:
                teams.append(RunswiftTeam(number, attack, mode=args.mode, trace=trace is not None))
                return teams[-1]

            def squad(name: str) -> Team:
                return SquadTeam(make) if name in SQUADS else TEAMS[name]

            def tick(world: World) -> None:
                show(world)
                if trace is not None and teams and teams[0].engine.tick_no % args.trace_every == 0:
                    trace.write(teams[0].engine.record())

            result = play_match(
                squad(args.team_a),
                squad(args.team_b),
                rules=rules,
                seed=args.seed,
                record=record,
                on_tick=tick,
            )
    finally:
        if record is not None:
            record.close()
        if trace is not None:
            trace.close()
    data = result.to_json()
    data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b)
    if args.picture is not None and last:
        render(last[0], args.picture)
        data["picture"] = str(args.picture)
    if args.json:
        print(json.dumps(data))
        return 0
    table = Table(title=f"{args.team_a} (A) v {args.team_b} (B)", show_header=False)
    table.add_row("score", f"A {result.score['A']} : {result.score['B']} B")
    for key in (
        "falls",
        "getups",
        "penalties",
        "outs",
        "clipped_joint_commands",
        "simulated_seconds",
        "wall_seconds",
        "realtime_factor",
    ):
        table.add_row(key.replace("_", " "), str(data[key]))
    Console().print(table)
    return 0


def _run_soccer_processes(args: argparse.Namespace, rules: MatchRules) -> int:
    record = args.record.open("w", encoding="utf-8") if args.record else None
    try:
        outcome = play_match_processes(
            args.team_a,
            args.team_b,
            rules=rules,
            seed=args.seed,
            record=record,
            realtime=args.realtime,
        )
    finally:
        if record is not None:
            record.close()
    data = outcome.to_json()
    data.update(seed=args.seed, team_a=args.team_a, team_b=args.team_b, processes=True)
    if args.json:
        print(json.dumps(data))
        return 0
    table = Table(
        title=f"{args.team_a} (A) v {args.team_b} (B), one process per robot", show_header=False
    )
    score = outcome.match.score
    table.add_row("score", f"A {score['A']} : {score['B']} B")
    for key in (
        "falls",
        "getups",
        "penalties",
        "outs",
        "simulated_seconds",
        "wall_seconds",
        "realtime_factor",
    ):
        table.add_row(key.replace("_", " "), str(data[key]))
    table.add_row(
        "failed robot processes",
        ", ".join(f"{r} ({why} at {t} s)" for r, t, why in data["failures"]) or "none",
    )
    for label, value in udp_rows(outcome):
        table.add_row(label, value)
    Console().print(table)
    return 0


def _run_solve(args: argparse.Namespace) -> int:
    domain = DOMAINS[args.domain]
    names = args.variant or list(domain.variants)
    results: dict[str, dict[str, Any]] = {}
    for name in names:
        domain.check(args.domain, name)
        results[name] = {"optimal_mean_return": domain.optimum(name), "note": domain.notes(name)}
    if args.json:
        print(json.dumps({"domain": args.domain, "variants": results}))
        return 0
    table = Table(title=f"exact optima: {args.domain}")
    table.add_column("variant")
    table.add_column("optimal mean return", justify="right")
    table.add_column("note")
    for name, result in results.items():
        table.add_row(name, f"{result['optimal_mean_return']:.4f}", result["note"])
    Console().print(table)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status: int = args.handler(args)
    except (ValueError, OSError, checkpoint.CheckpointError) as error:
        print(f"taskhier {args.command}: error: {error}", file=sys.stderr)
        return 2
    return status
