"""The command line of the learned kick decision: train it (``taskhier learn
soccer-striker``, or ``python -m taskhier.domains.soccer.learned train``) and distil its tree.

``train`` takes the options of ``taskhier learn`` that apply: ``--steps`` (simulator ticks,
10 ms each), ``--seed``, ``--alpha``, ``--epsilon``, ``--checkpoint FILE.json`` (saved every
``--save-every`` episodes and at the end or on Ctrl-C; ``--resume`` continues it, ``--force``
replaces it) and ``--json``. ``distil CHECKPOINT`` prints the tree in the text form and
writes it with ``--out FILE.txt``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from taskhier.domains.soccer.learned.training import KickLearner, train

DEFAULT_STEPS = 200_000


def summary(learner: KickLearner, last: int = 100) -> dict[str, Any]:
    """Training figures: episodes, ticks, decisions, the cells learned, and the last
    ``last`` episodes' kick and success rates and median duration."""
    recent = learner.episodes[-last:]
    seconds = sorted(e["seconds"] for e in recent)
    return {
        "episodes": len(learner.episodes),
        "ticks": learner.ticks,
        "simulated_seconds": round(learner.ticks * 0.01, 1),
        "decisions": learner.decisions,
        "cells": len(learner.values),
        "values": sum(sum(1 for n in v if n) for v in learner.visits.values()),
        "recent_episodes": len(recent),
        "recent_kick_rate": _rate(e["kicked"] for e in recent),
        "recent_success_rate": _rate(e["success"] for e in recent),
        "recent_median_seconds": seconds[len(seconds) // 2] if seconds else None,
    }


def _rate(flags: Any) -> float | None:
    values = list(flags)
    return round(sum(values) / len(values), 3) if values else None


def learn(args: argparse.Namespace) -> int:
    """Train (``args``: steps, seed, alpha, epsilon, checkpoint, resume, force, json, and
    optionally method, kick_prior, save_every: the options of ``taskhier learn`` or of
    ``train``), with a progress bar unless ``--json``; print the summary."""
    from rich.progress import Progress

    unsupported = {
        "--seeds": getattr(args, "seeds", 1) != 1,
        "--workers": getattr(args, "workers", None) not in (None, 1),
        "--ray": getattr(args, "ray", None) is not None,
        "--plot": getattr(args, "plot", None) is not None,
    }
    for option, given in unsupported.items():
        if given:
            raise ValueError(f"{option} does not apply to soccer-striker (one seed, one process)")
    method = getattr(args, "method", "smdp")
    if method != "smdp":
        raise ValueError(
            f"--method {method}: soccer-striker learns with SMDP-Q: give --method smdp"
        )
    alpha = 0.05 if args.alpha is None else args.alpha
    epsilon = 0.005 if args.epsilon is None else args.epsilon
    kick_prior = getattr(args, "kick_prior", -3.0)
    path: Path | None = args.checkpoint
    if path is not None and path.exists() and not (args.resume or args.force):
        raise ValueError(
            f"--checkpoint {path}: the file exists; give --resume to continue it or --force "
            "to replace it"
        )
    if args.resume:
        if path is None or not path.exists():
            raise ValueError(f"--resume: {path}: no such checkpoint")
        learner = KickLearner.load(path)
    else:
        learner = KickLearner(alpha=alpha, epsilon=epsilon, seed=args.seed, kick_prior=kick_prior)
    every = getattr(args, "save_every", 50)
    with Progress(disable=args.json, transient=True) as bar:
        task = bar.add_task("soccer-striker: simulator ticks", total=args.steps)
        bar.update(task, completed=min(learner.ticks, args.steps))

        def on_episode(now: KickLearner, _: dict[str, Any]) -> None:
            bar.update(task, completed=min(now.ticks, args.steps))
            if path is not None and len(now.episodes) % every == 0:
                now.save(path)

        try:
            train(learner, args.steps, on_episode=on_episode)
        except KeyboardInterrupt:
            if path is not None:
                learner.save(path)
            print(
                f"interrupted after {len(learner.episodes)} episodes"
                + (f"; saved to {path}" if path else ""),
                file=sys.stderr,
            )
            return 130
    if path is not None:
        learner.save(path)
    out = summary(learner)
    out["checkpoint"] = None if path is None else str(path)
    if args.json:
        print(json.dumps(out))
    else:
        for key, value in out.items():
            print(f"{key:24s} {value}")
    return 0


def distil_command(args: argparse.Namespace) -> int:
    """Distil the tree of a checkpoint, print it (and its agreement), write it if asked."""
    from taskhier.domains.soccer.learned.distil import distil_kick

    learner = KickLearner.load(args.checkpoint)
    result = distil_kick(learner, max_depth=args.max_depth)
    text = str(result.tree)
    if args.out is not None:
        args.out.write_text(text + "\n")
    if args.json:
        print(
            json.dumps(
                {
                    "tree": text,
                    "agreement": result.agreement,
                    "train_agreement": result.train_agreement,
                    "leaves": result.n_leaves,
                    "depth": result.depth,
                    "samples": result.n_train + result.n_test,
                }
            )
        )
    else:
        print(f"# {result}")
        print(text)
    return 0


def add_train_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``train`` options (the names ``taskhier learn`` uses)."""
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS, help="simulator ticks")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--method", choices=("smdp",), default="smdp")
    parser.add_argument("--alpha", type=float, default=0.05, help="the learning rate's floor")
    parser.add_argument("--epsilon", type=float, default=0.005)
    parser.add_argument("--kick-prior", type=float, default=-3.0, help="kicks' initial value")
    parser.add_argument("--checkpoint", type=Path, metavar="FILE.json")
    parser.add_argument("--save-every", type=int, default=50, metavar="EPISODES")
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--force", action="store_true")
    parser.add_argument("--json", action="store_true")


def main(argv: list[str] | None = None) -> int:
    """``train`` or ``distil``."""
    parser = argparse.ArgumentParser(prog="python -m taskhier.domains.soccer.learned")
    commands = parser.add_subparsers(dest="command", required=True)
    add_train_arguments(commands.add_parser("train", help="learn the kick decision"))
    tree = commands.add_parser("distil", help="distil a decision tree from a checkpoint")
    tree.add_argument("checkpoint", type=Path)
    tree.add_argument("--max-depth", type=int, default=5)
    tree.add_argument("--out", type=Path, metavar="FILE.txt")
    tree.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    try:
        return learn(args) if args.command == "train" else distil_command(args)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
