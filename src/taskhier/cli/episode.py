"""`taskhier episode`: record one taxi or four-room episode for the replay viewer.

Without a checkpoint the hand-coded controller acts (taxi's driver on Dietterich's
hierarchy, the four-room House → X ⊗ Y); with `--checkpoint` a learned policy does, and
`--learn STEPS` first learns one with MAXQ-Q and saves it there. `taskhier replay RECORD
--checkpoint F -o OUT.html` then shows the episode with the learned values as a heat map.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from taskhier.cli.fourroom import cell
from taskhier.cli.options import CHECKPOINTS, JSON_LINES, check_output, positive, seed

#: Variants of the learned policies by domain; the first is the default.
TAXI_VARIANTS = ("dry", "rainy", "fickle", "rainy-fickle", "dietterich")
FOURROOM_VARIANTS = ("concurrent-all", "concurrent-any", "concurrent-continue", "sequential")


def add(commands: Any) -> None:
    """Register the command."""
    episode = commands.add_parser(
        "episode",
        help="record one taxi or four-room episode for `taskhier replay`",
        description="Run one episode of a hand-coded or learned policy and record every step "
        "(cells, actions, rewards, execution trees) to --record FILE.jsonl; "
        "`taskhier replay FILE.jsonl -o FILE.html` shows it in a browser.",
    )
    episode.add_argument("domain", choices=("taxi", "fourroom"), help="which domain")
    episode.add_argument(
        "--variant",
        help="taxi: dry, rainy, fickle, rainy-fickle or dietterich (default: dry); fourroom "
        "with a learned policy: concurrent-all, concurrent-any, concurrent-continue or "
        "sequential (default: that of the checkpoint, or concurrent-all)",
    )
    episode.add_argument(
        "--checkpoint",
        type=Path,
        metavar="FILE.json",
        help="act on the learned values of FILE.json (a checkpoint holding a learner: a run "
        "in progress, or one --learn wrote); without it the hand-coded controller acts",
    )
    episode.add_argument(
        "--learn",
        type=positive,
        metavar="STEPS",
        help="first learn with MAXQ-Q for STEPS primitive steps and save the learner to "
        "--checkpoint FILE.json (which must not exist yet)",
    )
    episode.add_argument(
        "--start",
        nargs=2,
        type=cell,
        metavar=("X", "Y"),
        help="fourroom: start cell, 0-9 each (default: random from --seed)",
    )
    episode.add_argument(
        "--mode",
        choices=("polling", "hierarchical"),
        default="polling",
        help="execution of the hand-coded controller (default: polling); a learned policy "
        "runs as its run evaluated it",
    )
    episode.add_argument("--seed", type=seed, default=0, help="random seed, ≥ 0 (default: 0)")
    episode.add_argument(
        "--max-steps", type=positive, default=200, help="step limit of the episode (default: 200)"
    )
    episode.add_argument(
        "--record", type=Path, required=True, metavar="FILE.jsonl", help="the record to write"
    )
    episode.add_argument(
        "--trace",
        type=Path,
        metavar="FILE.jsonl",
        help="also write every tick's execution tree to FILE.jsonl (for `taskhier show`)",
    )
    episode.set_defaults(handler=run)


def _check(args: argparse.Namespace) -> None:
    """Refuse combinations that cannot apply, before any work."""
    check_output(args.record, "--record", JSON_LINES)
    check_output(args.trace, "--trace", JSON_LINES)
    if args.trace is not None and args.trace.resolve() == args.record.resolve():
        raise ValueError("--trace: must be another file than --record")
    if args.learn is not None:
        if args.checkpoint is None:
            raise ValueError("--learn: needs --checkpoint FILE.json to save the learner to")
        check_output(args.checkpoint, "--checkpoint", CHECKPOINTS)
        if args.checkpoint.exists():
            raise ValueError(f"--checkpoint {args.checkpoint}: the file exists (--learn writes it)")
    elif args.checkpoint is not None and not args.checkpoint.is_file():
        raise ValueError(f"--checkpoint {args.checkpoint}: no such checkpoint")
    known = TAXI_VARIANTS if args.domain == "taxi" else FOURROOM_VARIANTS
    if args.variant is not None and args.variant not in known:
        raise ValueError(
            f"--variant {args.variant}: not a {args.domain} variant (known: {', '.join(known)})"
        )
    if args.domain == "fourroom" and args.variant is not None and args.checkpoint is None:
        raise ValueError("--variant: the hand-coded four-room controller has no variants")
    if args.domain == "taxi" and args.start is not None:
        raise ValueError("--start: only for fourroom (a taxi episode starts from --seed)")


def run(args: argparse.Namespace) -> int:
    """Play the episode, write the record (and trace), and say where."""
    _check(args)
    from taskhier.domains.episode_play import Learned, header, play_driver
    from taskhier.domains.episode_record import Step, write_episode

    start = tuple(args.start) if args.start else None
    settings: dict[str, Any] = {"seed": args.seed, "max_steps": args.max_steps}
    policy: dict[str, Any]
    steps: list[Step]
    if args.checkpoint is not None:
        if args.learn is not None:
            variant = (
                args.variant or (TAXI_VARIANTS if args.domain == "taxi" else FOURROOM_VARIANTS)[0]
            )
            learned = Learned.train(args.domain, variant, args.learn, args.seed, args.checkpoint)
        else:
            learned = Learned.load(args.checkpoint)
            _matches(args, learned.config)
        variant = learned.config.variant
        steps = learned.play(seed=args.seed, start=start, max_steps=args.max_steps)
        policy = learned.describe()
    elif args.domain == "taxi":
        variant = args.variant or TAXI_VARIANTS[0]
        steps = play_driver(variant, seed=args.seed, mode=args.mode, max_steps=args.max_steps)
        settings["mode"] = args.mode
        policy = {"kind": "hand-coded", "hierarchy": "Root → Get, Put → Navigate(t)"}
    else:
        variant = "house"
        steps = _fourroom(args, start)
        settings.update(mode=args.mode, scheme="all")
        policy = {"kind": "hand-coded", "hierarchy": "House → X ⊗ Y"}
    write_episode(args.record, header(args.domain, variant, policy, settings), steps)
    if args.trace is not None:
        from taskhier.execution.trace import TraceWriter

        with TraceWriter(args.trace) as writer:
            for step in steps:
                if step.tree is not None:
                    writer.write(step.tree)
    earned = sum(s.reward for s in steps if s.reward is not None)
    print(
        f"{args.domain} ({variant}): {len(steps) - 1} steps, return {earned:g}; "
        f"recorded to {args.record}"
    )
    return 0


def _matches(args: argparse.Namespace, config: Any) -> None:
    """A checkpoint read back must be of the domain (and variant) asked for."""
    if config.domain != args.domain:
        raise ValueError(
            f"--checkpoint {args.checkpoint}: a checkpoint of {config.domain}, not {args.domain}"
        )
    if args.variant is not None and args.variant != config.variant:
        raise ValueError(
            f"--variant {args.variant}: the checkpoint {args.checkpoint} learned {config.variant}"
        )


def _fourroom(args: argparse.Namespace, start: Any) -> list[Any]:
    """The hand-coded House → X ⊗ Y, its rows collected as `taskhier fourroom` does."""
    from taskhier.domains.episode_play import FourroomRows
    from taskhier.domains.fourroom.run import run_episode

    rows = FourroomRows()
    result = run_episode(
        start, mode=args.mode, seed=args.seed, max_steps=args.max_steps, on_tick=rows.on_tick
    )
    return rows.finish(result.path[-1])
