"""Where a match's CPU time goes: a sampling profile of one match in one process, by area.

Plays one seeded match (by default the nine-level rUNSWift team against itself, 2 × 60 s in
the realistic world) in a child process that py-spy samples from outside (``--rate`` times
a second, pausing the child for each sample so that no stack is read half-changed; install
it with ``pip install -e '.[profile]'``). An outside sampler sees the
stack wherever the interpreter is, so the shares are those of the unprofiled match: cProfile
charges its per-call cost to call-heavy code, and a sampler inside the process (a signal
handler, a thread) only runs where the interpreter checks for them, at calls and loops, so
it misses straight-line generated code. Each sample counts for the area of its innermost
frame in taskhier (numpy, dataclass ``__init__`` and the standard library count for the
taskhier code that called them); functions are ranked by the share of samples in which
they are on the stack. The areas split the world (camera, bodies and joints, ball, referee,
the step) from the robots (the engine's generated code and interpreter, the localiser, the
ball tracker, the rUNSWift modules, the Nao's kinematics and gait) and the match loop.

Usage: python benchmarks/soccer_profile.py [--team runswift|simple|stand] [--half-seconds 60]
       [--seed 0] [--world realistic|benign] [--rate 100] [--top 25] [--raw FILE] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import play_match, standing_team
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.sim.interface import Controller
from taskhier.domains.soccer.teams.simple import simple_team

#: Areas by where a file lies in the package, first match wins (see `area_of`).
AREAS: tuple[tuple[str, str], ...] = (
    ("/soccer/sim/vision.py", "world: camera"),
    ("/soccer/sim/body.py", "world: bodies and joints"),
    ("/soccer/sim/joints.py", "world: bodies and joints"),
    ("/soccer/sim/ball.py", "world: ball"),
    ("/soccer/sim/referee.py", "world: referee and GameController"),
    ("/soccer/sim/rules/", "world: referee and GameController"),
    ("/soccer/gamecontroller/", "world: referee and GameController"),
    ("/soccer/sim/", "world: step, frames, disturbances"),
    ("/taskhier/perception/ball_tracker.py", "robot: ball tracker"),
    ("/taskhier/perception/", "robot: localiser"),
    ("/soccer/runswift/", "robot: rUNSWift modules"),
    ("/soccer/teams/", "robot: simple team"),
    ("/soccer/nao/", "robot: Nao kinematics, gait, odometry"),
    ("/soccer/comms/", "team messages"),
    ("/taskhier/execution/", "engine: interpreter and building"),
    ("/taskhier/core/", "engine: interpreter and building"),
    ("/taskhier/policies/", "engine: policies"),
    ("/soccer/", "match loop and record"),
)
GENERATED = "<taskhier "
OTHER = "other (outside taskhier)"


def area_of(filename: str) -> str | None:
    """The area of a taskhier file (None for a file outside taskhier)."""
    if filename.startswith(GENERATED) or (filename.endswith(">") and filename[0] != "<"):
        return "engine: generated code"  # py-spy keeps the unit's name after its last "/"
    filename = "/" + filename  # py-spy names a file from its import root (taskhier/...)
    if "/taskhier/" not in filename:
        return None
    for part, area in AREAS:
        if part in filename:
            return area
    return "taskhier, other"


def frames_of(line: str) -> tuple[list[tuple[str, str]], int]:
    """One line of py-spy's raw output: the stack outermost first as (function, file), and
    its sample count."""
    stack, _, count = line.rstrip("\n").rpartition(" ")
    frames = []
    for frame in stack.split(";"):
        function, _, where = frame.strip().partition(" (")
        filename = where.rstrip(")").rpartition(":")[0] if ":" in where else where.rstrip(")")
        frames.append((function, filename))
    return frames, int(count)


def shares(raw: list[str], top: int) -> tuple[int, dict[str, float], list[dict[str, Any]]]:
    """The samples of py-spy's raw output, per area the share whose innermost taskhier frame
    lies there, and the `top` functions by the share of samples with them on the stack (and
    innermost)."""
    total = 0
    areas: Counter[str] = Counter()
    inclusive: Counter[tuple[str, str]] = Counter()
    innermost: Counter[tuple[str, str]] = Counter()
    for line in raw:
        if not line.strip():
            continue
        frames, count = frames_of(line)
        total += count
        mine = [f for f in frames if area_of(f[1]) is not None]
        areas[area_of(mine[-1][1]) if mine else OTHER] += count  # type: ignore[index]
        for frame in set(mine):
            inclusive[frame] += count
        if mine:
            innermost[mine[-1]] += count
    if not total:
        return 0, {}, []
    by_area = {a: n / total for a, n in areas.most_common()}
    functions = [
        {
            "function": f"{function} ({short(filename)})",
            "area": area_of(filename),
            "inclusive": n / total,
            "self": innermost[(function, filename)] / total,
        }
        for (function, filename), n in inclusive.most_common(top)
    ]
    return total, by_area, functions


def short(filename: str) -> str:
    """A file's path from the package on (generated units keep their name)."""
    if filename.endswith(">"):
        return filename if filename.startswith("<") else "<taskhier … " + filename
    return filename.split("taskhier/", 1)[-1]


