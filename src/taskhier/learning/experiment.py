"""Learning experiments: train over seeds, evaluate the greedy policy at intervals, summarise.

A run is fully described by a `RunConfig`; results are learning curves (primitive steps →
greedy mean return), stored-value counts and throughput, ready for JSON and plots.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from taskhier.learning import checkpoint
from taskhier.learning.evaluate import evaluate
from taskhier.learning.exploration import Boltzmann, EpsilonGreedy, Exploration
from taskhier.learning.flat import FlatQLearner
from taskhier.learning.hrl import HierarchicalLearner
from taskhier.learning.interrupts import EpisodeGuard, Interrupted
from taskhier.learning.problem import Problem
from taskhier.learning.rates import Rate

METHODS = ("maxq", "smdp", "flat")


@dataclass(frozen=True)
class RunConfig:
    """One learning configuration; seeds vary, everything else is fixed."""

    domain: str
    variant: str
    method: str
    abstraction: bool = True
    execution: str = "polling"
    steps: int = 50_000
    eval_every: int = 2_000
    alpha: float = 1.0
    schedule: str = "visits"
    decay_visits: float = 10.0
    alpha_min: float = 0.0
    exploration: str = "epsilon"
    epsilon: float = 0.1
    temperature: float = 50.0
    cooling: float = 0.99
    all_states: bool = True
    eval_repeats: int = 3

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {self.method!r}")
        if self.execution not in ("polling", "strict"):
            raise ValueError(f"execution must be polling or strict, got {self.execution!r}")
        if self.exploration not in ("epsilon", "boltzmann"):
            raise ValueError(f"exploration must be epsilon or boltzmann, got {self.exploration!r}")
        if self.steps < 1 or self.eval_every < 1:
            raise ValueError("steps and eval_every must be at least 1")
        self.make_rate()

    def make_rate(self) -> Rate:
        """The learning-rate schedule (checked when the configuration is made)."""
        return Rate(self.alpha, self.schedule, self.decay_visits, self.alpha_min)

    def make_exploration(self) -> Exploration:
        if self.exploration == "boltzmann":
            return Boltzmann(self.temperature, self.cooling)
        return EpsilonGreedy(self.epsilon)

    @property
    def engine_mode(self) -> str:
        return "hierarchical" if self.execution == "strict" else "polling"


@dataclass
class RunResult:
    """One seed's outcome; `curve` holds (primitive steps, greedy mean return) points;
    `digest` fingerprints the learner's state when last noted (tables with their visits,
    random generators, counters, exploration), so that equal runs can be told apart from
    runs that only look equal."""

    seed: int
    curve: list[tuple[int, float]] = field(default_factory=list)
    stored: dict[str, int] = field(default_factory=dict)
    train_seconds: float = 0.0
    steps: int = 0
    done: bool = False
    digest: str = ""

    @property
    def steps_per_second(self) -> float:
        return self.steps / self.train_seconds if self.train_seconds > 0 else 0.0

    def first_within(self, optimum: float, tolerance: float) -> int | None:
        """Primitive steps at the first evaluation within `tolerance` of the optimum."""
        for steps, value in self.curve:
            if value >= optimum - tolerance:
                return steps
        return None

    def stays_within(self, optimum: float, tolerance: float) -> int | None:
        """Primitive steps from which every later evaluation is within `tolerance` of the
        optimum (for the rest of training); None when the last one is not."""
        since = None
        for steps, value in self.curve:
            if value >= optimum - tolerance:
                if since is None:
                    since = steps
            else:
                since = None
        return since


ProblemFactory = Callable[[RunConfig], Problem]
Progress = Callable[[int], None]


def build_learner(
    config: RunConfig, problem: Problem, seed: int
) -> HierarchicalLearner | FlatQLearner:
    """The learner a configuration asks for, seeded."""
    exploration = config.make_exploration()
    rate = config.make_rate()
    if config.method == "flat":
        return FlatQLearner(problem, rate=rate, exploration=exploration, seed=seed)
    return HierarchicalLearner(
        problem,
        method=config.method,
        rate=rate,
        exploration=exploration,
        all_states=config.all_states,
        seed=seed,
    )


def train(
    config: RunConfig,
    problem: Problem,
    seed: int,
    *,
    resume: dict[str, Any] | None = None,
    on_progress: Progress | None = None,
    on_checkpoint: Callable[[RunResult, dict[str, Any]], None] | None = None,
) -> RunResult:
    """Train one seed, evaluating the greedy policy every `eval_every` primitive steps.

    Evaluations happen at the first episode boundary past each multiple of `eval_every`
    (and at the start and the end) and are recorded at that multiple, so curves of
    different seeds share their x values.

    `on_checkpoint(result, state)` is called after every evaluation and when the run is
    interrupted (Ctrl-C), always with the state at an episode boundary: a Ctrl-C during an
    episode is deferred to its end (`interrupts.EpisodeGuard`, taken only with a
    checkpoint to write), one during an evaluation leaves that evaluation due, and a run
    resumed from such a state makes it first. So the resumed run is the uninterrupted one,
    curve, tables and random generators included. The interruption is raised as an
    `Interrupted` saying where it came.
    """
    learner = build_learner(config, problem, seed)
    result = RunResult(seed)
    if resume is not None:
        checkpoint.restore_learner(learner, resume["learner"])
        result.curve = [(int(s), float(v)) for s, v in resume["curve"]]
        result.train_seconds = float(resume["train_seconds"])
    flat = config.method == "flat"
    moment = "episode"
    with EpisodeGuard(on_checkpoint is not None) as guard:
        try:
            while True:
                due = _due(config, learner.steps)
                if not result.curve or result.curve[-1][0] < due:
                    moment = "evaluation" if result.curve else "first evaluation"
                    result.curve.append((due, _evaluate(config, problem, flat)))
                    state = _note(result, learner)
                    if on_checkpoint is not None:
                        on_checkpoint(result, state)
                if learner.steps >= config.steps:
                    break
                moment = "episode"
                before = learner.steps
                started = time.perf_counter()
                with guard.episode():
                    learner.run_episode()
                result.train_seconds += time.perf_counter() - started
                if on_progress is not None:
                    on_progress(learner.steps - before)
        except KeyboardInterrupt:
            saved = on_checkpoint is not None and not guard.torn
            if saved:
                on_checkpoint(result, _note(result, learner))  # type: ignore[misc]
            raise Interrupted(moment, saved, learner.steps) from None
    _note(result, learner)
    result.done = True
    return result


def _due(config: RunConfig, steps: int) -> int:
    """The nominal steps of the last evaluation a run at `steps` should have made."""
    if steps >= config.steps:
        return config.steps
    return steps // config.eval_every * config.eval_every


def _note(result: RunResult, learner: HierarchicalLearner | FlatQLearner) -> dict[str, Any]:
    """Bring the result up to the learner's state; return that state (for a checkpoint)."""
    state = checkpoint.learner_state(learner)
    result.steps = learner.steps
    result.stored = learner.stored_values()
    result.digest = checkpoint.digest(state)
    return state


