"""The learned Striker kick decision fielded: the rUNSWift team with its hand-coded Striker
against the same team with the learned (or distilled) one, each against the simple team.

Team A is `RunswiftTeam()` (hand-coded) or `RunswiftTeam(striker_policy=StrikerPolicy(c))`,
where the chooser `c` is the greedy policy of SMDP-Q values (`--checkpoint`, written by
`taskhier learn soccer-striker` / `python -m taskhier.domains.soccer.learned train`) or the
tree distilled from them (`--tree`, the text form). Everything else in the team, the
hierarchy and the engine are the same; each seed plays one match per policy, in the
realistic world against the simple team, so the comparison is paired by seed.

Measured per match, for team A: goal difference (A − B), and the kick sub-task as the
environment defines it (`taskhier.domains.soccer.learned.monitor`): every time a Striker has
the ball within 0.45 m until its kick has played (or it gives up), a kick's *success* is
that it moves the ball at least 0.5 m nearer the opponent goal (judged on the world's truth,
never told to the team), its *time* from the ball coming near to the kick's end.

Reported per policy: mean goal difference with a 95 % bootstrap interval over seeds, wins /
draws / losses, kicks and successes per match, the success rate of kicks (pooled, with a
95 % interval by resampling seeds), the median kick time; and the paired difference of goal
difference (policy − hand-coded) per seed, bootstrapped.

Usage: python benchmarks/runswift_learned_module.py --checkpoint K.json [--tree T.txt]
       [--policies hand-coded table tree] [--seeds 20] [--first-seed 0] [--half-seconds 60]
       [--halves 2] [--workers 1] [--json]
       python benchmarks/runswift_learned_module.py --half-seconds 60 --merge A.json B.json
"""

from __future__ import annotations

import argparse
import json
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from runswift_matches import (
    BOOTSTRAP_RESAMPLES,
    add_match_arguments,
    fmt_ci,
    match_rules,
    mean_ci,
    print_header,
    run_header,
    run_jobs,
)

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.learned import StrikerPolicy, TreePolicy
from taskhier.domains.soccer.learned.monitor import KickMonitor
from taskhier.domains.soccer.learned.training import KickLearner
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam

POLICIES = ("hand-coded", "table", "tree")


def make_team(policy: str, seed: int, checkpoint: str | None, tree: str | None) -> RunswiftTeam:
    """Team A with the named Striker policy."""
    if policy == "hand-coded":
        return RunswiftTeam(seed=seed)
    if policy == "table":
        if checkpoint is None:
            raise ValueError("--policies table needs --checkpoint FILE.json")
        chooser: Any = KickLearner.load(Path(checkpoint)).policy()
    else:
        if tree is None:
            raise ValueError("--policies tree needs --tree FILE.txt")
        chooser = TreePolicy(tree)
    return RunswiftTeam(seed=seed, striker_policy=StrikerPolicy(chooser))


def play_one(job: tuple[int, str, MatchRules, str | None, str | None]) -> dict[str, Any]:
    """One match of one policy: the score and the kick sub-task."""
    seed, policy, rules, checkpoint, tree = job
    team = make_team(policy, seed, checkpoint, tree)
    monitor = KickMonitor(team)
    result = play_match(team, TEAMS["simple"], rules=rules, seed=seed, on_tick=monitor)
    score = result.score
    return {
        "seed": seed,
        "policy": policy,
        "goal_difference": score["A"] - score["B"],
        "score": score,
        "falls": result.falls,
        "wall_seconds": round(result.wall_seconds, 1),
        **monitor.summary(),
    }


def pooled_rate(runs: Sequence[Mapping[str, Any]]) -> dict[str, float | None]:
    """Successes over kicks, pooled over matches, with a 95 % interval by resampling seeds."""
    kicks = np.array([r["kicks"] for r in runs], dtype=float)
    wins = np.array([r["successes"] for r in runs], dtype=float)
    if kicks.sum() == 0:
        return {"rate": None, "lo": None, "hi": None}
    rng = np.random.default_rng(0)
    picks = rng.integers(0, len(runs), (BOOTSTRAP_RESAMPLES, len(runs)))
    totals = kicks[picks].sum(axis=1)
    rates = wins[picks].sum(axis=1)[totals > 0] / totals[totals > 0]
    lo, hi = np.percentile(rates, [2.5, 97.5])
    return {"rate": float(wins.sum() / kicks.sum()), "lo": float(lo), "hi": float(hi)}


