"""MAXQ-Q on Taxi-v4 written by hand: the floor that figure 5 measures the engine's MAXQ-Q
learner against.

The loops below are `HierarchicalLearner`'s MAXQ-Q on Dietterich's taxi hierarchy (Root →
Get, Put → Navigate(t), Pickup, Putdown → moves) without the engine, the hierarchy objects
or the modules, for the configuration figure 5 times: state abstraction, all-states
updating, the visits-based rate per entry, ε-greedy with ε = 0.1, γ = 1, no pseudo-rewards.
Every table is a list indexed by the abstract key `TaxiAbstraction` gives:

- V(move) per move, V(pickup | at the passenger), V(putdown | at the destination, at a
  landmark);
- C(Navigate, (row, col, target), move), C(Get, passenger, Navigate(t) | pickup at the
  passenger?), C(Put, destination, Navigate(t) | putdown at the destination?),
  C(Root, (passenger, destination), Get) and C(Root, Put);
- the known self-loops of each completion key (an action that, each time it was taken,
  left the state as it was at a cost ranks below every other).

The same numpy generator draws in the same order (top-down: Root, then Get or Put, then
Navigate), a draw for every decision, Root's one eligible child included; a child whose
goal already holds is not eligible; an untried action is taken first, else the greedy
one (the first of equal values). A child's end updates its own last action towards 0, then
its parent's completion once per state the child passed through (all-states updating: the
abstraction maps every one of them to the same entry), towards the parent's greedy value
in the state the child ended in; the episode's end, terminated or truncated at 200 steps,
learns bottom-up from every open invocation without exploring. `same_decisions` runs this
and the library's learner on one seed and compares every action taken, and `same_values`
every entry of every table (value bit for bit, visits) and every self-loop flag, so the
floor is known to learn what the library learns before it is timed.

Usage: python benchmarks/maxq_by_hand.py [--steps 20000] [--json]   # checks, then times it
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from by_hand import rate, same_actions, train_noting

from taskhier.core.actions import Invoke, Primitive
from taskhier.domains.taxi import taxi_problem
from taskhier.domains.taxi.env import IN_TAXI, LANDMARKS, PICKUP, PUTDOWN
from taskhier.learning.experiment import RunConfig, build_learner
from taskhier.learning.graph import Context
from taskhier.learning.hrl import HierarchicalLearner
from taskhier.learning.rates import TABLED
from taskhier.learning.tables import LOOPING, LOOPING_LIMIT, UNTRIED, UNTRIED_LIMIT

#: The configuration figure 5 trains MAXQ-Q with (`taxi_learning.throughput("maxq")`).
CONFIG = RunConfig("taxi", "dry", "maxq", alpha=0.5)

#: The taxi's cell (row * 5 + col) of each landmark R, G, Y, B.
GOALS = tuple(row * 5 + col for row, col in LANDMARKS)


def untried_first(values: list[float]) -> int:
    """The first action never tried (a known self-loop is not one), else the greedy one."""
    for i, value in enumerate(values):
        if LOOPING_LIMIT < value <= UNTRIED_LIMIT:
            return i
    return values.index(max(values))


def unknown(size: int) -> list[bool | None]:
    """Self-loop flags of `size` keys: None until a key's first outcome."""
    return [None] * size


def run_by_hand(steps: int, seed: int = 0, taken: list[int] | None = None) -> int:
    """Train for at least ``steps`` primitive steps (whole episodes); the steps taken. Each
    env action goes to ``taken`` when given."""
    return _train(steps, seed, taken)[0]