def play(args: argparse.Namespace) -> dict[str, Any]:
    """The match itself (in the sampled child): its result, CPU time and real-time factor."""

    def runswift(team_number: int, attack: float, player: int) -> Controller:
        return RunswiftRobot(team_number, attack, player)

    team = {"runswift": runswift, "simple": simple_team, "stand": standing_team}[args.team]
    rules = MatchRules(half_seconds=args.half_seconds)
    cpu = time.process_time()
    result = play_match(team, team, rules=rules, seed=args.seed, profile=args.world)
    cpu = time.process_time() - cpu
    return {
        "cpu_seconds": round(cpu, 3),
        "cpu_realtime_factor": round(result.simulated_seconds / cpu, 2),
        "result": result.to_json(),
    }


def py_spy() -> str | None:
    """The py-spy executable: beside this Python's, or on the PATH."""
    beside = Path(sys.executable).with_name("py-spy")
    return str(beside) if beside.exists() else shutil.which("py-spy")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--team",
        choices=("runswift", "simple", "stand"),
        default="runswift",
        help="the team both sides field (stand: robots that only stand, the world alone)",
    )
    parser.add_argument("--half-seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--world", choices=("realistic", "benign"), default="realistic")
    parser.add_argument("--rate", type=int, default=100, help="samples per second")
    parser.add_argument("--top", type=int, default=25, help="functions to list")
    parser.add_argument(
        "--raw", metavar="FILE", help="keep py-spy's raw stacks here (input of a flame graph)"
    )
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--play", metavar="RESULT.json", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if not args.half_seconds > 0.0:
        parser.error(f"--half-seconds: expected a positive number, got {args.half_seconds}")
    if args.rate < 1:
        parser.error(f"--rate: expected a positive number of samples a second, got {args.rate}")
    if args.play:
        Path(args.play).write_text(json.dumps(play(args)))
        return 0
    sampler = py_spy()
    if sampler is None:
        parser.error("needs py-spy: pip install -e '.[profile]'")
    with tempfile.TemporaryDirectory() as scratch:
        raw, played = Path(scratch, "raw.txt"), Path(scratch, "result.json")
        child = [sys.executable, __file__, "--play", str(played)]
        child += ["--team", args.team, "--half-seconds", str(args.half_seconds)]
        child += ["--seed", str(args.seed), "--world", args.world]
        command = [sampler, "record", "--rate", str(args.rate), "--format", "raw"]
        command += ["--output", str(raw), "--", *child]
        done = subprocess.run(command, capture_output=True, text=True, env=dict(os.environ))
        if done.returncode != 0 or not played.exists():
            sys.stderr.write(done.stdout + done.stderr)
            return done.returncode or 1
        if args.raw:
            shutil.copyfile(raw, args.raw)
        samples, by_area, functions = shares(raw.read_text().splitlines(), args.top)
        report = {
            "team": args.team,
            "half_seconds": args.half_seconds,
            "seed": args.seed,
            "world": args.world,
            "rate": args.rate,
            "samples": samples,
            **json.loads(played.read_text()),
            "areas": by_area,
            "functions": functions,
        }
    if args.json:
        print(json.dumps(report))
        return 0
    print(
        f"{args.team} v {args.team}, 2 × {args.half_seconds:g} s, seed {args.seed}, "
        f"{args.world} world: {samples} samples, {report['cpu_seconds']:.1f} s CPU, "
        f"{report['cpu_realtime_factor']}× real time per CPU second (sampled)"
    )
    print("share of CPU time by area (innermost taskhier frame):")
    for area, share in by_area.items():
        print(f"  {100 * share:5.1f} %  {area}")
    print("functions by share of samples on the stack (inclusive / innermost):")
    for entry in functions:
        print(
            f"  {100 * entry['inclusive']:5.1f} % / {100 * entry['self']:4.1f} %  "
            f"{entry['function']}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
