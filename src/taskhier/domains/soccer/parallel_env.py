"""The match as a PettingZoo `ParallelEnv`: six agents, one 10 ms tick per step.

Each agent observes its own sensors as numbers: 21 measured joint angles, 8 foot-sensor
readings, the IMU, this tick's odometry (computed on the robot from its legs, as a Nao's
lower layers would), the nearest ball sighting of the last camera frame
(seen flag, distance, bearing, age) and the game state. Each agent acts with 21 joint targets
(radians, inside the Nao's limits). The reward is +1 to every player of a team that scores
and −1 to the other team's. The episode ends when the GameController says FINISHED.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.nao.joints import HIGH, JOINTS, LOW
from taskhier.domains.soccer.nao.odometry import Odometer
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World

OBSERVATION_SIZE = 21 + 8 + 5 + 3 + 4 + 1
HALF_TIME_PAUSE = 2.0


class SoccerParallelEnv(ParallelEnv[str, np.ndarray, np.ndarray]):  # type: ignore[misc]
    """Six Nao robots, "A1".."B3", in lockstep at 100 Hz."""

    metadata = {"name": "taskhier_spl2010_v0", "render_modes": []}  # noqa: RUF012

    def __init__(self, rules: MatchRules | None = None, seed: int = 0) -> None:
        self.rules = rules or MatchRules()
        self.seed = seed
        self.world = World(seed=seed, rules=self.rules)
        self.possible_agents = list(self.world.robots)
        self.agents: list[str] = []
        self._ball: dict[str, tuple[float, float, float]] = {}
        self._odometers = {name: Odometer() for name in self.possible_agents}
        self._half_time: float | None = None
        low = np.full(OBSERVATION_SIZE, -np.inf, dtype=np.float32)
        high = np.full(OBSERVATION_SIZE, np.inf, dtype=np.float32)
        self._observation_space = spaces.Box(low, high, dtype=np.float32)
        self._action_space = spaces.Box(
            LOW.astype(np.float32), HIGH.astype(np.float32), dtype=np.float32
        )

    def observation_space(self, agent: str) -> spaces.Box:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._action_space

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        self.world = World(seed=self.seed if seed is None else seed, rules=self.rules)
        self.agents = list(self.possible_agents)
        self._ball = {}
        self._odometers = {name: Odometer() for name in self.possible_agents}
        self._half_time = None
        self.world.start()
        frames = self.world.step({})
        return self._observe(frames), {name: {"frame": frame} for name, frame in frames.items()}

    def step(
        self, actions: dict[str, np.ndarray]
    ) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        world = self.world
        goals_before = len(world.stats.goals)
        commands = {
            name: JointCommand(dict(zip(JOINTS, (float(v) for v in action), strict=True)))
            for name, action in actions.items()
        }
        frames = world.step(commands)
        self._referee()
        rewards = dict.fromkeys(self.agents, 0.0)
        for _, team in world.stats.goals[goals_before:]:
            for name in self.agents:
                rewards[name] += 1.0 if name.startswith(team) else -1.0
        finished = world.gc.state is GameState.FINISHED
        terminations = dict.fromkeys(self.agents, finished)
        truncations = dict.fromkeys(self.agents, False)
        observations = self._observe(frames)
        infos = {name: {"frame": frames[name]} for name in self.agents}
        if finished:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def _referee(self) -> None:
        world = self.world
        if world.gc.state is not GameState.INITIAL:
            self._half_time = None
            return
        self._half_time = world.time if self._half_time is None else self._half_time
        if world.time - self._half_time >= HALF_TIME_PAUSE:
            world.start()

    def _observe(self, frames: dict[str, SensorFrame]) -> dict[str, np.ndarray]:
        out = {}
        state = float(self.world.gc.state)
        for name, frame in frames.items():
            if frame.camera_frame:
                balls = [s for s in frame.sightings if s.kind == "ball"]
                if balls:
                    nearest = min(balls, key=lambda s: s.distance)
                    self._ball[name] = (nearest.distance, nearest.bearing, frame.time)
            seen = self._ball.get(name)
            ball = (1.0, seen[0], seen[1], frame.time - seen[2]) if seen else (0.0, 0.0, 0.0, -1.0)
            values = [frame.joints[j] for j in JOINTS]
            for foot in ("L", "R"):
                values.extend(frame.foot_sensors[foot])
            values.extend(frame.imu)
            values.extend(self._odometers[name].update(frame.joints, frame.foot_sensors))
            values.extend(ball)
            values.append(state)
            out[name] = np.asarray(values, dtype=np.float32)
        return out
