"""Play and record one episode of a grid domain: its rows, its header, its learned values.

The four-room house runs its hand-coded House → X ⊗ Y (`fourroom_rows` collects the rows of
`run_episode` as it goes); taxi runs the hand-coded driver; either runs a learned policy
from a checkpoint of `taskhier learn` that holds a learner's state (`Learned.load`), whose
values also give the heat map of `values`.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from taskhier.core.hierarchy import Hierarchy
from taskhier.domains.episode_record import Grid, Header, Step
from taskhier.execution.engine import Engine, Mode
from taskhier.execution.trace import TickRecord

#: Names of the four-room moves by effector value, joined as "right+up".
_MOVE_NAMES = {("x", -1): "left", ("x", 1): "right", ("y", -1): "down", ("y", 1): "up"}


def fourroom_action(command: Mapping[str, Any]) -> str:
    """A four-room joint command as a name: "right+up", "left", or "stay"."""
    parts = [
        _MOVE_NAMES[effector, command.get(effector, 0)]
        for effector in ("x", "y")
        if command.get(effector, 0)
    ]
    return "+".join(parts) or "stay"


def fourroom_grid() -> Grid:
    """The house: 10 × 10, y up, its walls, and the exit cell as a landmark."""
    from taskhier.domains.fourroom.env import EXIT_CELL, SIZE, walls

    return Grid(SIZE, SIZE, True, walls(), {"exit": EXIT_CELL})


def taxi_grid() -> Grid:
    """Taxi-v4's 5 × 5 map: x the column, y the row down from the top, landmarks R G Y B."""
    from gymnasium.envs.toy_text.taxi import MAP

    from taskhier.domains.taxi.env import LANDMARKS, walls

    marks = {name: (col, row) for name, (row, col) in zip("RGYB", LANDMARKS, strict=True)}
    return Grid(5, 5, False, walls(MAP), marks)


def grid_of(domain: str) -> Grid:
    """The grid of a domain by name."""
    return fourroom_grid() if domain == "fourroom" else taxi_grid()


class FourroomRows:
    """Collects a four-room episode's rows from `run_episode`'s ``on_tick`` (called before
    each step with that tick's tree); `finish` adds the final state."""

    def __init__(self, trees: bool = True) -> None:
        self.steps: list[Step] = []
        self.trees = trees

    def on_tick(self, record: TickRecord, env: Any) -> None:
        from taskhier.domains.fourroom.env import STEP_REWARD

        x, y = env.position
        tree = record if self.trees else None
        action = fourroom_action(record.command)
        self.steps.append(Step(env.steps, x, y, action, STEP_REWARD, tree=tree))

    def finish(self, cell: tuple[int, int]) -> list[Step]:
        self.steps.append(Step(len(self.steps), cell[0], cell[1]))
        return self.steps


def _taxi_row(step: int, obs: int) -> Step:
    from taskhier.domains.taxi.env import decode

    row, col, passenger, dest = decode(int(obs))
    return Step(step, col, row, passenger=passenger, destination=dest)


def _position(domain: str, env: Any, obs: Any, step: int) -> Step:
    if domain == "taxi":
        return _taxi_row(step, obs)
    x, y = env.unwrapped.position
    return Step(step, x, y)


def _action_name(domain: str, command: Mapping[str, Any]) -> str:
    if domain == "taxi":
        from taskhier.domains.taxi.env import ACTION_NAMES

        return ACTION_NAMES[int(command["taxi"])]
    return fourroom_action(command)


def play(
    domain: str,
    hierarchy: Hierarchy,
    env: Any,
    encode: Any,
    sensors: Any,
    *,
    seed: int,
    start: Any = None,
    place: Any = None,
    mode: Mode | str = Mode.POLLING,
    max_steps: int = 200,
) -> list[Step]:
    """Run `hierarchy` in `env` for one episode, tracing every tick: one row per step (its
    state, action, reward and tree) and the final state."""
    engine = Engine(hierarchy, mode=mode, trace=True)
    obs, _ = env.reset(seed=seed)
    if start is not None:
        obs = place(env, start)
    steps: list[Step] = []
    for number in range(max_steps):
        at = _position(domain, env, obs, number)
        command = engine.tick(sensors(obs))
        tree = engine.record()
        obs, reward, terminated, truncated, _ = env.step(encode(command))
        steps.append(
            Step(
                number,
                at.x,
                at.y,
                _action_name(domain, command),
                float(reward),
                at.passenger,
                at.destination,
                tree,
            )
        )
        if terminated or truncated or engine.done:
            break
    steps.append(_position(domain, env, obs, len(steps)))
    return steps


def play_driver(
    variant: str,
    *,
    seed: int,
    start: int | None = None,
    mode: str = "polling",
    max_steps: int = 200,
) -> list[Step]:
    """One taxi episode of the hand-coded driver (`taxi.driver`) in a variant of Taxi-v4."""
    from taskhier.domains.taxi.driver import build_driver
    from taskhier.domains.taxi.env import sensors
    from taskhier.domains.taxi.env import variant as taxi_variant

    env = taxi_variant(variant).make()

    def place(env: Any, state: int) -> int:
        env.unwrapped.s = state
        return state

    return play(
        "taxi",
        build_driver(),
        env,
        lambda command: int(command["taxi"]),
        sensors,
        seed=seed,
        start=start,
        place=place,
        mode=mode,
        max_steps=max_steps,
    )


