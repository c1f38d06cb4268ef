"""Figure (b) of the rUNSWift issue: polling against strict (hierarchical) execution of the
same hierarchy, with and without disturbances, in the hostile (realistic) world.

The rUNSWift 2010 team (team A) plays the simple team (team B) once per seed in each engine
mode (`RunswiftTeam(mode=...)`: polling, hierarchical) and each condition. Both modes run the
same hierarchy, whose modes have their natural exits (docs/runswift.md, "Exits"). The
disturbances are the simulator's (`taskhier.domains.soccer.sim.disturbances`): drawn per
robot of team A (team blackouts: per team A) from the match seed on the PLAYING clock, so
both modes meet the same schedule, and never told to the team. Conditions:

- ``none``: undisturbed;
- ``disturbed``: all five kinds mixed at the rates of :data:`RATES` (mean seconds of PLAYING
  between two of one robot's: push 60, kidnap 120, GameController blackout 60, dropout 60;
  team blackout 60 per team; bursts 2–6 s; pushes at 1.5 × `PUSH_FALL_FORCE`);
- ``pushes``, ``kidnap``, ``gc-blackout``, ``team-blackout``, ``dropout``: one kind alone, at
  the same rate as in ``disturbed``; each kind's stream is drawn alone, so these are the very
  disturbances of that kind that ``disturbed`` has.

Measured per match, for team A, from the engine's instances after each tick (their `state`
and running child are read, never changed) and the world's truth (read by the benchmark,
never by the team):

- goal difference (A − B), goals for and against, wins / draws / losses;
- *Role stale*: seconds per match (three robots summed) in which a Role instance is active
  and runs another child than Algorithm 1 (`role_tree`; player 1: goalie) picks from the
  Role's current state; *Player stale*: the Player instance's running child differs from
  what its policy (`PLAYER_POLICY`) picks from its current state. The Role decides every
  `BEHAVIOUR_PERIOD` ticks, so polling too may be stale for up to two ticks after a change;
- *Module stale*: seconds per match (three robots summed) in which some module of the robot
  (at any level: player, striker, kick, body, head, ...) runs another action than its own
  policy picks from its current state, and the modules most often stale. The modes' exits
  mirror Algorithm 1 and the Player's policy, so Role and Player stale stay near zero in
  both modes; this is where strict execution's lock-in shows;
- Role decisions per minute of PLAYING (three robots): ticks in which a Role chose;
- time from each disturbance to recovery, per kind. A robot's decisions are *fresh* when
  neither its Player nor its Role is stale (as above). Recovery is the first tick at which:

  * push (timed from the push): the robot stands again and its decisions are fresh;
  * kidnap (from the kidnap): its localiser is within :data:`RECOVERED_POSITION` m and
    :data:`RECOVERED_HEADING` rad of its true pose and its decisions are fresh;
  * GameController blackout (from the burst's end): the game state and penalty its receiver
    holds are the GameController's, and its decisions are fresh;
  * team blackout (for each robot of the team, from the burst's end): it has heard each of
    its field-player teammates since the end, and its decisions are fresh;
  * dropout (from the burst's end): its localiser is within the bounds above (or no worse
    than when the burst began, if it was worse then), and its decisions are fresh.

  A disturbance not recovered from by the end of the match counts as infinitely long (its
  number is reported); medians and 90th percentiles are nearest-rank over every disturbance
  of a kind in all matches, the median's 95 % interval by resampling seeds.

Means carry 95 % bootstrap intervals over seeds. For each disturbed condition the difference
in differences, per seed then bootstrapped over seeds (paired by seed):
(hierarchical_disturbed − hierarchical_none) − (polling_disturbed − polling_none), for goal
difference and stale seconds: how much more the disturbance costs strict execution than
polling (for stale seconds, a positive number; for goal difference, a negative one).

Usage: python benchmarks/runswift_disturbances.py [--seeds 20] [--half-seconds 60]
       [--halves 2] [--workers 2] [--conditions none disturbed ...] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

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

from taskhier.core.actions import Invoke
from taskhier.core.module import InstancePolicy
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftRobot, RunswiftTeam
from taskhier.domains.soccer.runswift.player import PLAYER_POLICY
from taskhier.domains.soccer.sim.disturbances import (
    KINDS,
    TEAM_A,
    Disturbance,
    DisturbanceRates,
    Disturbances,
)
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.world import World
from taskhier.execution.instance import Instance
from taskhier.policies import DecisionTree, role_tree

MODES: Final = ("polling", "hierarchical")
RATES: Final = DisturbanceRates()
#: Condition → the disturbances' rates (None: undisturbed).
CONDITIONS: Final[dict[str, DisturbanceRates | None]] = {
    "none": None,
    "disturbed": RATES,
    "pushes": RATES.only("push"),
    "kidnap": RATES.only("kidnap"),
    "gc-blackout": RATES.only("gc_blackout"),
    "team-blackout": RATES.only("team_blackout"),
    "dropout": RATES.only("dropout"),
}
#: A localiser this close to the truth (m, rad) counts as recovered.
RECOVERED_POSITION: Final = 0.3
RECOVERED_HEADING: Final = 0.3
#: The Player policy's leaf labels → the instance names of the Player's children.
PLAYER_CHILD: Final = {
    "getup": "GetUp",
    "stand_still": "StandStill",
    "ready": "Ready",
    "role": "Role",
    "stand": "Stand",
}
PLAYERS: Final = (1, 2, 3)


def running_child(inst: Instance) -> str | None:
    """The instance name of the child module `inst` runs, if it runs one."""
    action = inst.action
    return action.instance if inst.active and isinstance(action, Invoke) else None


@dataclass
class Pending:
    """A disturbance of one robot not yet recovered from: timed from ``since``, recovered
    once ``recovered(world)`` holds at or after ``since``."""

    kind: str
    since: float
    recovered: Callable[[World], bool]


class Watch:
    """What one match measures of team A after each tick (see the module)."""

    def __init__(self, team: RunswiftTeam, disturbances: Disturbances | None) -> None:
        self.team = team
        self.disturbances = disturbances
        self.player_tree = DecisionTree.parse(PLAYER_POLICY)
        self.algorithm_1 = role_tree()
        self.stale = {"player": 0, "role": 0, "module": 0}
        self.stale_by_module: Counter[str] = Counter()
        self.role_decisions = 0
        self.playing = 0.0
        self.seen = 0
        self.fresh: dict[int, bool] = dict.fromkeys(PLAYERS, True)
        self.pending: list[Pending] = []
        self.recovered: dict[str, list[float]] = {kind: [] for kind in KINDS}

    def __call__(self, world: World) -> None:
        if world.gc.state is GameState.PLAYING:
            self.playing += TICK
        for p in PLAYERS:
            self.fresh[p] = self._decisions(p)
        if self.disturbances is not None:
            events = self.disturbances.events
            for event in events[self.seen :]:
                if event.applied:
                    self._watch(world, event)
            self.seen = len(events)
        still = []
        for pending in self.pending:
            if world.time >= pending.since and pending.recovered(world):
                self.recovered[pending.kind].append(round(world.time - pending.since, 2))
            else:
                still.append(pending)
        self.pending = still

    def _decisions(self, p: int) -> bool:
        """Count robot ``p``'s stale ticks; whether its decisions are fresh."""
        engine = self.team.robots[p].engine
        player = engine.instance(f"GameController/Player{p}")
        role = engine.instance(f"GameController/Player{p}/Role")
        player_stale = role_stale = False
        if player.active and player.state is not None:
            wanted = PLAYER_CHILD[self.player_tree.decide(player.state._asdict())]
            player_stale = running_child(player) != wanted
        self.role_decisions += role.active and role.decided == engine.tick_no
        if role.active and role.state is not None:
            state = role.state._asdict()
            pick = "goalie" if p == 1 else self.algorithm_1.decide(state)
            role_stale = running_child(role) != pick.capitalize()
        self.stale["player"] += player_stale
        self.stale["role"] += role_stale
        modules = set(stale_modules(engine.instance("GameController")))
        self.stale["module"] += bool(modules)
        self.stale_by_module.update(modules)
        return not (player_stale or role_stale)

    def _watch(self, world: World, event: Disturbance) -> None:
        robots = PLAYERS if event.kind == "team_blackout" else (int(event.target[1:]),)
        for p in robots:
            since = event.time if event.end is None else event.end
            recovered = self._recovery(world, event.kind, p, since)
            self.pending.append(Pending(event.kind, since, recovered))

    def _recovery(self, world: World, kind: str, p: int, since: float) -> Callable[[World], bool]:
        """Robot ``p``'s test of recovery from a disturbance of ``kind`` that begins now."""
        robot = self.team.robots[p]
        name = f"A{p}"
        position, heading = RECOVERED_POSITION, RECOVERED_HEADING
        if kind == "dropout":  # back within the bounds, or as good as before the burst
            before = pose_error(robot, world)
            position, heading = max(position, before[0]), max(heading, before[1])

        def localised(world: World) -> bool:
            error = pose_error(robot, world)
            return error[0] <= position and error[1] <= heading

        def standing(world: World) -> bool:
            return world.robots[name].body.fallen is None

        def informed(world: World) -> bool:
            truth = world.robots[name].penalised
            game = robot.game()
            return game.state is world.gc.state and game.penalised == truth

        def heard(world: World) -> bool:
            return all(heard_since(robot, q, since, world.time) for q in robot.field_players)

        inputs = {
            "push": standing,
            "kidnap": localised,
            "gc_blackout": informed,
            "team_blackout": heard,
            "dropout": localised,
        }[kind]
        return lambda world: self.fresh[p] and inputs(world)


