"""`taskhier fourroom`: run the four-room house and print its execution trees."""

from __future__ import annotations

import argparse
import contextlib
import json
from pathlib import Path
from typing import Any

from taskhier.cli.options import JSON_LINES, check_output, integer, positive, probability, seed


def cell(text: str) -> int:
    """An argparse type: a coordinate of the 10 × 10 house."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a coordinate must be 0..9, got {text!r}") from None
    if not 0 <= value <= 9:
        raise argparse.ArgumentTypeError(f"a coordinate must be 0..9, got {value}")
    return value


def add(commands: Any) -> None:
    """Register the command."""
    four = commands.add_parser(
        "fourroom",
        help="run the four-room house (paper Fig. 3/4) and print its execution trees",
        description="Run House → X ⊗ Y in the four-room house until the robot leaves or the "
        "step limit passes. Prints the execution tree every N ticks and a summary.",
    )
    four.add_argument(
        "--start",
        nargs=2,
        type=cell,
        metavar=("X", "Y"),
        help="start cell, 0-9 each (default: random from --seed)",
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
        type=probability,
        default=0.0,
        metavar="P",
        help="probability per step of teleporting the robot to a random cell (0-1)",
    )
    four.add_argument(
        "--teleport",
        nargs=3,
        type=integer(0),
        action="append",
        default=[],
        metavar=("STEP", "X", "Y"),
        help="teleport the robot to cell (X, Y) right after step STEP, 1 ≤ STEP < "
        "--max-steps (repeatable)",
    )
    four.add_argument("--seed", type=seed, default=0, help="random seed, ≥ 0 (default: 0)")
    four.add_argument(
        "--max-steps", type=positive, default=200, help="step limit of the episode (default: 200)"
    )
    four.add_argument(
        "--every",
        type=positive,
        metavar="N",
        help="print the execution tree every N-th tick (default: 1; not with --quiet/--json)",
    )
    four.add_argument("--quiet", action="store_true", help="print no execution trees")
    four.add_argument(
        "--trace",
        type=Path,
        metavar="FILE.jsonl",
        help="record every tick's execution tree to FILE.jsonl (for `taskhier show`)",
    )
    four.add_argument(
        "--record",
        type=Path,
        metavar="FILE.jsonl",
        help="record the episode (cells, actions, rewards, trees) to FILE.jsonl, for "
        "`taskhier replay FILE.jsonl -o FILE.html`",
    )
    four.add_argument(
        "--json", action="store_true", help="print one JSON object with the result instead of text"
    )
    four.set_defaults(handler=run)


def _teleports(args: argparse.Namespace) -> dict[int, tuple[int, int]]:
    scheduled: dict[int, tuple[int, int]] = {}
    for step, x, y in args.teleport:
        if not 1 <= step < args.max_steps:
            raise ValueError(
                f"--teleport {step} {x} {y}: STEP must be from 1 to {args.max_steps - 1} "
                f"(the episode has at most --max-steps {args.max_steps} steps)"
            )
        if not (0 <= x <= 9 and 0 <= y <= 9):
            raise ValueError(f"--teleport {step} {x} {y}: X and Y must be cells 0-9")
        if step in scheduled:
            raise ValueError(f"--teleport: step {step} is given twice")
        scheduled[step] = (x, y)
    return scheduled


def run(args: argparse.Namespace) -> int:
    """Run one episode; print trees as it goes and a summary at the end."""
    if args.every is not None and (args.quiet or args.json):
        raise ValueError("--every: no trees are printed with --quiet or --json")
    every = args.every or 1
    teleports = _teleports(args)
    check_output(args.trace, "--trace", JSON_LINES)
    check_output(args.record, "--record", JSON_LINES)

    from rich.console import Console
    from rich.table import Table

    from taskhier.domains.episode_play import FourroomRows
    from taskhier.domains.fourroom.env import FourRoomEnv
    from taskhier.domains.fourroom.run import run_episode
    from taskhier.execution.trace import TickRecord, TraceWriter
    from taskhier.viz.terminal import print_tick

    console = Console()
    printing = not (args.quiet or args.json)

    writer: TraceWriter | None = TraceWriter(args.trace) if args.trace else None
    rows = FourroomRows() if args.record else None
    with writer if writer is not None else contextlib.nullcontext():

        def on_tick(record: TickRecord, env: FourRoomEnv) -> None:
            if writer is not None:
                writer.write(record)
            if rows is not None:
                rows.on_tick(record, env)
            if printing and (record.tick - 1) % every == 0:
                console.print(f"[dim]robot at {env.position}[/dim]")
                print_tick(record, console)

        result = run_episode(
            tuple(args.start) if args.start else None,
            mode=args.mode,
            scheme=args.scheme,
            perturb=args.perturb,
            seed=args.seed,
            max_steps=args.max_steps,
            teleports=teleports,
            on_tick=on_tick if (writer is not None or rows is not None or printing) else None,
        )
    if rows is not None:
        _write_record(args, rows.finish(result.path[-1]))
    if args.json:
        data = result.to_json()
        data.update(seed=args.seed, perturb=args.perturb)
        if args.trace:
            data["trace"] = str(args.trace)
        if args.record:
            data["record"] = str(args.record)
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
    if args.record:
        table.add_row("record", str(args.record))
    console.print(table)
    return 0


def _write_record(args: argparse.Namespace, steps: list[Any]) -> None:
    """Write the episode record of this run, its settings in the header."""
    from taskhier.domains.episode_play import header
    from taskhier.domains.episode_record import write_episode

    settings = {
        "mode": args.mode,
        "scheme": args.scheme,
        "perturb": args.perturb,
        "seed": args.seed,
        "max_steps": args.max_steps,
        "teleports": [list(t) for t in args.teleport],
    }
    policy = {"kind": "hand-coded", "hierarchy": "House → X ⊗ Y"}
    write_episode(args.record, header("fourroom", "house", policy, settings), steps)
