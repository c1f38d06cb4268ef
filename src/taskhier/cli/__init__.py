"""The `taskhier` command line: run domains, draw hierarchies, replay execution traces.

One module per command; each registers its parser and imports what its work needs only when
it runs, so `taskhier --help` and `--version` start without matplotlib, the simulator or
scikit-learn. Bad input is an error naming the option or file (exit status 2, no
traceback); Ctrl-C stops cleanly with whatever result exists (exit status 130).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from taskhier import __version__
from taskhier.cli import (
    episode,
    fourroom,
    graph,
    learn,
    monitor,
    replay,
    show,
    soccer,
    solve,
    tree,
)
from taskhier.parallel import JobError, ParallelError

#: Exit status after Ctrl-C (128 + SIGINT), as shells report it.
INTERRUPTED = 130
#: Exit status of a command refused for bad input.
USAGE = 2
#: Exit status when the work itself failed (in a worker, with its traceback shown).
FAILED = 1


def _refusals() -> tuple[type[Exception], ...]:
    """The errors that mean bad input: a checkpoint error can only have been raised once
    its module is loaded, so it is looked up, never imported (which would load numpy)."""
    checkpoint = sys.modules.get("taskhier.learning.checkpoint")
    loaded = (checkpoint.CheckpointError,) if checkpoint is not None else ()
    return (ValueError, ParallelError, *loaded)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command (cheap: nothing heavy is imported)."""
    parser = argparse.ArgumentParser(
        prog="taskhier",
        description="Task-hierarchies of modules with concurrent abstract actions, "
        "executed by polling or hierarchically. `taskhier COMMAND --help` explains each "
        "command.",
    )
    parser.add_argument("--version", action="version", version=f"taskhier {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in (fourroom, episode, graph, show, learn, solve, soccer, tree, replay, monitor):
        command.add(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        status: int = args.handler(args)
    except OSError as error:  # a file that cannot be read or written: name it plainly
        what = error.strerror or str(error)
        where = f"{error.filename}: " if error.filename else ""
        print(f"taskhier {args.command}: error: {where}{what.lower()}", file=sys.stderr)
        return USAGE
    except JobError as error:
        print(f"taskhier {args.command}: error: {error}", file=sys.stderr)
        return FAILED
    except _refusals() as error:
        print(f"taskhier {args.command}: error: {error}", file=sys.stderr)
        return USAGE
    except KeyboardInterrupt:
        print("taskhier: interrupted", file=sys.stderr)
        return INTERRUPTED
    return status