def stale_modules(root: Instance) -> Iterator[str]:
    """The modules under ``root`` that run another action than their own policy picks from
    their current state (modules whose policy reads the whole instance, as the Role's, are
    left out: the Role has its own measure). Policies are pure functions of the state, so
    asking them changes nothing."""
    for inst in root.walk():
        if not inst.active or inst.running is None or inst.state is None:
            continue
        module = inst.module
        policy = module.policy
        if policy is None or isinstance(policy, InstancePolicy):
            continue
        if isinstance(policy, Mapping):
            wanted = policy.get(inst.state)
        elif module.policy_takes_invocation:
            wanted = policy(inst.state, inst.call)
        else:
            wanted = policy(inst.state)
        if wanted != inst.action:
            yield module.name


# What the benchmark reads of a robot's beliefs, against the world's truth.


def pose_error(robot: RunswiftRobot, world: World) -> tuple[float, float]:
    """How far (m) and how much turned (rad) the robot's localiser is from its true pose."""
    pose = robot.pose()
    body = world.robots[f"A{robot.player}"].body
    turn = abs(math.remainder(pose.theta - body.theta, 2 * math.pi))
    return math.hypot(pose.x - body.x, pose.y - body.y), turn


def heard_since(robot: RunswiftRobot, teammate: int, since: float, now: float) -> bool:
    """Whether the robot has received a message from ``teammate`` at or after ``since``."""
    board = robot.board()
    age = None if board is None else board.age(teammate, now)
    return age is not None and now - age >= since - 1e-9