def summarise(runs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """One policy's figures over its matches."""
    differences = [r["goal_difference"] for r in runs]
    seconds = [s for r in runs for s in r["kick_seconds"]]
    return {
        "matches": len(runs),
        "goal_difference": mean_ci(differences),
        "wins": sum(d > 0 for d in differences),
        "draws": sum(d == 0 for d in differences),
        "losses": sum(d < 0 for d in differences),
        "kicks_per_match": mean_ci(r["kicks"] for r in runs),
        "successes_per_match": mean_ci(r["successes"] for r in runs),
        "abandoned_per_match": mean_ci(r["abandoned"] for r in runs),
        "success_rate": pooled_rate(runs),
        "median_kick_seconds": statistics.median(seconds) if seconds else None,
    }


def paired(
    by: Mapping[str, Sequence[Mapping[str, Any]]], policy: str, base: str = "hand-coded"
) -> dict[str, Any]:
    """Goal difference of ``policy`` minus that of ``base``, seed by seed."""
    ours = {r["seed"]: r["goal_difference"] for r in by[policy]}
    theirs = {r["seed"]: r["goal_difference"] for r in by[base]}
    return mean_ci(ours[s] - theirs[s] for s in sorted(ours) if s in theirs)


def merged(files: Sequence[Path], header: dict[str, Any]) -> tuple[list[Any], list[str]]:
    """The runs of earlier reports (each (seed, policy) once), and their policies; the
    reports must share the match rules."""
    runs: dict[tuple[int, str], Any] = {}
    commands = []
    for path in files:
        report = json.loads(path.read_text())
        if report["header"]["rules"] != header["rules"]:
            raise SystemExit(f"--merge {path}: other match rules than {files[0]}")
        commands.append(report["header"]["command"])
        for run in report["runs"]:
            runs.setdefault((run["seed"], run["policy"]), run)
        header["checkpoint"] = header["checkpoint"] or report["header"].get("checkpoint")
        header["tree"] = header["tree"] or report["header"].get("tree")
    played = {policy for _, policy in runs}
    policies = [p for p in POLICIES if p in played]
    header.update(merged=[str(f) for f in files], commands=commands, policies=policies)
    header["seeds"] = len({seed for seed, _ in runs})
    return [runs[key] for key in sorted(runs)], policies


def print_report(report: Mapping[str, Any]) -> None:
    print_header("The learned Striker kick decision against the hand-coded one", report["header"])
    for policy, s in report["summary"].items():
        rate = s["success_rate"]
        shown = (
            "—"
            if rate["rate"] is None
            else f"{rate['rate']:.2f} [{rate['lo']:.2f}, {rate['hi']:.2f}]"
        )
        print(f"## {policy}")
        wdl = f"{s['wins']}/{s['draws']}/{s['losses']}"
        print(f"goal difference      {fmt_ci(s['goal_difference'])}  (W/D/L {wdl})")
        print(f"kicks per match      {fmt_ci(s['kicks_per_match'])}")
        print(f"successes per match  {fmt_ci(s['successes_per_match'])}")
        print(f"abandoned per match  {fmt_ci(s['abandoned_per_match'])}")
        print(f"kick success rate    {shown}")
        print(f"median kick time     {s['median_kick_seconds']} s")
        print()
    for policy, d in report["paired"].items():
        print(f"{policy} − hand-coded, goal difference per seed: {fmt_ci(d)}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_match_arguments(parser)
    parser.add_argument("--checkpoint", help="learned values (JSON) for the table policy")
    parser.add_argument(
        "--tree", type=Path, help="a distilled tree (text form) for the tree policy"
    )
    parser.add_argument(
        "--policies",
        nargs="+",
        choices=POLICIES,
        default=None,
        metavar="P",
        help="any of hand-coded, table, tree (default: hand-coded and those given a file)",
    )
    parser.add_argument(
        "--first-seed", type=int, default=0, help="play seeds FIRST .. FIRST+SEEDS-1"
    )
    parser.add_argument(
        "--merge",
        type=Path,
        nargs="+",
        metavar="REPORT.json",
        help="play nothing: report the matches of earlier --json reports of the same rules "
        "together (e.g. the hand-coded team, and the learned one in two halves of the seeds)",
    )
    args = parser.parse_args(argv)
    policies = args.policies or [
        p
        for p in POLICIES
        if p == "hand-coded" or (p == "table" and args.checkpoint) or (p == "tree" and args.tree)
    ]
    tree = args.tree.read_text() if args.tree is not None else None
    for policy in policies:
        make_team(policy, 0, args.checkpoint, tree)
    header = run_header(args)
    header["policies"] = policies
    header["checkpoint"] = args.checkpoint
    header["tree"] = tree
    header["first_seed"] = args.first_seed
    rules = match_rules(args)
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs = [(seed, p, rules, args.checkpoint, tree) for seed in seeds for p in policies]
    if args.merge:
        runs, policies = merged(args.merge, header)
    else:
        runs = run_jobs(
            play_one, jobs, args.workers, quiet=args.json, label="matches", ray=args.ray
        )
    by: dict[str, list[dict[str, Any]]] = {
        p: [r for r in runs if r["policy"] == p] for p in policies
    }
    report = {
        "header": header,
        "summary": {p: summarise(by[p]) for p in policies},
        "paired": {p: paired(by, p) for p in policies if p != "hand-coded" and "hand-coded" in by},
        "runs": runs,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print_report(report)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