def _train(steps: int, seed: int, taken: list[int] | None) -> tuple[int, dict[str, list[Any]]]:
    """The steps taken and every table (values, visits and loops, by name)."""
    problem = taxi_problem(CONFIG.variant, CONFIG.abstraction)
    assert problem.gamma == 1.0 and not problem.pseudo_rewards and not problem.reward_channels
    rate = CONFIG.make_rate()
    rates = rate.table()
    epsilon = CONFIG.epsilon
    env = problem.make_env()
    step = env.step
    rng = np.random.default_rng(seed)
    uniform, integers = rng.random, rng.integers
    record = taken.append if taken is not None else None
    # The env action of each of Navigate's moves, in its table's order.
    navigate = problem.hierarchy.modules["Navigate"]
    moves = [int(a.value) for a in navigate.actions if isinstance(a, Primitive)]

    # Per observation: the taxi's cell, the passenger, the destination; the Navigate
    # targets Get and Put may start (not the one the taxi is at); whether the taxi is at
    # the passenger, at the destination.
    cell_of = [s // 20 for s in range(500)]
    passenger_of = [s // 4 % 5 for s in range(500)]
    dest_of = [s % 4 for s in range(500)]
    targets = [tuple(t for t in range(4) if GOALS[t] != s // 20) for s in range(500)]
    at_passenger = [int(p < IN_TAXI and GOALS[p] == s // 20) for s, p in enumerate(passenger_of)]
    at_dest = [int(GOALS[d] == s // 20) for s, d in enumerate(dest_of)]
    # Putdown's V key: (at the destination) * 2 + (at a landmark).
    putdown_leaf = [x * 2 + int(s // 20 in GOALS) for s, x in enumerate(at_dest)]

    # Navigate: C and loops at ((target * 25 + cell) * 4 + move), V per move.
    cn, cnv, ln = [UNTRIED] * 400, [0] * 400, unknown(400)
    vn, vnv = [UNTRIED] * 4, [0] * 4
    # Get (g) and Put (p): C and loops of Navigate(t) at (passenger or destination) * 4 + t,
    # of the primitive at (at the passenger / destination); V of Pickup at (at the
    # passenger), of Putdown at (at the destination) * 2 + (at a landmark).
    cg, cgv, lg = [UNTRIED] * 16, [0] * 16, unknown(16)
    cgx, cgxv, lgx = [UNTRIED] * 2, [0] * 2, unknown(2)
    vgx, vgxv = [UNTRIED] * 2, [0] * 2
    cp, cpv, lp = [UNTRIED] * 16, [0] * 16, unknown(16)
    cpx, cpxv, lpx = [UNTRIED] * 2, [0] * 2, unknown(2)
    vpx, vpxv = [UNTRIED] * 4, [0] * 4
    # Root: C and loops of Get at passenger * 4 + destination, of Put at 16.
    cr, crv, lr = [UNTRIED] * 17, [0] * 17, unknown(17)

    def learn(
        values: list[float], visits: list[int], i: int, target: float, times: int = 1
    ) -> None:
        """Update entry `i` towards `target`, `times` times (once per state a child passed
        through, under all-states updating); its n-th update moves it by the n-th rate."""
        value, n = values[i], visits[i]
        for _ in range(times):
            n += 1
            if n == 1:
                value = target
            else:
                value += (rates[n] if n < TABLED else rate(n)) * (target - value)
        values[i], visits[i] = value, n

    def note(loops: list[bool | None], i: int, stayed: bool) -> None:
        """One more outcome of the action at loop key `i` (`stayed`: same state, at a cost)."""
        was = loops[i]
        if was is not False:
            loops[i] = stayed if was is None else was and stayed

    def choose(values: list[float]) -> int:
        """ε-greedy: a random index, else the first untried one, else the first greedy one."""
        if uniform() < epsilon:
            return int(integers(len(values)))
        if min(values) <= UNTRIED_LIMIT:
            return untried_first(values)
        return values.index(max(values))

    def navigate_value(t: int, cell: int) -> float:
        """V(Navigate(t), s): its best move's value, 0 when none was tried."""
        b = (t * 25 + cell) * 4
        best = max(
            LOOPING if ln[b] else vn[0] + cn[b],
            LOOPING if ln[b + 1] else vn[1] + cn[b + 1],
            LOOPING if ln[b + 2] else vn[2] + cn[b + 2],
            LOOPING if ln[b + 3] else vn[3] + cn[b + 3],
        )
        return 0.0 if best <= UNTRIED_LIMIT else best

    def get_values(s: int) -> tuple[list[int], list[float]]:
        """Get's eligible actions in s (targets, then 4 for Pickup) and their values."""
        cell, k = cell_of[s], passenger_of[s] * 4
        options = [*targets[s], 4]
        values = [LOOPING if lg[k + t] else navigate_value(t, cell) + cg[k + t] for t in targets[s]]
        x = at_passenger[s]
        values.append(LOOPING if lgx[x] else vgx[x] + cgx[x])
        return options, values

    def put_values(s: int) -> tuple[list[int], list[float]]:
        """Put's eligible actions in s (targets, then 4 for Putdown) and their values."""
        cell, k = cell_of[s], dest_of[s] * 4
        options = [*targets[s], 4]
        values = [LOOPING if lp[k + t] else navigate_value(t, cell) + cp[k + t] for t in targets[s]]
        x = at_dest[s]
        values.append(LOOPING if lpx[x] else vpx[putdown_leaf[s]] + cpx[x])
        return options, values

    def root_target(s: int) -> tuple[float, tuple[list[int], list[float]]]:
        """Root's greedy value in s, of Get or Put (whichever may be started), and that
        child's options and values in s (which Root's update does not change)."""
        if passenger_of[s] != IN_TAXI:
            k = passenger_of[s] * 4 + dest_of[s]
            found = get_values(s)
        else:
            k = 16
            found = put_values(s)
        if lr[k]:
            return 0.0, found
        best = max(found[1])
        value = (0.0 if best <= UNTRIED_LIMIT else best) + cr[k]
        return (0.0 if value <= UNTRIED_LIMIT else value), found

    done = 0
    episodes = 0
    while done < steps:
        s, _ = env.reset(seed=seed if episodes == 0 else None)
        gained = 0.0  # the episode's rewards so far (their signs tell costs)
        over = False
        child_values = None  # the next child's options and values in s, once known
        while not over:
            # Root decides (one child may be started: Get, or Put once the taxi carries).
            if uniform() < epsilon:
                integers(1)
            root_state, root_gained, root_done = s, gained, done
            # The child's tables, its keys by state, and its primitive.
            if passenger_of[s] != IN_TAXI:
                values_of: Callable[[int], tuple[list[int], list[float]]] = get_values
                c, cv, lc, cx, cxv, lx, vx, vxv = cg, cgv, lg, cgx, cgxv, lgx, vgx, vgxv
                keys, prims, leaves, primitive = passenger_of, at_passenger, at_passenger, PICKUP
                root_key = passenger_of[s] * 4 + dest_of[s]
            else:
                values_of = put_values
                c, cv, lc, cx, cxv, lx, vx, vxv = cp, cpv, lp, cpx, cpxv, lpx, vpx, vpxv
                keys, prims, leaves, primitive = dest_of, at_dest, putdown_leaf, PUTDOWN
                root_key = 16
            child_over = False  # the child's exit holds (or the episode ended)
            terminated = truncated = False
            options, values = values_of(s) if child_values is None else child_values
            while not child_over:
                # Get or Put decides.
                choice = options[choose(values)]
                start, start_gained = s, gained
                if choice < 4:
                    # Navigate(choice) runs until the taxi is at the target.
                    target_cell = GOALS[choice]
                    base = choice * 100
                    b = base + cell_of[s] * 4
                    values = [
                        LOOPING if ln[b] else vn[0] + cn[b],
                        LOOPING if ln[b + 1] else vn[1] + cn[b + 1],
                        LOOPING if ln[b + 2] else vn[2] + cn[b + 2],
                        LOOPING if ln[b + 3] else vn[3] + cn[b + 3],
                    ]
                    a = choose(values)
                    moved = 0
                    while True:
                        action = moves[a]
                        if record is not None:
                            record(action)
                        s2, r, _, truncated, _ = step(action)
                        reward = float(r)
                        done += 1
                        moved += 1
                        gained += reward
                        n = vnv[a] = vnv[a] + 1
                        if n == 1:
                            vn[a] = reward
                        else:
                            vn[a] += (rates[n] if n < TABLED else rate(n)) * (reward - vn[a])
                        i = b + a
                        cell = cell_of[s2]
                        if cell == target_cell:  # the goal holds: the last move ends it
                            if ln[i] is not False:
                                ln[i] = False
                            learn(cn, cnv, i, 0.0)
                            break
                        was = ln[i]
                        if was is not False:
                            stayed = s2 == s and reward < 0
                            ln[i] = stayed if was is None else was and stayed
                        b2 = base + cell * 4
                        values = [
                            LOOPING if ln[b2] else vn[0] + cn[b2],
                            LOOPING if ln[b2 + 1] else vn[1] + cn[b2 + 1],
                            LOOPING if ln[b2 + 2] else vn[2] + cn[b2 + 2],
                            LOOPING if ln[b2 + 3] else vn[3] + cn[b2 + 3],
                        ]
                        top = max(values)
                        target = 0.0 if top <= UNTRIED_LIMIT else top
                        n = cnv[i] = cnv[i] + 1
                        if n == 1:
                            cn[i] = target
                        else:
                            cn[i] += (rates[n] if n < TABLED else rate(n)) * (target - cn[i])
                        if truncated:  # learned from, nothing more is started
                            break
                        if b2 == b:  # the move stayed: its entry in this row changed
                            values[a] = LOOPING if ln[i] else vn[a] + cn[i]
                        if uniform() < epsilon:
                            a = int(integers(4))
                        elif min(values) <= UNTRIED_LIMIT:
                            a = untried_first(values)
                        else:
                            a = values.index(max(values))
                        s, b = s2, b2
                    # The parent learns from Navigate(t) in every state it passed through,
                    # towards its values in s2, which it decides by next (the entry learned
                    # is not read there: Navigate(t) may not be started at its target).
                    k = keys[start] * 4 + choice
                    note(lc, k, s2 == start and gained - start_gained < 0)
                    options, values = values_of(s2)
                    best = max(values)
                    learn(c, cv, k, 0.0 if best <= UNTRIED_LIMIT else best, moved)
                    s = s2
                    child_over = truncated
                else:
                    if record is not None:
                        record(primitive)
                    s2, r, terminated, truncated, _ = step(primitive)
                    reward = float(r)
                    done += 1
                    gained += reward
                    learn(vx, vxv, leaves[s], reward)
                    x = prims[s]
                    if terminated or (passenger_of[s2] == IN_TAXI) == (primitive == PICKUP):
                        # delivered, or the passenger's move ended the child: towards 0
                        note(lx, x, False)
                        learn(cx, cxv, x, 0.0)
                        child_over = True
                    else:
                        note(lx, x, s2 == s and reward < 0)
                        options, values = values_of(s2)
                        best = max(values)
                        learn(cx, cxv, x, 0.0 if best <= UNTRIED_LIMIT else best)
                        values[-1] = LOOPING if lx[x] else vx[leaves[s2]] + cx[x]
                        child_over = truncated
                    s = s2
            # Root learns from its child in every state the child passed through.
            if terminated:
                note(lr, root_key, False)
                best = 0.0
            else:
                note(lr, root_key, s == root_state and gained - root_gained < 0)
                best, child_values = root_target(s)
            learn(cr, crv, root_key, best, done - root_done)
            over = terminated or truncated
        episodes += 1
    tables = {
        "navigate": [cn, cnv, ln, vn, vnv],
        "get": [cg, cgv, lg, cgx, cgxv, lgx, vgx, vgxv],
        "put": [cp, cpv, lp, cpx, cpxv, lpx, vpx, vpxv],
        "root": [cr, crv, lr],
    }
    return done, tables


def run_engine(steps: int, seed: int = 0, taken: list[int] | None = None) -> int:
    """The library's MAXQ-Q learner on the same configuration; its actions go to ``taken``."""
    return _engine(steps, seed, taken).steps


def _engine(steps: int, seed: int, taken: list[int] | None) -> HierarchicalLearner:
    """The library's learner, trained as `run_engine` trains it."""
    learner = build_learner(CONFIG, taxi_problem(CONFIG.variant, CONFIG.abstraction), seed=seed)
    assert isinstance(learner, HierarchicalLearner)
    train_noting(learner, steps, taken)
    return learner


def same_decisions(steps: int, seed: int = 0) -> bool:
    """Whether the hand-written loops and the library's MAXQ-Q learner take the same actions."""
    return same_actions(run_by_hand, run_engine, steps, seed)


def same_values(steps: int, seed: int = 0) -> bool:
    """Whether both learn the same tables: every written entry of every C and V table, with
    its value (bit for bit) and visits, and every known self-loop, under the library's keys."""
    _, mine = _train(steps, seed, None)
    learner = _engine(steps, seed, None)
    theirs = {
        (kind, name): {key: (value, table.visits[key]) for key, value in table.values.items()}
        for kind, tables in (("C", learner.completion), ("V", learner.leaves))
        for name, table in tables.items()
    }
    return bool(_library_keys(mine) == (theirs, learner.loops))


def _library_keys(tables: dict[str, list[Any]]) -> tuple[dict[Any, Any], dict[Any, bool]]:
    """The hand-written tables under the library's keys (`TaxiAbstraction`'s), by
    ("C" or "V", node), each entry's (value, visits), and the known self-loops by (node, key),
    for `same_values`."""
    modules = taxi_problem(CONFIG.variant).hierarchy.modules
    go = modules["Get"].actions[:4]
    moves = [a.name for a in modules["Navigate"].actions]
    keyed: dict[Any, Any] = {
        (kind, n): {} for kind in "CV" for n in ("Root", "Get", "Put", "Navigate")
    }
    loops: dict[Any, bool] = {}

    def put(kind: str, node: str, keys: list[Any], entries: list[Any]) -> None:
        values, visits, *flags = entries
        for i, key in enumerate(keys):
            if visits[i]:
                keyed[(kind, node)][key] = (values[i], visits[i])
            if flags and flags[0][i] is not None:
                loops[(node, key)] = flags[0][i]

    navigate, get, put_, root = (tables[n] for n in ("navigate", "get", "put", "root"))
    params = [Context.of(a).params for a in go if isinstance(a, Invoke)]
    cells = [(row, col) for row in range(5) for col in range(5)]
    put("C", "Navigate", [(*rc, p, m) for p in params for rc in cells for m in moves], navigate[:3])
    put("V", "Navigate", [(m,) for m in moves], navigate[3:])
    children = [(k, a.name) for k in range(4) for a in go]
    for name, found, prim in (("Get", get, "pickup"), ("Put", put_, "putdown")):
        put("C", name, children, found[0:3])
        put("C", name, [(prim, False), (prim, True)], found[3:6])
    put("V", "Get", [("pickup", False), ("pickup", True)], get[6:])
    put("V", "Put", [("putdown", x, y) for x in (False, True) for y in (False, True)], put_[6:])
    put("C", "Root", [(p, d, "Get") for p in range(4) for d in range(4)] + [("Put",)], root)
    return keyed, loops


def rate_by_hand(steps: int, clock: Callable[[], float]) -> float:
    """Primitive steps per second of the hand-written loops."""
    return rate(run_by_hand, steps, clock)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args()
    same = same_decisions(args.steps)
    values = same_values(args.steps)
    by_hand = rate_by_hand(args.steps, time.process_time)
    if args.json:
        result = {"same_decisions": same, "same_values": values, "steps_per_cpu_second": by_hand}
        print(json.dumps(result))
    else:
        print("same decisions as the library's MAXQ-Q learner:", same)
        print("same values:", values)
        print(f"by hand: {by_hand:.0f} steps/s (CPU)")


if __name__ == "__main__":
    main()
