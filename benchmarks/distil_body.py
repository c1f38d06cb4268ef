"""A learned decision tree reproducing a hand-coded module: the rUNSWift Body's walk type.

The Body module picks a walk type (straight, slow, circle, align, avoid) in hand-written
Python with hysteresis. This script logs its decisions in real matches (rUNSWift against
the simple team): at every tick on which a Body instance decides, the variables it reads —
ball distance, bearing and position relative to the feet, the goal's bearing, the nearest
robot — and the walk type it ran the tick before (the hysteresis, as the paper's last_role),
with the walk type it chose. CART is fitted on the matches of the training seeds
(`taskhier.policies.distil`, which also reports agreement on a random held-out quarter of
those samples), converted into the library's own tree, and then judged on matches of other
seeds that it never saw: the fraction of decisions on which the converted tree (interpreted
by taskhier, not scikit-learn) agrees with the hand-coded module.

Usage: python benchmarks/distil_body.py [--train-seeds 0 1 2] [--test-seeds 3]
       [--half-seconds 60] [--max-depth 8] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
import time
from typing import Any

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import BEHAVIOUR_PERIOD, RunswiftTeam
from taskhier.domains.soccer.runswift.geometry import goal_bearing
from taskhier.domains.soccer.sim.world import World
from taskhier.execution.engine import Engine
from taskhier.policies import OneHot, distil

WALK_TYPES = ("straight", "slow", "circle", "align", "avoid")
FEATURES = (
    "ball_dist",
    "ball_bearing",
    "feet_x",
    "feet_y",
    "goal",
    "abs(goal)",
    "obstacle_dist",
    "abs(obstacle_bearing)",
    "last",
)
#: Stand-in distance for "no robot seen lately" (larger than any on the field).
NO_OBSTACLE = 10.0


def log_decisions(seed: int, half_seconds: float) -> list[tuple[dict[str, Any], str]]:
    """(variables, chosen walk type) for every decision of every Body instance of team A."""
    team = RunswiftTeam()
    last: dict[str, str] = {}
    samples: list[tuple[dict[str, Any], str]] = []

    def on_tick(world: World) -> None:
        if world.gc.state is not GameState.PLAYING:
            return
        for robot in team.robots.values():
            sample(robot.engine)

    def sample(engine: Engine) -> None:
        for inst in engine.instances:
            if inst.module.name != "Body" or not inst.active or inst.decided != engine.tick_no:
                continue
            ball = inst.children["BallTracker"].block
            pose = inst.children["Localiser"].block
            near = inst.children["Obstacles"].block
            attack = inst.children["Attack"].block
            variables = {
                "ball_dist": ball.distance,
                "ball_bearing": ball.bearing,
                "feet_x": ball.feet_x,
                "feet_y": ball.feet_y,
                "goal": goal_bearing(pose, attack),
                "obstacle_dist": NO_OBSTACLE if near is None else near[0],
                "obstacle_bearing": 0.0 if near is None else near[1],
                "last": last.get(inst.path, "none"),
            }
            choice = inst.state.walk_type
            samples.append((variables, choice))
            last[inst.path] = choice

    rules = MatchRules(halves=1, half_seconds=half_seconds, ready_seconds=10.0, set_seconds=2.0)
    play_match(team, TEAMS["simple"], rules=rules, seed=seed, on_tick=on_tick)
    return samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--train-seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--test-seeds", type=int, nargs="+", default=[3])
    parser.add_argument("--half-seconds", type=float, default=60.0, help="one half per seed")
    parser.add_argument("--max-depth", type=int, default=8, help="CART depth limit")
    parser.add_argument("--json", action="store_true", help="one JSON object")
    args = parser.parse_args()
    started = time.perf_counter()
    train = [s for seed in args.train_seeds for s in log_decisions(seed, args.half_seconds)]
    test = [s for seed in args.test_seeds for s in log_decisions(seed, args.half_seconds)]
    encoders = {"last": OneHot(("none", *WALK_TYPES))}
    result = distil(
        [v for v, _ in train],
        [a for _, a in train],
        features=FEATURES,
        max_depth=args.max_depth,
        min_samples_leaf=5,
        encoders=encoders,
    )
    decide = result.tree.compile("mapping")
    agree = sum(decide(v) == a for v, a in test) / len(test) if test else math.nan
    counts = {t: sum(a == t for _, a in test) for t in WALK_TYPES}
    out = {
        "command": shlex.join(["python", *sys.argv]),
        "train_decisions": len(train),
        "test_decisions": len(test),
        "random_held_out_agreement": round(result.agreement, 4),
        "unseen_matches_agreement": round(agree, 4),
        "majority_baseline": round(max(counts.values()) / len(test), 4) if test else math.nan,
        "test_walk_types": counts,
        "leaves": result.n_leaves,
        "depth": result.depth,
        "seconds": round(time.perf_counter() - started, 1),
        "behaviour_period_ticks": BEHAVIOUR_PERIOD,
    }
    if args.json:
        print(json.dumps(out))
        return
    for key, value in out.items():
        print(f"{key:28s} {value}")
    print()
    print("\n".join(result.tree.rules()))


if __name__ == "__main__":
    main()
