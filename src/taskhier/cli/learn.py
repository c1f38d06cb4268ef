"""`taskhier learn`: learn a hierarchy's policies over seeds, with checkpoints that lose
nothing (an existing one is never overwritten by accident, a resumed one is checked in full
and must be of the same run, seeds included)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from taskhier.cli.domains import VARIANTS
from taskhier.cli.options import (
    CHECKPOINTS,
    PICTURES,
    check_output,
    number,
    positive,
    probability,
    refuse,
    seed,
)

if TYPE_CHECKING:
    from taskhier.learning.experiment import RunConfig, RunResult, SavedRun
    from taskhier.learning.problem import Problem

METHODS = ("maxq", "smdp", "flat")
#: The defaults of the options that apply to one method, schedule or exploration only.
DEFAULTS = {
    "epsilon": 0.1,
    "temperature": 50.0,
    "cooling": 0.99,
    "decay_visits": 10.0,
    "alpha_min": 0.0,
}


def add(commands: Any) -> None:
    """Register the command."""
    learn = commands.add_parser(
        "learn",
        help="learn a hierarchy's policies (MAXQ-Q, SMDP-Q or flat Q) over seeds",
        description="Train on a domain over several seeds, evaluating the greedy policy every "
        "--eval-every primitive steps (exact mean over the start states where the domain is "
        "deterministic), and print a summary against the exact optimum (and, for the "
        "four-room house, the best its hierarchy can do).",
    )
    learn.add_argument("domain", choices=sorted(VARIANTS), help="which domain")
    learn.add_argument(
        "--variant",
        help="domain variant (taxi: "
        + ", ".join(VARIANTS["taxi"])
        + "; fourroom: "
        + ", ".join(VARIANTS["fourroom"])
        + "; default: the first)",
    )
    learn.add_argument(
        "--method",
        choices=METHODS,
        default=None,
        help="maxq (value decomposition), smdp (Q per module) or flat (default: maxq; smdp "
        "for soccer-striker, the only method it learns with)",
    )
    learn.add_argument(
        "--abstraction",
        action=argparse.BooleanOptionalAction,
        help="use the domain's state abstraction (maxq only; default: on)",
    )
    learn.add_argument(
        "--execution",
        choices=("polling", "strict"),
        default="polling",
        help="how the greedy policy is executed when evaluated (default: polling)",
    )
    learn.add_argument(
        "--steps", type=positive, default=50_000, help="primitive steps per seed (default: 50000)"
    )
    learn.add_argument(
        "--seeds", type=positive, default=1, metavar="K", help="number of seeds (default: 1)"
    )
    learn.add_argument("--seed", type=seed, default=0, help="first seed, ≥ 0 (default: 0)")
    learn.add_argument(
        "--workers",
        type=positive,
        metavar="N",
        help="train N seeds at once in local processes (default: 1, one after another); with "
        "--ray, the most seeds in flight (default: as many as the cluster takes). Results are "
        "those of a serial run; checkpoints are then saved as each seed finishes",
    )
    learn.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="train the seeds as tasks on a Ray cluster: local (start one here for this run), "
        "auto (the one `ray start` runs here), HOST:PORT of a head, or ray://HOST:PORT "
        "(Ray Client); needs pip install 'taskhier[ray]'",
    )
    learn.add_argument(
        "--eval-every",
        type=positive,
        default=2_000,
        metavar="N",
        help="evaluate the greedy policy every N steps (default: 2000)",
    )
    learn.add_argument(
        "--alpha",
        type=number(maximum=1.0, above=0.0),
        help="learning rate in (0, 1]: the constant rate, or α in α·k/(k+n−1) for an "
        "entry's n-th update (default: 0.25 constant, 1 visits); an entry's first update "
        "always sets it to its target",
    )
    learn.add_argument(
        "--schedule",
        choices=("constant", "visits"),
        default="visits",
        help="learning rate per entry: constant, or decreasing with the entry's visits "
        "(default: visits)",
    )
    learn.add_argument(
        "--decay-visits",
        type=number(above=0.0),
        metavar="K",
        help="visits schedule: k in α·k/(k+n−1), > 0 (default: 10)",
    )
    learn.add_argument(
        "--alpha-min",
        type=number(minimum=0.0, maximum=1.0),
        metavar="RATE",
        help="visits schedule: the rate never falls below RATE, in [0, --alpha] (default: 0)",
    )
    learn.add_argument(
        "--exploration",
        choices=("epsilon", "boltzmann"),
        default="epsilon",
        help="ε-greedy, or Boltzmann cooled when a subtask ends (default: epsilon)",
    )
    learn.add_argument(
        "--epsilon", type=probability, help="ε of ε-greedy, in [0, 1] (default: 0.1)"
    )
    learn.add_argument(
        "--temperature",
        type=number(above=0.0),
        help="initial Boltzmann temperature, > 0 (default: 50)",
    )
    learn.add_argument(
        "--cooling",
        type=number(maximum=1.0, above=0.0),
        help="Boltzmann temperature factor per ended subtask, in (0, 1] (default: 0.99)",
    )
    learn.add_argument(
        "--no-all-states",
        action="store_true",
        default=None,
        help="maxq: update only the state a child started in",
    )
    learn.add_argument(
        "--checkpoint",
        type=Path,
        metavar="FILE.json",
        help="save progress to FILE.json after every evaluation and on Ctrl-C; an existing "
        "FILE.json is continued with --resume or replaced with --force, never overwritten "
        "otherwise",
    )
    learn.add_argument(
        "--resume",
        action="store_true",
        default=None,
        help="continue from --checkpoint FILE.json (same configuration and seeds required)",
    )
    learn.add_argument(
        "--force",
        action="store_true",
        default=None,
        help="start afresh, replacing an existing --checkpoint FILE.json",
    )
    learn.add_argument(
        "--plot",
        type=Path,
        metavar="FILE.png",
        help="write the learning curve with its 95 %% band to FILE.png (or .svg, .pdf)",
    )
    learn.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    learn.set_defaults(handler=run)


def _check(args: argparse.Namespace) -> None:
    """Refuse options that do not apply, and checkpoints that would be lost."""
    boltzmann = args.exploration == "boltzmann"
    refuse(args, boltzmann, "applies to --exploration boltzmann only", "--temperature", "--cooling")
    refuse(args, not boltzmann, "applies to --exploration epsilon only", "--epsilon")
    visits = args.schedule == "visits"
    refuse(args, visits, "applies to --schedule visits only", "--decay-visits", "--alpha-min")
    refuse(args, args.method == "maxq", "applies to --method maxq only", "--no-all-states")
    refuse(args, args.method != "flat", "does not apply to --method flat", "--abstraction")
    refuse(args, args.checkpoint is not None, "needs --checkpoint FILE.json", "--resume", "--force")
    if args.checkpoint is None:
        return
    if args.resume and args.force:
        raise ValueError("--resume continues the checkpoint, --force replaces it: give one")
    check_output(args.checkpoint, "--checkpoint", CHECKPOINTS)
    if args.resume and not args.checkpoint.exists():
        raise ValueError(f"--resume: {args.checkpoint}: no such checkpoint")
    if args.checkpoint.exists() and not (args.resume or args.force):
        raise ValueError(
            f"--checkpoint {args.checkpoint}: the file exists; give --resume to continue it "
            "or --force to replace it"
        )


def run(args: argparse.Namespace) -> int:
    """Train every seed (resuming a checkpoint if asked), then print the summary."""
    if args.domain == "soccer-striker":  # simulator-backed: one seed, its own trainer
        from taskhier.domains.soccer.learned.cli import learn as learn_soccer

        args.method = args.method or "smdp"
        return learn_soccer(args)
    args.method = args.method or "maxq"
    _check(args)
    check_output(args.plot, "--plot", PICTURES)
    from taskhier.domains.learning_domains import DOMAINS

    domain = DOMAINS[args.domain]
    variant = args.variant or domain.variants[0]
    domain.check(args.domain, variant)
    make_problem = domain.require_learnable(args.domain)

    from rich.console import Console
    from rich.table import Table

    from taskhier.learning.experiment import RunConfig, SavedRun, Summary, load_progress

    visits = args.schedule == "visits"
    config = RunConfig(
        domain=args.domain,
        variant=variant,
        method=args.method,
        abstraction=args.abstraction is not False,
        execution=args.execution,
        steps=args.steps,
        eval_every=args.eval_every,
        alpha=args.alpha if args.alpha is not None else (1.0 if visits else 0.25),
        schedule=args.schedule,
        decay_visits=DEFAULTS["decay_visits"] if args.decay_visits is None else args.decay_visits,
        alpha_min=DEFAULTS["alpha_min"] if args.alpha_min is None else args.alpha_min,
        exploration=args.exploration,
        epsilon=DEFAULTS["epsilon"] if args.epsilon is None else args.epsilon,
        temperature=DEFAULTS["temperature"] if args.temperature is None else args.temperature,
        cooling=DEFAULTS["cooling"] if args.cooling is None else args.cooling,
        all_states=not args.no_all_states,
    )
    seeds = list(range(args.seed, args.seed + args.seeds))
    saved = load_progress(args.checkpoint, config, seeds) if args.resume else SavedRun([], None)
    finished: list[RunResult] = list(saved.finished)
    if (args.workers or 1) > 1 or args.ray is not None:
        completed = _train_parallel(args, config, seeds, saved, finished)
    else:
        completed = _train_serial(args, config, seeds, saved, finished, make_problem)
    if not completed:
        return 130
    summary = Summary(config, finished, domain.optimum(variant), _hierarchy_best(args, variant))
    data = summary.to_json()
    if args.plot is not None:
        from taskhier.viz.plots import plot_curves

        plot_curves(
            {args.method: [r.curve for r in finished]},
            args.plot,
            title=f"{args.domain}-{variant}: {args.method}",
            optimum=summary.optimum,
        )
        data["plot"] = str(args.plot)
    if args.json:
        print(json.dumps(data))
        return 0
    table = Table(title=f"{args.method} on {args.domain}-{variant}", show_header=False)
    for key in (
        "optimum",
        "hierarchy_optimum",
        "final_return",
        "final_return_ci95",
        "steps_to_within_0.5",
        "steps_to_within_0.1",
        "steps_to_within_0.1_of_hierarchy",
        "stored_values",
        "steps_per_second",
    ):
        if key in data:
            value = data[key]
            table.add_row(key.replace("_", " "), "—" if value is None else f"{value:.6g}")
    table.add_row("seeds", str(len(finished)))
    Console().print(table)
    return 0


def _train_serial(
    args: argparse.Namespace,
    config: RunConfig,
    seeds: list[int],
    saved: SavedRun,
    finished: list[RunResult],
    make_problem: Callable[[str, bool], Problem],
) -> bool:
    """Train the seeds not yet `finished` one after another, adding them to it, with a bar of
    steps and a checkpoint after every evaluation; False when interrupted (said, and saved)."""
    from rich.progress import MofNCompleteColumn

    from taskhier.cli.progress import Bar
    from taskhier.learning.experiment import save_progress, train

    done = {r.seed: config.steps for r in finished}
    with Bar(
        f"{args.method} on {args.domain}-{config.variant}",
        config.steps * len(seeds),
        hidden=args.json,
        columns=(MofNCompleteColumn(),),
    ) as bar:
        bar.set(sum(done.values()))
        for run_seed in seeds:
            if run_seed in done:
                continue
            current = saved.current
            resume = current if current is not None and current["seed"] == run_seed else None
            done[run_seed] = int(resume["learner"]["steps"]) if resume is not None else 0

            def advance(steps: int, run_seed: int = run_seed) -> None:
                done[run_seed] = min(config.steps, done[run_seed] + steps)
                bar.set(sum(done.values()))

            def save_now(result: RunResult, state: dict[str, Any]) -> None:
                if args.checkpoint is not None:
                    save_progress(args.checkpoint, config, finished, result, state, seeds=seeds)

            try:
                result = train(
                    config,
                    make_problem(config.variant, config.abstraction),
                    run_seed,
                    resume=resume,
                    on_progress=advance,
                    on_checkpoint=save_now,
                )
            except KeyboardInterrupt as stop:
                print(
                    f"taskhier learn: interrupted during seed {run_seed}{_where(stop, args)}",
                    file=sys.stderr,
                )
                return False
            finished.append(result)
            if args.checkpoint is not None:
                save_progress(args.checkpoint, config, finished, None, None, seeds=seeds)
        bar.finish()
    return True


def _where(stop: KeyboardInterrupt, args: argparse.Namespace) -> str:
    """Where a Ctrl-C came and what was saved, as the interruption message ends."""
    from taskhier.learning.interrupts import Interrupted

    if not isinstance(stop, Interrupted):
        return ""
    if stop.moment == "episode":
        moment = f" in an episode at step {stop.steps}, which ended first"
    else:
        moment = f" in the {stop.moment} at step {stop.steps}, which --resume makes again"
    if args.checkpoint is None:
        return moment
    if not stop.saved:
        return f"{moment}; not saved (Ctrl-C twice in an episode): {args.checkpoint} is as before"
    return f"{moment}; progress saved to {args.checkpoint}"


@dataclass(frozen=True)
class SeedJob:
    """One seed to train in a worker: the run's configuration and, when a checkpoint holds
    this seed half-trained, its saved state."""

    config: RunConfig = field(repr=False)
    seed: int
    resume: dict[str, Any] | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        return f"seed {self.seed}"


def train_seed(job: SeedJob) -> RunResult:
    """Train one seed from scratch or from its saved state (run in a worker process)."""
    from taskhier.domains.learning_domains import DOMAINS
    from taskhier.learning.experiment import train

    config = job.config
    make_problem = DOMAINS[config.domain].require_learnable(config.domain)
    return train(
        config, make_problem(config.variant, config.abstraction), job.seed, resume=job.resume
    )


def _train_parallel(
    args: argparse.Namespace,
    config: RunConfig,
    seeds: list[int],
    saved: SavedRun,
    finished: list[RunResult],
) -> bool:
    """Train the seeds not yet `finished` in --workers processes or on --ray, adding them to
    it in seed order, with a bar of seeds done and a checkpoint as each seed finishes;
    False when interrupted (said, with the finished seeds saved)."""
    from taskhier.learning.experiment import RunResult, save_progress
    from taskhier.parallel import run_seeds

    current = saved.current
    jobs = [
        SeedJob(config, s, current if current is not None and current["seed"] == s else None)
        for s in seeds
        if s not in {r.seed for r in finished}
    ]
    # A seed saved half-trained stays in the checkpoint until it finishes.
    pending = None
    if current is not None:
        pending = RunResult(
            seed=int(current["seed"]),
            curve=[(int(p[0]), float(p[1])) for p in current["curve"]],
            stored={k: int(v) for k, v in current["stored"].items()},
            train_seconds=float(current["train_seconds"]),
            steps=int(current["steps"]),
        )

    def write() -> None:
        if args.checkpoint is not None:
            state = None if pending is None or current is None else current["learner"]
            save_progress(args.checkpoint, config, finished, pending, state, seeds=seeds)

    def save(index: int, result: RunResult) -> None:
        nonlocal pending
        finished.append(result)
        if pending is not None and pending.seed == result.seed:
            pending = None
        write()

    label = f"{args.method} on {args.domain}-{config.variant}: seeds"
    try:
        run_seeds(
            train_seed,
            jobs,
            workers=args.workers,
            ray=args.ray,
            progress=None if args.json else label,
            on_done=save,
        )
    except KeyboardInterrupt:
        # The interrupt may have cut the last seed's save short: write what the message says.
        write()
        where = f", saved to {args.checkpoint}" if args.checkpoint else ""
        print(
            f"taskhier learn: interrupted with {len(finished)} of {len(seeds)} seeds "
            f"finished{where}",
            file=sys.stderr,
        )
        return False
    finished.sort(key=lambda r: seeds.index(r.seed))
    return True


def _hierarchy_best(args: argparse.Namespace, variant: str) -> float | None:
    """The best the hierarchy can do where its structure keeps it below the optimum: a
    four-room hierarchy (flat Q can reach the joint-move optimum), or the taxi executed
    strictly (a fickle passenger can change the destination while Navigate is locked in)."""
    if args.method == "flat":
        return None
    if args.domain == "fourroom":
        from taskhier.domains.fourroom.learning import hierarchy_mean_return

        return hierarchy_mean_return(variant)
    if args.domain == "taxi" and args.execution == "strict":
        from taskhier.domains.taxi.strict import strict_optimum

        return strict_optimum(variant)
    return None