def _evaluate(config: RunConfig, problem: Problem, flat: bool) -> float:
    mode = "polling" if flat else config.engine_mode
    return evaluate(problem, flat=flat, mode=mode, repeats=config.eval_repeats).mean


@dataclass
class Summary:
    """Results over seeds, with the exact optimum when the domain has one, and the best the
    hierarchy can do when its structure cannot reach that optimum (`hierarchy_optimum`)."""

    config: RunConfig
    runs: list[RunResult]
    optimum: float | None
    hierarchy_optimum: float | None = None

    def median_run(self) -> RunResult | None:
        """The run whose stored-value count is the (lower) median: its tables are shown."""
        ranked = sorted(self.runs, key=lambda r: (sum(r.stored.values()), r.seed))
        return ranked[(len(ranked) - 1) // 2] if ranked else None

    def to_json(self) -> dict[str, Any]:
        finals = [r.curve[-1][1] for r in self.runs if r.curve]
        median = self.median_run()
        data: dict[str, Any] = {
            "config": asdict(self.config),
            "seeds": [r.seed for r in self.runs],
            "optimum": self.optimum,
            "hierarchy_optimum": self.hierarchy_optimum,
            "final_return": _mean(finals),
            "final_return_ci95": _ci95(finals),
            "final_returns": finals,
            "stored_values": None if median is None else sum(median.stored.values()),
            "stored_values_by_table": {} if median is None else dict(median.stored),
            "stored_values_seed": None if median is None else median.seed,
            "steps_per_second": _median([r.steps_per_second for r in self.runs]),
            "curves": {str(r.seed): [list(p) for p in r.curve] for r in self.runs},
            "state_digests": {str(r.seed): r.digest for r in self.runs},
        }
        targets = {"": self.optimum, "_of_hierarchy": self.hierarchy_optimum}
        for suffix, target in targets.items():
            if suffix and target is None:
                continue
            for tolerance in (0.5, 0.1):
                key = f"steps_to_within_{tolerance}{suffix}"
                if target is None:
                    data[key] = None
                    data[f"steps_to_stay_within_{tolerance}{suffix}"] = None
                    continue
                reached = [r.first_within(target, tolerance) for r in self.runs]
                data[key] = _median([s for s in reached if s is not None])
                data[f"seeds_within_{tolerance}{suffix}"] = sum(s is not None for s in reached)
                stays = [r.stays_within(target, tolerance) for r in self.runs]
                data[f"steps_to_stay_within_{tolerance}{suffix}"] = _median(
                    [s for s in stays if s is not None]
                )
                data[f"seeds_staying_within_{tolerance}{suffix}"] = sum(
                    s is not None for s in stays
                )
        return data


def _mean(values: list[float]) -> float | None:
    return statistics.fmean(values) if values else None


def _median(values: list[float] | list[int]) -> float | None:
    return float(statistics.median(values)) if values else None


def _ci95(values: list[float]) -> float | None:
    if len(values) < 2:
        return None
    return 1.96 * statistics.stdev(values) / math.sqrt(len(values))


def checkpoint_config(config: RunConfig, seeds: Sequence[int] | None = None) -> dict[str, Any]:
    """What a checkpoint must match to be resumed: the configuration and, when given, the
    seeds (so that a run is never continued under other seeds)."""
    data = asdict(config)
    if seeds is not None:
        data["seeds"] = list(seeds)
    return data


def save_progress(
    path: Path,
    config: RunConfig,
    finished: list[RunResult],
    current: RunResult | None,
    state: dict[str, Any] | None,
    *,
    seeds: Sequence[int] | None = None,
) -> None:
    """Checkpoint finished seeds and the one in progress."""
    payload: dict[str, Any] = {"finished": [_result_json(r) for r in finished]}
    if current is not None and state is not None:
        payload["current"] = {**_result_json(current), "learner": state}
    checkpoint.save(path, checkpoint_config(config, seeds), payload)


@dataclass(frozen=True)
class SavedRun:
    """A checkpoint read back: the seeds finished, and the state of the one in progress
    (for `train(resume=...)`), if any."""

    finished: list[RunResult]
    current: dict[str, Any] | None


def load_progress(path: Path, config: RunConfig, seeds: Sequence[int]) -> SavedRun:
    """Read and check in full a checkpoint written by `save_progress` for this run: every
    fault is a `CheckpointError` naming the file and the field."""
    data = checkpoint.load(path, checkpoint_config(config, seeds))
    fields = checkpoint.Fields(Path(path))
    finished = [
        _read_result(fields, item, f"finished[{i}]", seeds)
        for i, item in enumerate(fields.items(data.get("finished", []), "finished"))
    ]
    done = [r.seed for r in finished]
    if len(set(done)) != len(done):
        raise fields.fail("finished", "each seed once", done)
    current = data.get("current")
    if current is not None:
        result = _read_result(fields, current, "current", seeds)
        if result.seed in done:
            raise fields.fail("current.seed", "a seed not yet finished", result.seed)
        learner = fields.get(current, "learner", "current")
        checkpoint.check_learner_state(fields, learner, "current.learner", config.exploration)
    return SavedRun(finished, current)


def _read_result(
    fields: checkpoint.Fields, data: Any, where: str, seeds: Sequence[int]
) -> RunResult:
    data = fields.mapping(data, where)
    seed = fields.integer(fields.get(data, "seed", where), f"{where}.seed", minimum=-(2**63))
    if seed not in seeds:
        raise fields.fail(f"{where}.seed", f"one of the run's seeds {list(seeds)}", seed)
    curve = []
    for i, point in enumerate(fields.items(fields.get(data, "curve", where), f"{where}.curve")):
        at = f"{where}.curve[{i}]"
        pair = fields.items(point, at)
        if len(pair) != 2:
            raise fields.fail(at, "a [steps, return] pair", point)
        curve.append((fields.integer(pair[0], f"{at}[0]"), fields.number(pair[1], f"{at}[1]")))
    stored = fields.mapping(fields.get(data, "stored", where), f"{where}.stored")
    return RunResult(
        seed=seed,
        curve=curve,
        stored={k: fields.integer(v, f"{where}.stored.{k}") for k, v in stored.items()},
        train_seconds=fields.number(
            fields.get(data, "train_seconds", where), f"{where}.train_seconds", 0.0
        ),
        steps=fields.integer(fields.get(data, "steps", where), f"{where}.steps"),
        done=True,
        digest=fields.text(fields.get(data, "digest", where), f"{where}.digest"),
    )


def _result_json(result: RunResult) -> dict[str, Any]:
    return {
        "seed": result.seed,
        "curve": [list(p) for p in result.curve],
        "stored": result.stored,
        "train_seconds": result.train_seconds,
        "steps": result.steps,
        "digest": result.digest,
    }
