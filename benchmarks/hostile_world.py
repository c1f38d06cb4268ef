"""Sensing in the hostile world against the benign one: how wrong the teams' beliefs are.

Plays the rUNSWift team (A) against the simple team (B) in both world profiles, same seeds,
and samples every 0.1 s of PLAYING, for every robot that is on the field and standing:

- rUNSWift localisation error: the localiser's pose against the true pelvis pose (m), and
  its heading error (rad);
- ball error of both teams: where the robot believes the ball is (its own frame) against
  where it truly is, while the team counts the ball as seen (rUNSWift: the tracker is not
  lost; simple: seen within the last 2 s);

and reports medians and 90th percentiles, the score, the penalties and the real-time factor.

Usage: python benchmarks/hostile_world.py [--half-seconds 120] [--seeds 2] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
from typing import Any

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.sim.world import World
from taskhier.domains.soccer.teams.simple import BALL_LOST, SimpleRobot, simple_team


def _relative(world: World, name: str, x: float, y: float) -> tuple[float, float]:
    body = world.robots[name].body
    dx, dy = x - body.x, y - body.y
    c, s = math.cos(body.theta), math.sin(body.theta)
    return c * dx + s * dy, -s * dx + c * dy


def measure(profile: str, seed: int, half_seconds: float) -> dict[str, Any]:
    """One match; the error samples and the outcome."""
    runswift = RunswiftTeam(seed=seed)
    simple: dict[int, SimpleRobot] = {}

    def make_simple(number: int, attack: float, player: int) -> SimpleRobot:
        robot = simple_team(number, attack, player)
        assert isinstance(robot, SimpleRobot)
        simple[player] = robot
        return robot

    pose_errors: list[float] = []
    heading_errors: list[float] = []
    ball_errors: dict[str, list[float]] = {"runswift": [], "simple": []}

    def sample(world: World) -> None:
        if world.gc.state is not GameState.PLAYING or round(world.time * 100) % 10:
            return
        ball = world.ball
        for robot in world.robots.values():
            if robot.penalised or robot.body.fallen is not None:
                continue
            true_ball = _relative(world, robot.name, ball.x, ball.y)
            if robot.team == "A":
                own = runswift.robots[robot.player]
                pose = own.pose()
                body = robot.body
                pose_errors.append(math.hypot(pose.x - body.x, pose.y - body.y))
                heading_errors.append(abs(math.remainder(pose.theta - body.theta, 2 * math.pi)))
                estimate = own.ball().estimate
                if estimate.block != "lost":
                    ball_errors["runswift"].append(
                        math.hypot(estimate.x - true_ball[0], estimate.y - true_ball[1])
                    )
            else:
                model = simple[robot.player].world
                if model.ball_age(world.time) < BALL_LOST:
                    ball_errors["simple"].append(
                        math.hypot(model.ball_x - true_ball[0], model.ball_y - true_ball[1])
                    )

    rules = MatchRules(half_seconds=half_seconds)
    result = play_match(
        runswift, make_simple, rules=rules, seed=seed, on_tick=sample,
        profile=profile,
    )  # fmt: skip
    return {
        "pose": pose_errors,
        "heading": heading_errors,
        "ball": ball_errors,
        "score": result.score,
        "penalties": result.penalties,
        "realtime_factor": result.realtime_factor,
    }


def _summary(values: list[float]) -> dict[str, float]:
    if not values:
        return {"n": 0, "median": math.nan, "p90": math.nan}
    ordered = sorted(values)
    return {
        "n": len(values),
        "median": round(statistics.median(ordered), 3),
        "p90": round(ordered[int(0.9 * (len(ordered) - 1))], 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half-seconds", type=float, default=120.0)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    out: dict[str, Any] = {}
    for seed in range(args.seeds):  # the two profiles interleaved, seed by seed
        for profile in ("realistic", "benign"):
            run = measure(profile, seed, args.half_seconds)
            into = out.setdefault(profile, {"pose": [], "heading": [], "runswift": [],
                                            "simple": [], "matches": []})  # fmt: skip
            into["pose"] += run["pose"]
            into["heading"] += run["heading"]
            into["runswift"] += run["ball"]["runswift"]
            into["simple"] += run["ball"]["simple"]
            into["matches"].append(
                {k: run[k] for k in ("score", "penalties")}
                | {"realtime_factor": round(run["realtime_factor"], 2), "seed": seed}
            )
    report = {
        profile: {
            "runswift_pose_error_m": _summary(data["pose"]),
            "runswift_heading_error_rad": _summary(data["heading"]),
            "runswift_ball_error_m": _summary(data["runswift"]),
            "simple_ball_error_m": _summary(data["simple"]),
            "matches": data["matches"],
        }
        for profile, data in out.items()
    }
    report["half_seconds"] = args.half_seconds
    if args.json:
        print(json.dumps(report, indent=2))
        return
    for profile in ("realistic", "benign"):
        print(f"== {profile}")
        for key, value in report[profile].items():
            print(f"  {key}: {value}")


if __name__ == "__main__":
    main()
