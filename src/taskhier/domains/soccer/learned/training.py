"""SMDP-Q for the Striker's kick decision over :class:`~.env.KickEnv`, with a checkpoint of
the learned values.

Q(cell, a) is kept per table cell of :meth:`~.features.KickView.cell`. After every decision
it moves towards the reward the decision collected until the next one (the time it took, at
:data:`~.env.TIME_COST` a second, and the kick's outcome at the end) plus the best value of
the next cell: Q ← Q + α (r + max Q(next) − Q), undiscounted (the time cost is the SMDP's
reward rate). A terminated episode has no next value; a truncated one keeps it. The rate is
α = max(1/n, ``alpha``) for the n-th visit of (cell, a), so that a kick's value is the mean
of its outcomes, not pulled towards its initial value.

Values start at 0 for approaching and at ``kick_prior`` (−3) for kicking, below what any
approach costs: the greedy policy starts as the hand-coded one (align, then kick at the kick
spot), and kicks elsewhere only where tries have shown a kick to be worth more. (Zeros make
every cell's untried kicks look best, and nearly every episode ends in a first try; −1,
about a missed kick's cost, is still above a long approach's value.)

Exploration is ε-greedy per decision with a small ε (0.005): the Striker decides every
30 ms, a hundred times in an approach, and with ε = 0.02 three episodes in four ended in a
random early kick, so that kicks at the kick spot were hardly ever seen.

In the ``ready`` phase ``approach`` kicks with the Striker's foot, and is learned as that
kick. The checkpoint also keeps up to :data:`KEEP_VIEWS` observed views per cell, the
samples a decision tree is distilled from.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

import numpy as np

from taskhier.domains.soccer.learned.env import KickEnv
from taskhier.domains.soccer.learned.features import ACTIONS, Cell
from taskhier.domains.soccer.learned.policy import TablePolicy
from taskhier.learning.exploration import greedy_index

FORMAT: Final = "taskhier-soccer-striker-kick/1"
#: Views kept per cell for distillation.
KEEP_VIEWS: Final = 8


@dataclass
class KickLearner:
    """SMDP-Q values of the kick decision, their visit counts, some observed views per cell,
    and one record per finished episode (the learning curve)."""

    alpha: float = 0.05
    epsilon: float = 0.005
    seed: int = 0
    kick_prior: float = -3.0
    values: dict[Cell, list[float]] = field(default_factory=dict)
    visits: dict[Cell, list[int]] = field(default_factory=dict)
    views: dict[Cell, list[dict[str, float]]] = field(default_factory=dict)
    episodes: list[dict[str, Any]] = field(default_factory=list)
    ticks: int = 0
    decisions: int = 0

    def __post_init__(self) -> None:
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha: expected a number in (0, 1], got {self.alpha}")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon: expected a number in [0, 1], got {self.epsilon}")
        self.rng = np.random.default_rng([self.seed, len(self.episodes)])

    def fresh_row(self) -> list[float]:
        """A never visited cell's values."""
        return [0.0] + [self.kick_prior] * (len(ACTIONS) - 1)

    def row(self, cell: Cell) -> list[float]:
        """The cell's values."""
        found = self.values.get(cell)
        return self.fresh_row() if found is None else found

    def pick(self, cell: Cell) -> int:
        """ε-greedy over the cell's values."""
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(len(ACTIONS)))
        return greedy_index(self.row(cell))

    def learn(self, cell: Cell, action: int, reward: float, after: Cell | None) -> None:
        """One SMDP-Q update, at rate max(1/n, alpha) for the n-th visit; ``after`` is None
        at a terminal state."""
        target = reward + (0.0 if after is None else max(self.row(after)))
        row = self.values.setdefault(cell, self.fresh_row())
        counts = self.visits.setdefault(cell, [0] * len(ACTIONS))
        counts[action] += 1
        row[action] += max(1.0 / counts[action], self.alpha) * (target - row[action])

    def note(self, cell: Cell, variables: dict[str, float]) -> None:
        """Keep an observed view of the cell (the first :data:`KEEP_VIEWS`)."""
        kept = self.views.setdefault(cell, [])
        if len(kept) < KEEP_VIEWS:
            kept.append({k: round(v, 5) for k, v in variables.items()})

    def run_episode(self, env: KickEnv, world_seed: int | None = None) -> dict[str, Any]:
        """Learn from one episode (in a new world of ``world_seed`` if given)."""
        _, info = env.reset(seed=world_seed)
        start = info["time"]
        decisions = 0
        while True:
            cell: Cell = info["cell"]
            self.note(cell, info["variables"])
            action = self.pick(cell)
            executed = executed_action(action, info)
            _, reward, terminated, truncated, after = env.step(action)
            self.ticks += after["ticks"]
            decisions += 1
            self.learn(cell, executed, reward, None if terminated else after["cell"])
            if terminated or truncated:
                break
            info = after
        self.decisions += decisions
        outcome = after["outcome"]
        record = {
            "kicked": after["kicks"] > 0,
            "kicks": after["kicks"],
            "success": bool(terminated),
            "progress": outcome["progress"] if outcome else 0.0,
            "seconds": round(after["time"] - start, 2),
            "decisions": decisions,
        }
        self.episodes.append(record)
        return record

    def policy(self) -> TablePolicy:
        """The greedy chooser: among the actions tried in a cell (approach otherwise)."""
        rows = {}
        for cell, values in self.values.items():
            counts = self.visits.get(cell, [0] * len(ACTIONS))
            rows[cell] = [
                v if n or i == 0 else -math.inf
                for i, (v, n) in enumerate(zip(values, counts, strict=True))
            ]
        return TablePolicy(rows)

    # ----------------------------------------------------------------- checkpoints
    def to_json(self) -> dict[str, Any]:
        """The learner as plain JSON data."""
        return {
            "format": FORMAT,
            "actions": list(ACTIONS),
            "alpha": self.alpha,
            "epsilon": self.epsilon,
            "seed": self.seed,
            "kick_prior": self.kick_prior,
            "ticks": self.ticks,
            "decisions": self.decisions,
            "cells": [
                {
                    "cell": list(cell),
                    "values": values,
                    "visits": self.visits.get(cell, [0] * len(ACTIONS)),
                    "views": self.views.get(cell, []),
                }
                for cell, values in sorted(self.values.items())
            ],
            "episodes": self.episodes,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], where: str = "checkpoint") -> KickLearner:
        """Read a learner back; errors name ``where`` and the field."""
        if data.get("format") != FORMAT:
            raise ValueError(f"{where}: format: expected {FORMAT!r}, got {data.get('format')!r}")
        if data.get("actions") != list(ACTIONS):
            raise ValueError(f"{where}: actions: expected {list(ACTIONS)}")
        learner = cls(
            float(data["alpha"]),
            float(data["epsilon"]),
            int(data["seed"]),
            float(data["kick_prior"]),
        )
        learner.ticks = int(data["ticks"])
        learner.decisions = int(data["decisions"])
        for i, entry in enumerate(data["cells"]):
            cell = tuple(int(c) for c in entry["cell"])
            values = [float(v) for v in entry["values"]]
            visits = [int(n) for n in entry["visits"]]
            if len(cell) != 3 or len(values) != len(ACTIONS) or len(visits) != len(ACTIONS):
                raise ValueError(f"{where}: cells[{i}]: expected 3 indices and 3 values")
            if not all(np.isfinite(values)) or min(visits) < 0:
                raise ValueError(f"{where}: cells[{i}]: values must be finite, visits >= 0")
            learner.values[cell] = values
            learner.visits[cell] = visits
            learner.views[cell] = [dict(v) for v in entry["views"]]
        learner.episodes = list(data["episodes"])
        learner.rng = np.random.default_rng([learner.seed, len(learner.episodes)])
        return learner

    def save(self, path: Path) -> None:
        """Write the checkpoint atomically (a temporary file, then a rename)."""
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        with os.fdopen(handle, "w") as out:
            json.dump(self.to_json(), out)
        os.replace(temporary, path)

    @classmethod
    def load(cls, path: Path) -> KickLearner:
        """Read a checkpoint written by :meth:`save`."""
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as error:
            raise ValueError(f"{path}: not a readable checkpoint ({error})") from None
        return cls.from_json(data, str(path))


def executed_action(action: int, info: dict[str, Any]) -> int:
    """The action the Striker runs for ``action`` in the decision described by ``info``:
    in the ``ready`` phase ``approach`` kicks with the Striker's foot."""
    if action == 0 and info["phase"] == "ready":
        return ACTIONS.index(f"kick({info['leg']})")
    return action


def train(
    learner: KickLearner,
    ticks: int,
    *,
    env: KickEnv | None = None,
    on_episode: Callable[[KickLearner, dict[str, Any]], None] | None = None,
) -> KickLearner:
    """Run episodes until the learner has seen ``ticks`` simulator ticks in all (a resumed
    learner starts a new world from its seed and episode count)."""
    own = env is None
    env = env or KickEnv()
    try:
        world_seed: int | None = learner.seed + len(learner.episodes)
        while learner.ticks < ticks:
            record = learner.run_episode(env, world_seed)
            world_seed = None
            if on_episode is not None:
                on_episode(learner, record)
    finally:
        if own:
            env.close()
    return learner
