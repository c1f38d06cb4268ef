"""The kick sub-task as it happens in a match: every time a team's Striker has the ball near
(the learned decision's situation, :attr:`~.features.KickView.decides`), until its kick has
played or the Striker gives up. Read from the robots' instances (never changed) and judged
on the world's truth, as the sub-task environment judges a kick."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.learned.env import KickOutcome, kick_outcome
from taskhier.domains.soccer.learned.features import KickView
from taskhier.domains.soccer.runswift.team import RunswiftTeam
from taskhier.domains.soccer.sim.world import World
from taskhier.execution.instance import Instance

#: The Striker instances of a robot: the field player's and the goalie's.
STRIKER_PATHS = ("Role/Striker", "Role/Goalie/Striker")


@dataclass
class _Open:
    """A sub-task under way: when it began, and the kick's start once it kicked."""

    began: float
    kick_from: tuple[float, float] | None = None
    outs: int = 0
    goals: int = 0


@dataclass
class KickMonitor:
    """Call it after every tick of a match (``play_match(..., on_tick=monitor)``) to collect
    :attr:`kicks` (each a :class:`~.env.KickOutcome`) and :attr:`abandoned` (sub-tasks
    that ended without a kick: the ball lost, the role handed over, the game stopped)."""

    team: RunswiftTeam
    label: str = "A"
    kicks: list[KickOutcome] = field(default_factory=list)
    abandoned: int = 0
    _open: dict[str, _Open] = field(default_factory=dict)
    _strikers: list[tuple[Instance, list[Instance]]] = field(default_factory=list)

    def __call__(self, world: World) -> None:
        if not self._strikers:
            for player, robot in sorted(self.team.robots.items()):
                for path in STRIKER_PATHS:
                    striker = robot.engine.instance(f"GameController/Player{player}/{path}")
                    kicks = [striker.children["KickL"], striker.children["KickR"]]
                    self._strikers.append((striker, kicks))
        playing = world.gc.state is GameState.PLAYING
        for striker, kicks in self._strikers:
            self._watch(world, striker, kicks, playing)

    def _watch(self, world: World, striker: Instance, kicks: list[Instance], playing: bool) -> None:
        key = striker.path
        task = self._open.get(key)
        kicking = any(k.active for k in kicks)
        if task is None:
            if playing and striker.active and KickView.of(striker).decides:
                self._open[key] = _Open(world.time)
            return
        if kicking and task.kick_from is None:
            task.kick_from = (world.ball.x, world.ball.y)
            task.outs, task.goals = world.stats.outs, len(world.stats.goals)
        if task.kick_from is not None and not kicking:
            attack = -world.own_goal_sign(self.label)
            self.kicks.append(
                kick_outcome(
                    world, task.kick_from, attack, world.time - task.began, task.outs, task.goals
                )
            )
            del self._open[key]
        elif task.kick_from is None and not (playing and striker.active):
            self.abandoned += 1
            del self._open[key]

    def summary(self) -> dict[str, Any]:
        """Kicks, successes, abandoned sub-tasks, and each kick's seconds and progress."""
        return {
            "kicks": len(self.kicks),
            "successes": sum(k.success for k in self.kicks),
            "abandoned": self.abandoned,
            "kick_seconds": [round(k.seconds, 2) for k in self.kicks],
            "progress": [round(k.progress, 3) for k in self.kicks],
        }