@dataclass
class Learned:
    """A learner restored from a checkpoint, with its problem and configuration."""

    path: Path
    config: Any
    problem: Any
    learner: Any
    seed: int

    @classmethod
    def load(cls, path: Path) -> Learned:
        """Restore the learner a checkpoint holds (one whose seed is in progress: a finished
        seed keeps its curve only); every fault is a `CheckpointError` naming the file."""
        from taskhier.domains.learning_domains import DOMAINS
        from taskhier.learning.checkpoint import CheckpointError, restore_learner
        from taskhier.learning.experiment import RunConfig, build_learner, load_progress

        try:
            saved = json.loads(path.read_text(encoding="utf-8")).get("config")
        except (OSError, ValueError, AttributeError) as error:
            raise CheckpointError(f"{path}: not a readable checkpoint ({error})") from None
        if not isinstance(saved, dict):
            raise CheckpointError(f"{path}: field config: expected an object")
        seeds = saved.get("seeds")
        settings = {k: v for k, v in saved.items() if k != "seeds"}
        try:
            config = RunConfig(**settings)
        except (TypeError, ValueError) as error:
            raise CheckpointError(f"{path}: field config: {error}") from None
        if config.domain not in ("taxi", "fourroom"):
            raise CheckpointError(
                f"{path}: a checkpoint of {config.domain!r}; episodes are of taxi or fourroom"
            )
        if not isinstance(seeds, list):
            raise CheckpointError(f"{path}: field config.seeds: expected a list of seeds")
        progress = load_progress(path, config, seeds)
        if progress.current is None:
            raise CheckpointError(
                f"{path}: holds no learned values (every seed in it has finished, and a "
                "finished seed keeps only its curve); use a checkpoint of a run in progress "
                "or one written by `taskhier episode --learn`"
            )
        problem = DOMAINS[config.domain].require_learnable(config.domain)(
            config.variant, config.abstraction
        )
        seed = int(progress.current["seed"])
        learner = build_learner(config, problem, seed)
        restore_learner(learner, progress.current["learner"])
        return cls(path, config, problem, learner, seed)

    @classmethod
    def train(cls, domain: str, variant: str, steps: int, seed: int, path: Path) -> Learned:
        """Learn with MAXQ-Q (`taskhier learn`'s defaults) for `steps` primitive steps and
        save the learner's state to `path`, as a checkpoint with that seed in progress (which
        `load` reads)."""
        from taskhier.domains.learning_domains import DOMAINS
        from taskhier.learning.checkpoint import learner_state
        from taskhier.learning.experiment import (
            RunConfig,
            RunResult,
            build_learner,
            save_progress,
        )

        config = RunConfig(domain=domain, variant=variant, method="maxq", steps=steps)
        problem = DOMAINS[domain].require_learnable(domain)(variant, config.abstraction)
        learner = build_learner(config, problem, seed)
        while learner.steps < steps:
            learner.run_episode()
        result = RunResult(seed, steps=learner.steps, stored=learner.stored_values())
        save_progress(path, config, [], result, learner_state(learner), seeds=[seed])
        return cls(path, config, problem, learner, seed)

    @property
    def hierarchy(self) -> Hierarchy:
        """What runs in the engine: the problem's hierarchy, or its flat module."""
        if self.config.method == "flat":
            return Hierarchy(self.problem.flat, sensors=self.problem.hierarchy.sensors)
        hierarchy: Hierarchy = self.problem.hierarchy
        return hierarchy

    def describe(self) -> dict[str, Any]:
        """The policy entry of a record's header."""
        return {
            "kind": "learned",
            "method": self.config.method,
            "checkpoint": str(self.path),
            "seed": self.seed,
            "steps": int(self.learner.steps),
        }

    def play(self, *, seed: int, start: Any = None, max_steps: int = 200) -> list[Step]:
        """One greedy episode of the learned policy, executed as the run evaluates it."""
        problem = self.problem
        mode = "polling" if self.config.method == "flat" else self.config.engine_mode
        return play(
            self.config.domain,
            self.hierarchy,
            problem.make_env(),
            problem.encode,
            problem.sensors,
            seed=seed,
            start=start,
            place=problem.place,
            mode=mode,
            max_steps=max_steps,
        )

    def value(self, sensors: Mapping[str, Any]) -> float:
        """The learned value of the root (the whole task) in these sensor values."""
        from taskhier.learning.graph import Context

        learner = self.learner
        if self.config.method == "flat":
            return float(max(learner.table.peek(learner.node.state_of(sensors))))
        return float(learner.value(learner.root, Context(), sensors))

    def values(self, contexts: Iterable[tuple[int, ...]]) -> dict[str, list[list[float]]]:
        """The heat map: per context (taxi: passenger, destination; four-room: none), the
        root's value in every cell, as rows of y then x, keyed "p,d" (or "")."""
        grid = grid_of(self.config.domain)
        maps: dict[str, list[list[float]]] = {}
        for context in contexts:
            key = ",".join(str(v) for v in context)
            if key in maps:
                continue
            maps[key] = [
                [
                    round(self.value(_sensors(self.config.domain, x, y, context)), 4)
                    for x in range(grid.width)
                ]
                for y in range(grid.height)
            ]
        return maps


def _sensors(domain: str, x: int, y: int, context: tuple[int, ...]) -> dict[str, int]:
    if domain == "taxi":
        passenger, destination = context
        return {"row": y, "col": x, "passenger": passenger, "destination": destination}
    return {"x": x, "y": y}


def context_of(step: Step) -> tuple[int, ...]:
    """The part of a row's state the heat map depends on besides the cell."""
    if step.passenger is None or step.destination is None:
        return ()
    return (step.passenger, step.destination)


def header(domain: str, variant: str, policy: dict[str, Any], settings: dict[str, Any]) -> Header:
    """A record's header for a domain."""
    return Header(domain, variant, grid_of(domain), policy, settings)