def play_one(job: tuple[int, str, str, MatchRules]) -> dict[str, Any]:
    """One match in one mode and condition: outcome, stale seconds, decisions, recoveries."""
    seed, mode, condition, rules = job
    team = RunswiftTeam(mode=mode, seed=seed)
    rates = CONDITIONS[condition]
    disturbances = None if rates is None else Disturbances(seed, rates, TEAM_A)
    watch = Watch(team, disturbances)
    result = play_match(
        team, TEAMS["simple"], rules=rules, seed=seed, on_tick=watch, disturbances=disturbances
    )
    score = result.score
    events = disturbances.events if disturbances is not None else []
    kinds = [k for k in KINDS if rates is not None and rates.interval(k) is not None]
    unrecovered = Counter(p.kind for p in watch.pending)
    return {
        "seed": seed,
        "mode": mode,
        "condition": condition,
        "result": result.to_json(),
        "goal_difference": score["A"] - score["B"],
        "playing_seconds": round(watch.playing, 2),
        "stale_seconds": {k: round(v * TICK, 2) for k, v in watch.stale.items()},
        "stale_seconds_by_module": {
            k: round(v * TICK, 2) for k, v in watch.stale_by_module.most_common()
        },
        "role_decisions_per_minute": watch.role_decisions / max(watch.playing / 60.0, 1e-9),
        "disturbances": {
            kind: {
                "applied": sum(e.kind == kind and e.applied for e in events),
                "skipped": dict(Counter(e.skipped for e in events if e.kind == kind and e.skipped)),
            }
            for kind in kinds
        },
        "recovery": {
            kind: {"seconds": watch.recovered[kind], "unrecovered": unrecovered[kind]}
            for kind in kinds
        },
    }


# --- summaries ----------------------------------------------------------------------------


def nearest_rank(values: Sequence[float], q: float) -> float:
    """The nearest-rank ``q`` quantile of ``values`` (may be infinite); NaN for none."""
    if not values:
        return math.nan
    ordered = sorted(values)
    return ordered[max(0, math.ceil(q * len(ordered)) - 1)]


def _number(value: float) -> float | None:
    """A finite value rounded for JSON; None for an infinite or missing one."""
    return round(value, 3) if math.isfinite(value) else None


