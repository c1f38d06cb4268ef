"""`taskhier replay`: a record as one self-contained HTML page that replays it in a browser.

The record's first line names its format: a match record (`taskhier soccer --record`) gives
the soccer field; an episode record (four-room, taxi) the grid viewer. The page needs no
network: open it from disk in any browser."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from taskhier.cli.options import check_output

#: The formats `replay` knows, as their header's "format" names them.
MATCH = "taskhier-match-record"
EPISODE = "taskhier-episode-record"
FORMATS = (MATCH, EPISODE)


def add(commands: Any) -> None:
    """Register the command."""
    replay = commands.add_parser(
        "replay",
        help="write a match or episode record as one HTML page that replays it in a browser",
        description="Write RECORD as one self-contained HTML file (no network needed): a match "
        "record from `taskhier soccer --record` shows the field, the robots (team colour, "
        "number, heading, fallen / getting-up / penalised), the ball, each robot's belief "
        "against the truth (a toggle), the game state, score and clock; an episode record "
        "(four-room, taxi) shows the grid. Play, pause, speed, a scrubber, and the keys "
        "Space, ←/→ (Shift: ×10), PageUp/PageDown, Home/End. With --trace, clicking a robot "
        "shows its execution tree at that moment and its task graph with the active path.",
    )
    replay.add_argument("record", type=Path, metavar="RECORD", help="the record (.jsonl)")
    replay.add_argument(
        "--trace",
        type=Path,
        metavar="TREES",
        help="execution trees to show per robot or step (`taskhier soccer --trace`)",
    )
    replay.add_argument(
        "--checkpoint",
        type=Path,
        metavar="FILE",
        help="episode records: learned values to show as a heat map (`taskhier learn`)",
    )
    replay.add_argument(
        "--output", "-o", type=Path, required=True, metavar="OUT.html", help="the page to write"
    )
    replay.set_defaults(handler=run)


def record_format(path: Path) -> str:
    """The "format" named by the header (line 1) of the record at `path`; a file that is
    not a taskhier record is a ValueError naming it and the formats known."""
    known = ", ".join(FORMATS)
    with path.open("rb") as handle:
        first = handle.readline()
    try:
        header = json.loads(first.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise ValueError(
            f"{path}: line 1 is not a JSON header; expected a record of format {known}"
        ) from None
    name = header.get("format") if isinstance(header, dict) else None
    if name not in FORMATS:
        raise ValueError(f"{path}: format {name!r} is not one replay knows ({known})")
    return str(name)


def run(args: argparse.Namespace) -> int:
    """Write the page and say where it is."""
    check_output(args.output, "--output", (".html", ".htm"))
    kind = record_format(args.record)
    if args.trace is not None and not args.trace.is_file():
        raise ValueError(f"--trace {args.trace}: no such file")
    if kind == MATCH:
        if args.checkpoint is not None:
            raise ValueError("--checkpoint: applies to episode records only, not a match record")
        from taskhier.viewer.soccer import match_page

        text = match_page(args.record, args.trace)
    else:
        from taskhier.viewer.grid import episode_page

        text = episode_page(args.record, args.trace, args.checkpoint)
    args.output.write_text(text, encoding="utf-8")
    size = args.output.stat().st_size
    print(f"wrote {args.output} ({size / 1e6:.2f} MB): open it in a browser")
    return 0
