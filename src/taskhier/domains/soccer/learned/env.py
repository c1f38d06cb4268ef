"""The Striker's kick decision as a Gymnasium environment over the simulator (an SMDP).

One rUNSWift robot (player 2 of team A, its whole hierarchy in its own polling engine, as
in a match) plays in the realistic world; the other robots are kept off the field. Each
episode the ball is put down 0.45–0.9 m from the robot; the robot searches and approaches by
its hand-coded modules, and every time its Striker decides with the ball within
:data:`~.features.DECISION_DISTANCE` (every 30 ms) the agent chooses among the Striker's
own actions: keep approaching, or kick with the left or the right foot. An env step is one
such decision; it lasts until the next one (``info["ticks"]``, 10 ms each). The
observation is what the Striker reads from the robot's own perception (its ball tracker,
localiser and attack direction), never the simulator's truth: the ball relative to the
feet's middle, the goal's bearing, the ball's distance, and whether the robot is localised.

When a kick has played, the reward is the metres it moves the ball towards the opponent
goal's centre (where the ball will stop, from the simulator's truth, which only the
environment reads), plus :data:`SUCCESS_BONUS` when that is at least
:data:`SUCCESS_PROGRESS`: a success, which ends the episode (terminated). After a kick that
is no success the episode goes on, as a match would: the Striker approaches again. Every
simulated second costs :data:`TIME_COST`. The episode is truncated after
:data:`EPISODE_SECONDS`, or when the game stops (the ball out, a goal from a dribble, the
robot penalised). (Ending the episode at any kick made a miss cheaper than a long approach:
the first learner learned to kick at once and give up.)

The robot's engine calls the Striker's policy inside its tick; the simulation therefore runs
in a thread of its own that hands each decision to :meth:`step` and waits for the action,
strictly in turn, so a seed gives the same episodes every time.
"""

from __future__ import annotations

import math
import queue
import threading
from dataclasses import dataclass
from typing import Any, Final

import gymnasium as gym
import numpy as np

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.learned.features import ACTIONS, KickView
from taskhier.domains.soccer.learned.policy import StrikerPolicy
from taskhier.domains.soccer.runswift.geometry import GOAL_X
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.sim.interface import TICK, SensorFrame
from taskhier.domains.soccer.sim.world import World

#: The learning robot: team A's player 2, a field player (its Role picks striker: it hears
#: no teammate).
ROBOT: Final = "A2"
PLAYER: Final = 2
#: Rewards: per simulated second, the bonus of a kick that moves the ball at least
#: SUCCESS_PROGRESS metres nearer the goal.
TIME_COST: Final = 0.2
SUCCESS_PROGRESS: Final = 0.5
SUCCESS_BONUS: Final = 2.0
#: The longest episode (simulated seconds from the ball's placement).
EPISODE_SECONDS: Final = 20.0
#: Where the ball is put: this far from the robot (m), this far off its heading (rad), and
#: within this much of the field (|x|, |y| in m).
PLACE_DISTANCE: Final = (0.45, 0.9)
PLACE_BEARING: Final = 1.0
PLACE_AREA: Final = (2.4, 1.5)
#: The sub-task's world: one long half, short READY / SET and penalties.
RULES: Final = MatchRules(
    halves=1, half_seconds=3000.0, ready_seconds=8.0, set_seconds=1.0, penalty_seconds=5.0
)
#: Episodes the environment may restart on its own (no decision came) before giving up.
MAX_RESTARTS: Final = 50
#: Observation bounds: feet_x, feet_y (m), goal bearing (rad), distance (m), localised.
LOW: Final = np.array([-0.5, -0.5, -math.pi, 0.0, 0.0], dtype=np.float32)
HIGH: Final = np.array([0.5, 0.5, math.pi, 0.5, 1.0], dtype=np.float32)


@dataclass(frozen=True)
class KickOutcome:
    """How a kick ended: metres nearer the goal where the ball will stop, success, whether
    the ball went out or into the goal, and how long the episode took (simulated s)."""

    progress: float
    success: bool
    out: bool
    goal: bool
    seconds: float

    def to_json(self) -> dict[str, Any]:
        return {
            "progress": round(self.progress, 4),
            "success": self.success,
            "out": self.out,
            "goal": self.goal,
            "seconds": round(self.seconds, 3),
        }


