"""Learning curves over seeds with 95 % confidence bands (matplotlib, written to PNG)."""

from __future__ import annotations

import argparse
import json
import math
import statistics
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

Curve = Sequence[tuple[int, float]]


def band(curves: Sequence[Curve]) -> tuple[list[int], list[float], list[float]]:
    """Steps, mean and 95 % half-width at the evaluation points all curves share."""
    common = sorted(set.intersection(*(set(s for s, _ in c) for c in curves))) if curves else []
    by_seed = [dict(c) for c in curves]
    means, halves = [], []
    for step in common:
        values = [d[step] for d in by_seed]
        means.append(statistics.fmean(values))
        spread = statistics.stdev(values) if len(values) > 1 else 0.0
        halves.append(1.96 * spread / math.sqrt(len(values)))
    return common, means, halves


def plot_curves(
    series: Mapping[str, Sequence[Curve]],
    path: str | Path,
    *,
    title: str,
    optimum: float | None = None,
    ylim: tuple[float, float] | None = None,
    references: dict[str, float] | None = None,
) -> Path:
    """One line per label (mean over seeds) with its band; a dashed line at the optimum, and
    a dotted one at each of `references` (label → value), e.g. a structure's own best."""
    figure, axes = plt.subplots(figsize=(7, 4.2))
    for label, curves in series.items():
        steps, means, halves = band(curves)
        if not steps:
            continue
        line = axes.plot(steps, means, label=f"{label} ({len(curves)} seeds)")[0]
        low = [m - h for m, h in zip(means, halves, strict=True)]
        high = [m + h for m, h in zip(means, halves, strict=True)]
        axes.fill_between(steps, low, high, color=line.get_color(), alpha=0.2)
    if optimum is not None:
        axes.axhline(
            optimum,
            color="black",
            linestyle="--",
            linewidth=1,
            label=f"exact optimum {optimum:.2f}",
        )
    for label, value in (references or {}).items():
        axes.axhline(value, color="grey", linestyle=":", linewidth=1, label=f"{label} {value:.2f}")
    axes.set_xlabel("primitive steps")
    axes.set_ylabel("greedy mean return")
    axes.set_title(title)
    if ylim is not None:
        axes.set_ylim(*ylim)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    figure.tight_layout()
    target = Path(path)
    figure.savefig(target, dpi=110)
    plt.close(figure)
    return target


def add_plot_options(parser: argparse.ArgumentParser, what: str) -> None:
    """`--plot FILE.png` (write `what`) and `--replot REPORT` (draw a saved --json report)."""
    parser.add_argument("--plot", help=f"write {what} to this PNG")
    parser.add_argument("--replot", metavar="REPORT", help="plot a saved --json report, no run")


def replot_if_asked(
    parser: argparse.ArgumentParser,
    args: argparse.Namespace,
    draw: Callable[[dict[str, Any], str], object],
) -> bool:
    """Draw the report named by `--replot` into `--plot`; True when that is all to do."""
    if not args.replot:
        return False
    if not args.plot:
        parser.error("--replot needs --plot FILE.png")
    with open(args.replot) as saved:
        draw(json.load(saved), args.plot)
    return True
