"""Learning experiments: train over seeds, evaluate the greedy policy at intervals, summarise.

A run is fully described by a `RunConfig`; results are learning curves (primitive steps →
greedy mean return), stored-value counts and throughput, ready for JSON and plots.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from taskhier.learning import checkpoint
from taskhier.learning.evaluate import evaluate
from taskhier.learning.exploration import Boltzmann, EpsilonGreedy, Exploration
from taskhier.learning.flat import FlatQLearner
from taskhier.learning.hrl import HierarchicalLearner
from taskhier.learning.problem import Problem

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
    alpha: float = 0.25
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

    def make_exploration(self) -> Exploration:
        if self.exploration == "boltzmann":
            return Boltzmann(self.temperature, self.cooling)
        return EpsilonGreedy(self.epsilon)

    @property
    def engine_mode(self) -> str:
        return "hierarchical" if self.execution == "strict" else "polling"


@dataclass
class RunResult:
    """One seed's outcome; `curve` holds (primitive steps, greedy mean return) points."""

    seed: int
    curve: list[tuple[int, float]] = field(default_factory=list)
    stored: dict[str, int] = field(default_factory=dict)
    train_seconds: float = 0.0
    steps: int = 0
    done: bool = False

    @property
    def steps_per_second(self) -> float:
        return self.steps / self.train_seconds if self.train_seconds > 0 else 0.0

    def first_within(self, optimum: float, tolerance: float) -> int | None:
        """Primitive steps at the first evaluation within `tolerance` of the optimum."""
        for steps, value in self.curve:
            if value >= optimum - tolerance:
                return steps
        return None


ProblemFactory = Callable[[RunConfig], Problem]
Progress = Callable[[int], None]


def build_learner(
    config: RunConfig, problem: Problem, seed: int
) -> HierarchicalLearner | FlatQLearner:
    """The learner a configuration asks for, seeded."""
    exploration = config.make_exploration()
    if config.method == "flat":
        return FlatQLearner(problem, alpha=config.alpha, exploration=exploration, seed=seed)
    return HierarchicalLearner(
        problem,
        method=config.method,
        alpha=config.alpha,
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
    and are recorded at that multiple, so curves of different seeds share their x values.

    `on_checkpoint(result, state)` is called after every evaluation and, with the state as
    it stands, when the run is interrupted (Ctrl-C), before the interruption propagates.
    """
    learner = build_learner(config, problem, seed)
    result = RunResult(seed)
    if resume is not None:
        checkpoint.restore_learner(learner, resume["learner"])
        result.curve = [(int(s), float(v)) for s, v in resume["curve"]]
        result.train_seconds = float(resume["train_seconds"])
    flat = config.method == "flat"
    next_eval = (learner.steps // config.eval_every + 1) * config.eval_every
    if not result.curve:
        result.curve.append((0, _evaluate(config, problem, flat)))
    try:
        while learner.steps < config.steps:
            before = learner.steps
            started = time.perf_counter()
            learner.run_episode()
            result.train_seconds += time.perf_counter() - started
            if on_progress is not None:
                on_progress(learner.steps - before)
            if learner.steps >= next_eval or learner.steps >= config.steps:
                nominal = min(config.steps, learner.steps // config.eval_every * config.eval_every)
                result.curve.append((nominal, _evaluate(config, problem, flat)))
                next_eval = (learner.steps // config.eval_every + 1) * config.eval_every
                result.steps = learner.steps
                result.stored = learner.stored_values()
                if on_checkpoint is not None:
                    on_checkpoint(result, checkpoint.learner_state(learner))
    except KeyboardInterrupt:
        result.steps = learner.steps
        result.stored = learner.stored_values()
        if on_checkpoint is not None:
            on_checkpoint(result, checkpoint.learner_state(learner))
        raise
    result.steps = learner.steps
    result.stored = learner.stored_values()
    result.done = True
    return result


def _evaluate(config: RunConfig, problem: Problem, flat: bool) -> float:
    mode = "polling" if flat else config.engine_mode
    return evaluate(problem, flat=flat, mode=mode, repeats=config.eval_repeats).mean


@dataclass
class Summary:
    """Results over seeds, with the exact optimum when the domain has one."""

    config: RunConfig
    runs: list[RunResult]
    optimum: float | None

    def to_json(self) -> dict[str, Any]:
        finals = [r.curve[-1][1] for r in self.runs if r.curve]
        data: dict[str, Any] = {
            "config": asdict(self.config),
            "seeds": [r.seed for r in self.runs],
            "optimum": self.optimum,
            "final_return": _mean(finals),
            "final_return_ci95": _ci95(finals),
            "final_returns": finals,
            "stored_values": _median([sum(r.stored.values()) for r in self.runs]),
            "stored_values_by_table": self.runs[0].stored if self.runs else {},
            "steps_per_second": _median([r.steps_per_second for r in self.runs]),
            "curves": {str(r.seed): [list(p) for p in r.curve] for r in self.runs},
        }
        for tolerance in (0.5, 0.1):
            key = f"steps_to_within_{tolerance}"
            if self.optimum is None:
                data[key] = None
                continue
            reached = [r.first_within(self.optimum, tolerance) for r in self.runs]
            data[key] = _median([s for s in reached if s is not None])
            data[f"seeds_within_{tolerance}"] = sum(s is not None for s in reached)
        return data


def _mean(values: list[float]) -> float | None:
    return statistics.fmean(values) if values else None


def _median(values: list[float] | list[int]) -> float | None:
    return float(statistics.median(values)) if values else None


def _ci95(values: list[float]) -> float | None:
    if len(values) < 2:
        return None
    return 1.96 * statistics.stdev(values) / math.sqrt(len(values))


def save_progress(
    path: Path,
    config: RunConfig,
    finished: list[RunResult],
    current: RunResult | None,
    state: dict[str, Any] | None,
) -> None:
    """Checkpoint finished seeds and the one in progress."""
    payload: dict[str, Any] = {"finished": [_result_json(r) for r in finished]}
    if current is not None and state is not None:
        payload["current"] = {**_result_json(current), "learner": state}
    checkpoint.save(path, asdict(config), payload)


def _result_json(result: RunResult) -> dict[str, Any]:
    return {
        "seed": result.seed,
        "curve": [list(p) for p in result.curve],
        "stored": result.stored,
        "train_seconds": result.train_seconds,
        "steps": result.steps,
    }


def result_from_json(data: dict[str, Any]) -> RunResult:
    """A finished seed's result read back from a checkpoint."""
    return RunResult(
        seed=int(data["seed"]),
        curve=[(int(s), float(v)) for s, v in data["curve"]],
        stored={str(k): int(v) for k, v in data["stored"].items()},
        train_seconds=float(data["train_seconds"]),
        steps=int(data["steps"]),
        done=True,
    )