def kick_outcome(
    world: World, start: tuple[float, float], attack: float, seconds: float, outs: int, goals: int
) -> KickOutcome:
    """Judge a kick from the world's truth after it played: where the ball will stop (it
    rolls on at the ball's deceleration) against where it was when the kick began."""
    goal_x = attack * GOAL_X
    scored = len(world.stats.goals) > goals
    out = world.stats.outs > outs
    before = math.hypot(goal_x - start[0], start[1])
    if scored:
        progress = before
    elif out:
        progress = -SUCCESS_PROGRESS
    else:
        ball = world.ball
        rolled = ball.stopping_distance()
        speed = ball.speed
        x, y = ball.x, ball.y
        if speed > 0.0:
            x += ball.vx / speed * rolled
            y += ball.vy / speed * rolled
        progress = before - math.hypot(goal_x - x, y)
    return KickOutcome(progress, progress >= SUCCESS_PROGRESS, out, scored, seconds)


class KickEnv(gym.Env[np.ndarray, np.int64]):
    """The Striker's kick decision as an SMDP (see the module doc): ``reset(seed=...)``
    builds a new world for that seed; a ``reset()`` without one puts the next ball down in
    the same world (the robot keeps its pose and its filters). Actions index
    :data:`~.features.ACTIONS`."""

    def __init__(self) -> None:
        self.metadata = {"render_modes": []}
        self.observation_space = gym.spaces.Box(LOW, HIGH, dtype=np.float32)
        self.action_space = gym.spaces.Discrete(len(ACTIONS))
        self._to_sim: queue.Queue[tuple[Any, ...]] = queue.Queue()
        self._to_env: queue.Queue[tuple[Any, ...]] = queue.Queue()
        self._thread: threading.Thread | None = None
        self.world: World | None = None
        self.robot: RunswiftRobot | None = None
        self._frames: dict[str, SensorFrame] = {}
        self._pending: tuple[Any, ...] | None = None
        self._kick_from: tuple[float, float] | None = None
        self._kicks_made = 0
        self._reward = 0.0
        self._ticks = 0
        self._decided = False
        self._over = True

    # ----------------------------------------------------------------- Gymnasium
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: the first decision's observation and info."""
        super().reset(seed=seed)
        if self._thread is None or not self._thread.is_alive():
            self._thread = threading.Thread(target=self._simulate, daemon=True)
            self._thread.start()
        fresh = seed is not None or self.world is None
        self._to_sim.put(("reset", fresh, int(self.np_random.integers(2**31))))
        message = self._receive()
        if message[0] != "decide":
            raise RuntimeError(f"the sub-task environment began with {message!r}")
        self._over = False
        return message[1], message[4]

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Take ``action`` (an index of :data:`ACTIONS`) and run to the next decision or to
        the episode's end."""
        if self._over:
            raise RuntimeError("step() after the episode ended: call reset() first")
        index = int(action)
        if not 0 <= index < len(ACTIONS):
            raise ValueError(f"action: expected 0..{len(ACTIONS) - 1}, got {action!r}")
        self._to_sim.put(("act", index))
        message = self._receive()
        if message[0] == "decide":
            _, obs, reward, _, info = message
            return obs, reward, False, False, info
        _, obs, reward, terminated, info = message
        self._over = True
        return obs, reward, terminated, not terminated, info

    def close(self) -> None:
        """Stop the simulation thread."""
        thread = self._thread
        if thread is not None and thread.is_alive():
            self._to_sim.put(("stop",))
            thread.join(timeout=10.0)
        self._thread = None

    def _receive(self) -> tuple[Any, ...]:
        message = self._to_env.get()
        if message[0] == "error":
            self._thread = None
            raise RuntimeError("the sub-task simulation failed") from message[1]
        return message

    # ----------------------------------------------------------------- simulation thread
    def _simulate(self) -> None:
        try:
            message = self._to_sim.get()
            while message[0] == "reset":
                _, fresh, seed = message
                if fresh or self.world is None:
                    self._build(seed)
                message = self._episode(np.random.default_rng(seed))
        except BaseException as error:  # handed to the environment, which raises it
            self._to_env.put(("error", error))

    def _build(self, seed: int) -> None:
        """A new world and robot for ``seed``, played through READY and SET."""
        world = World(seed=seed, rules=RULES)
        self.world = world
        self.robot = RunswiftRobot(
            world.team_numbers["A"],
            0.0,
            PLAYER,
            seed=seed,
            striker_policy=StrikerPolicy(self._ask),
        )
        self._striker = self.robot.engine.instance(f"GameController/Player{PLAYER}/Role/Striker")
        self._kicks = [self._striker.children["KickL"], self._striker.children["KickR"]]
        world.start()
        self._frames = world.step({})

    def _tick(self) -> None:
        world, robot = self.world, self.robot
        assert world is not None and robot is not None
        command = robot.act(self._frames[ROBOT])
        self._frames = world.step({ROBOT: command})
        for other in world.robots.values():
            if other.name != ROBOT and not other.penalised:
                world.carry(other.name, other.body.x, -4.0, 0.0, "kept off the field")
        self._reward -= TIME_COST * TICK
        self._ticks += 1

    def _playing(self) -> bool:
        world = self.world
        assert world is not None
        return world.gc.state is GameState.PLAYING and not world.robots[ROBOT].penalised

    def _episode(self, rng: np.random.Generator) -> tuple[Any, ...]:
        """Put balls down until a decision comes, play the episode, report its end; returns
        the next message from the environment."""
        world = self.world
        assert world is not None
        for _ in range(MAX_RESTARTS):
            while not self._playing() or any(k.active for k in self._kicks):
                if world.gc.state is GameState.FINISHED:
                    self._build(int(rng.integers(2**31)))
                    world = self.world
                    assert world is not None
                self._tick()
            self._place(rng)
            self._decided = False
            self._pending = None
            started = world.time
            self._kick_from = None
            self._kicks_made = 0
            last: KickOutcome | None = None
            outs, goals = world.stats.outs, len(world.stats.goals)
            attack = -world.own_goal_sign("A")
            while True:
                self._tick()
                if self._pending is not None:
                    return self._pending
                kicking = any(k.active for k in self._kicks)
                if kicking and self._kick_from is None:
                    self._kick_from = (world.ball.x, world.ball.y)
                    outs, goals = world.stats.outs, len(world.stats.goals)
                if self._kick_from is not None and not kicking:
                    outcome = kick_outcome(
                        world, self._kick_from, attack, world.time - started, outs, goals
                    )
                    self._reward += outcome.progress + SUCCESS_BONUS * outcome.success
                    self._kick_from = None
                    last = outcome
                    self._kicks_made += 1
                    if outcome.success:
                        return self._end(True, outcome)
                stopped = not self._playing() or world.stats.outs > outs
                if stopped or world.time - started >= EPISODE_SECONDS:
                    if self._decided:
                        return self._end(False, last)
                    break
        raise RuntimeError(
            f"no Striker decision with the ball near in {MAX_RESTARTS} placements in a row"
        )

    def _end(self, terminated: bool, outcome: KickOutcome | None) -> tuple[Any, ...]:
        view = KickView.of(self._striker)
        info = self._info(view)
        info["outcome"] = None if outcome is None else outcome.to_json()
        self._to_env.put(("end", observation(view), self._reward, terminated, info))
        return self._to_sim.get()

    def _place(self, rng: np.random.Generator) -> None:
        """Put the ball down near the robot (its true pose: the robot is not told)."""
        world = self.world
        assert world is not None
        body = world.robots[ROBOT].body
        distance = rng.uniform(*PLACE_DISTANCE)
        bearing = body.theta + rng.uniform(-PLACE_BEARING, PLACE_BEARING)
        x = min(max(body.x + distance * math.cos(bearing), -PLACE_AREA[0]), PLACE_AREA[0])
        y = min(max(body.y + distance * math.sin(bearing), -PLACE_AREA[1]), PLACE_AREA[1])
        world.ball.place(x, y)

    def _ask(self, view: KickView) -> str:
        """The Striker's chooser: hand the decision to the environment and wait. A decision
        in the tick a kick ends (the Striker ended and began again; the environment sees the
        kick's end after the tick) and one while a reset or close is pending approach."""
        if self._pending is not None or self._kick_from is not None:
            return ACTIONS[0]
        self._to_env.put(("decide", observation(view), self._reward, self._ticks, self._info(view)))
        self._reward = 0.0
        self._ticks = 0
        self._decided = True
        message = self._to_sim.get()
        if message[0] == "act":
            return ACTIONS[message[1]]
        self._pending = message
        return ACTIONS[0]

    def _info(self, view: KickView) -> dict[str, Any]:
        world = self.world
        assert world is not None
        return {
            "ticks": self._ticks,
            "seconds": self._ticks * TICK,
            "kicks": self._kicks_made,
            "time": world.time,
            "phase": view.phase,
            "leg": view.leg,
            "cell": view.cell(),
            "variables": view.variables(),
        }


def observation(view: KickView) -> np.ndarray:
    """The observation vector of a view, within the observation space."""
    raw = np.array(
        [view.feet_x, view.feet_y, view.goal, view.distance, float(view.localised)],
        dtype=np.float32,
    )
    return np.clip(raw, LOW, HIGH)