def recovery_summary(runs: Sequence[Mapping[str, Any]], kind: str) -> dict[str, Any]:
    """Median (with a 95 % interval from resampling seeds) and p90 of the recovery times of
    ``kind`` over ``runs``; unrecovered ones count as infinite."""
    per_seed = [
        r["recovery"][kind]["seconds"] + [math.inf] * r["recovery"][kind]["unrecovered"]
        for r in runs
    ]
    pooled = [v for values in per_seed for v in values]
    rng = np.random.default_rng(0)
    medians = []
    for _ in range(BOOTSTRAP_RESAMPLES // 5):
        chosen = rng.integers(0, len(per_seed), len(per_seed))
        medians.append(nearest_rank([v for i in chosen for v in per_seed[i]], 0.5))
    known = [m for m in medians if not math.isnan(m)]
    lo, hi = (nearest_rank(known, 0.025), nearest_rank(known, 0.975)) if known else (0.0, 0.0)
    return {
        "n": len(pooled),
        "unrecovered": sum(not math.isfinite(v) for v in pooled),
        "median": _number(nearest_rank(pooled, 0.5)),
        "median_lo": _number(lo) if known else None,
        "median_hi": _number(hi) if known else None,
        "p90": _number(nearest_rank(pooled, 0.9)),
    }


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    scores = [(r["result"]["score"]["A"], r["result"]["score"]["B"]) for r in runs]
    kinds = list(runs[0]["disturbances"]) if runs else []
    return {
        "goal_difference": mean_ci(r["goal_difference"] for r in runs),
        "goals_for": mean_ci(a for a, _ in scores),
        "goals_against": mean_ci(b for _, b in scores),
        "wins_draws_losses": [
            sum(a > b for a, b in scores),
            sum(a == b for a, b in scores),
            sum(a < b for a, b in scores),
        ],
        "role_stale_seconds": mean_ci(r["stale_seconds"]["role"] for r in runs),
        "player_stale_seconds": mean_ci(r["stale_seconds"]["player"] for r in runs),
        "module_stale_seconds": mean_ci(r["stale_seconds"]["module"] for r in runs),
        "stale_seconds_by_module": {
            name: sum(r["stale_seconds_by_module"].get(name, 0.0) for r in runs) / len(runs)
            for name in sorted({n for r in runs for n in r["stale_seconds_by_module"]})
        },
        "role_decisions_per_minute": mean_ci(r["role_decisions_per_minute"] for r in runs),
        "playing_seconds": mean_ci(r["playing_seconds"] for r in runs),
        "disturbances_applied": {
            k: mean_ci(r["disturbances"][k]["applied"] for r in runs) for k in kinds
        },
        "disturbances_skipped": {
            k: dict(sum((Counter(r["disturbances"][k]["skipped"]) for r in runs), Counter()))
            for k in kinds
        },
        "recovery_seconds": {k: recovery_summary(runs, k) for k in kinds},
    }


#: The measures the difference in differences is taken of: label → a run's value.
DID_MEASURES: Final[dict[str, Callable[[Mapping[str, Any]], float]]] = {
    "goal difference": lambda r: r["goal_difference"],
    "Role stale s": lambda r: r["stale_seconds"]["role"],
    "Player stale s": lambda r: r["stale_seconds"]["player"],
    "Module stale s": lambda r: r["stale_seconds"]["module"],
}


def difference_in_differences(
    by: Mapping[tuple[str, str], list[dict[str, Any]]], condition: str
) -> dict[str, Any]:
    """Per measure, the paired (by seed) difference in differences of ``condition`` against
    ``none``, with its bootstrap interval over seeds."""
    cells = {(c, m): {r["seed"]: r for r in by[c, m]} for c in (condition, "none") for m in MODES}
    seeds = sorted(set.intersection(*(set(cell) for cell in cells.values())))
    out = {}
    for label, value in DID_MEASURES.items():

        def cost(
            mode: str, seed: int, value: Callable[[Mapping[str, Any]], float] = value
        ) -> float:
            return value(cells[condition, mode][seed]) - value(cells["none", mode][seed])

        out[label] = mean_ci(cost("hierarchical", s) - cost("polling", s) for s in seeds)
    return out


# --- report -------------------------------------------------------------------------------

ROWS: Final = (
    ("goal difference (A − B) per match", "goal_difference", 2),
    ("goals for per match", "goals_for", 2),
    ("goals against per match", "goals_against", 2),
    ("Role's child ≠ Algorithm 1 on its state, s per match", "role_stale_seconds", 2),
    ("Player's child ≠ its policy on its state, s per match", "player_stale_seconds", 2),
    ("some module's child ≠ its policy on its state, s per match", "module_stale_seconds", 2),
    ("Role decisions per minute of PLAYING (3 robots)", "role_decisions_per_minute", 1),
    ("PLAYING s per match", "playing_seconds", 1),
)


def fmt_recovery(s: Mapping[str, Any]) -> str:
    def num(v: float | None) -> str:
        return "∞" if v is None else f"{v:.2f}"

    if s["n"] == 0:
        return "—"
    return (
        f"{num(s['median'])} [{num(s['median_lo'])}, {num(s['median_hi'])}] / {num(s['p90'])} "
        f"({s['n']}, {s['unrecovered']} unrecovered)"
    )


def print_report(report: Mapping[str, Any]) -> None:
    """The tables of figure (b) from a report (as printed with --json)."""
    print_header(
        "rUNSWift 2010 (A) v simple (B): polling v hierarchical, disturbed", report["header"]
    )
    rates = report["rates"]
    print(
        f"disturbances (team A; mean s of PLAYING between two per robot, team blackouts per "
        f"team): push {rates['push']}, kidnap {rates['kidnap']}, GameController blackout "
        f"{rates['gc_blackout']}, team blackout {rates['team_blackout']}, dropout "
        f"{rates['dropout']}; bursts {rates['burst'][0]:g}–{rates['burst'][1]:g} s; push "
        f"{rates['push_force']:g} N"
    )
    for condition, s in report["summary"].items():
        print()
        print(f"condition: {condition}")
        print()
        print("| mean [95 % bootstrap CI] | polling | hierarchical |")
        print("|---|---|---|")
        for label, key, digits in ROWS:
            p, h = s["polling"][key], s["hierarchical"][key]
            print(f"| {label} | {fmt_ci(p, digits)} | {fmt_ci(h, digits)} |")
        by_module = {
            m: ", ".join(
                f"{name} {seconds:.1f}"
                for name, seconds in sorted(
                    s[m]["stale_seconds_by_module"].items(), key=lambda item: -item[1]
                )[:3]
            )
            or "—"
            for m in MODES
        }
        polling, strict = by_module["polling"], by_module["hierarchical"]
        print(f"| most stale modules, s per match | {polling} | {strict} |")
        wdl = {mode: " / ".join(map(str, s[mode]["wins_draws_losses"])) for mode in MODES}
        print(f"| wins / draws / losses | {wdl['polling']} | {wdl['hierarchical']} |")
        for kind in s["polling"]["disturbances_applied"]:
            p, h = (s[m]["disturbances_applied"][kind] for m in MODES)
            print(f"| {kind} applied per match | {fmt_ci(p, 1)} | {fmt_ci(h, 1)} |")
        for kind in s["polling"]["recovery_seconds"]:
            p, h = (fmt_recovery(s[m]["recovery_seconds"][kind]) for m in MODES)
            print(f"| {kind} → recovered, s: median [CI] / p90 (n) | {p} | {h} |")
    if report["difference_in_differences"]:
        print()
        print(
            "difference in differences, paired by seed: (hierarchical_c − hierarchical_none) − "
            "(polling_c − polling_none), mean [95 % bootstrap CI]"
        )
        print()
        print("| condition c | " + " | ".join(DID_MEASURES) + " |")
        print("|---|" + "---|" * len(DID_MEASURES))
        for condition, did in report["difference_in_differences"].items():
            cells = " | ".join(fmt_ci(did[label], 2) for label in DID_MEASURES)
            print(f"| {condition} | {cells} |")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_match_arguments(parser)
    parser.add_argument(
        "--conditions",
        nargs="+",
        choices=list(CONDITIONS),
        default=["none", "disturbed"],
        metavar="C",
        help=f"any of {', '.join(CONDITIONS)} (default: none disturbed)",
    )
    args = parser.parse_args(argv)
    header = run_header(args)
    rules = match_rules(args)
    conditions = list(dict.fromkeys(args.conditions))
    jobs = [
        (seed, mode, condition, rules)
        for seed in range(args.seeds)
        for condition in conditions
        for mode in MODES
    ]
    runs = run_jobs(play_one, jobs, args.workers, quiet=args.json, label="matches", ray=args.ray)
    by: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in runs:
        by.setdefault((r["condition"], r["mode"]), []).append(r)
    report = {
        "header": header,
        "rates": RATES.as_json(),
        "recovered_within": {"position_m": RECOVERED_POSITION, "heading_rad": RECOVERED_HEADING},
        "summary": {c: {mode: summarise(by[c, mode]) for mode in MODES} for c in conditions},
        "difference_in_differences": {
            c: difference_in_differences(by, c)
            for c in conditions
            if c != "none" and "none" in conditions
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
