"""Figure (c) of the rUNSWift issue: role vacillation with and without Algorithm 1's hysteresis.

The rUNSWift 2010 team (team A, polling) plays the simple team (team B) once per seed with
the default thresholds (T1 = 0.5 m, T2 = 0.2 m) and once with T1 = T2 = 0 (no hysteresis),
on the same seeds. After every 10 ms tick the roles of players 2 and 3 (`team.role(p)`, the
role each chose last) are read; every change counts as a switch except each player's first
assignment. Reported per match (mean with a 95 % bootstrap interval):

- role switches (players 2 and 3 together) per minute of PLAYING;
- the fraction of PLAYING time in which both players' last role is striker; `role()` keeps
  the last choice while a player is not running its Role (getting up, penalised), so also
- the fraction in which both Role instances are running and both are strikers;
- goals for / against, for context.

Usage: python benchmarks/runswift_roles.py [--seeds 20] [--half-seconds 60] [--halves 2]
       [--workers 2] [--json]
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from typing import Any, Final

from runswift_matches import (
    add_match_arguments,
    fmt_ci,
    match_rules,
    mean_ci,
    print_header,
    run_header,
    run_jobs,
)

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.world import World

#: The two settings compared: label → RunswiftTeam's `thresholds` (None: the defaults).
VARIANTS: Final[dict[str, dict[str, float] | None]] = {
    "hysteresis (T1 0.5, T2 0.2)": None,
    "none (T1 = T2 = 0)": {"T1": 0.0, "T2": 0.0},
}
FIELD_PLAYERS: Final = (2, 3)


def play_one(job: tuple[int, str, MatchRules]) -> dict[str, Any]:
    """One match with one threshold setting; role switches and striker overlap."""
    seed, variant, rules = job
    team = RunswiftTeam(thresholds=VARIANTS[variant], seed=seed)

    last: dict[int, str | None] = dict.fromkeys(FIELD_PLAYERS)
    counts = {"switches": 0, "playing": 0, "both_strikers": 0, "both_running_strikers": 0}

    def on_tick(world: World) -> None:
        roles = {p: team.role(p) for p in FIELD_PLAYERS}
        for p, role in roles.items():
            if last[p] is not None and role != last[p]:
                counts["switches"] += 1
            last[p] = role
        if world.gc.state is not GameState.PLAYING:
            return
        counts["playing"] += 1
        if all(role == "striker" for role in roles.values()):
            counts["both_strikers"] += 1
            running = (
                team.robots[p].engine.instance(f"GameController/Player{p}/Role").active
                for p in FIELD_PLAYERS
            )
            counts["both_running_strikers"] += all(running)

    result = play_match(team, TEAMS["simple"], rules=rules, seed=seed, on_tick=on_tick)
    playing = max(counts["playing"], 1)
    return {
        "seed": seed,
        "variant": variant,
        "result": result.to_json(),
        "playing_seconds": round(counts["playing"] * TICK, 2),
        "switches": counts["switches"],
        "switches_per_minute": counts["switches"] / (playing * TICK / 60.0),
        "both_strikers_fraction": counts["both_strikers"] / playing,
        "both_running_strikers_fraction": counts["both_running_strikers"] / playing,
    }


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    keys = ("switches_per_minute", "both_strikers_fraction", "both_running_strikers_fraction")
    return {
        **{key: mean_ci(r[key] for r in runs) for key in keys},
        "goals_for": mean_ci(r["result"]["score"]["A"] for r in runs),
        "goals_against": mean_ci(r["result"]["score"]["B"] for r in runs),
        "playing_seconds": mean_ci(r["playing_seconds"] for r in runs),
    }


def print_report(report: Mapping[str, Any]) -> None:
    """The table of figure (c) from a report (as printed with --json)."""
    s = report["summary"]
    print_header("rUNSWift 2010 (A) v simple (B): role vacillation", report["header"])
    print(
        "| hysteresis | role switches / min PLAYING (median) | both strikers (last role) | "
        "both strikers, both running Role | goals for | goals against |"
    )
    print("|---|---|---|---|---|---|")
    for variant in VARIANTS:
        v = s[variant]
        print(
            f"| {variant} | {fmt_ci(v['switches_per_minute'])} "
            f"({v['switches_per_minute']['median']:.2f}) | "
            f"{fmt_ci(v['both_strikers_fraction'], 3)} | "
            f"{fmt_ci(v['both_running_strikers_fraction'], 3)} | {fmt_ci(v['goals_for'])} | "
            f"{fmt_ci(v['goals_against'])} |"
        )
    print()
    print(
        "per match, mean [95 % bootstrap CI]; PLAYING "
        f"{fmt_ci(s[next(iter(VARIANTS))]['playing_seconds'], 1)} s per match"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_match_arguments(parser)
    args = parser.parse_args(argv)
    header = run_header(args)
    rules = match_rules(args)
    jobs = [(seed, variant, rules) for seed in range(args.seeds) for variant in VARIANTS]
    runs = run_jobs(play_one, jobs, args.workers, quiet=args.json, label="matches", ray=args.ray)
    report = {
        "header": header,
        "summary": {
            variant: summarise([r for r in runs if r["variant"] == variant]) for variant in VARIANTS
        },
        "runs": runs,
    }
    if args.json:
        print(json.dumps(report))
    else:
        print_report(report)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
