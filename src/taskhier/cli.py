"""The `taskhier` command line: run domains, draw hierarchies, replay execution traces."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from rich.console import Console
from rich.table import Table

from taskhier import __version__
from taskhier.core.hierarchy import Hierarchy
from taskhier.domains.fourroom.env import FourRoomEnv
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.domains.fourroom.run import run_episode
from taskhier.execution.trace import TickRecord, TraceWriter, read_trace
from taskhier.viz.dot import hierarchy_to_dot
from taskhier.viz.terminal import print_tick

#: Hierarchies that `taskhier graph NAME` can draw.
GRAPHS: dict[str, Callable[[], Hierarchy]] = {"fourroom": build_house}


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
        help="write the DOT to FILE instead of standard output",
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
    return parser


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
    if args.output:
        args.output.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


def _run_show(args: argparse.Namespace) -> int:
    console = Console()
    for record in read_trace(args.file):
        if args.tick is not None:
            if record.tick == args.tick:
                print_tick(record, console)
        elif (record.tick - 1) % args.every == 0:
            print_tick(record, console)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status: int = args.handler(args)
    except (ValueError, OSError) as error:
        print(f"taskhier {args.command}: error: {error}", file=sys.stderr)
        return 2
    return status
