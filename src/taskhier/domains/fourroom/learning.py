"""The four-room house as a learning problem, with concurrent X ⊗ Y actions.

The House learns which concurrent goal to choose in each room: it is offered the ⊗ actions
that lead through that room's doorways (and, in the upper-left room, out of the house); X and
Y learn to reach the goals they are given. Two baselines share the environment: flat Q over
the nine joint moves, and a House without concurrency that invokes X and Y one at a time.
Exact values come from dynamic programming over the same dynamics.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping
from typing import Any

import gymnasium as gym

from taskhier.core.actions import NULL, Action, Concurrent, Invoke, Primitive, Scheme
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import Module
from taskhier.domains.fourroom.env import ROOM, SIZE, FourRoomEnv, blocked_x, blocked_y
from taskhier.domains.fourroom.hierarchy import DOWN, LEFT, RIGHT, ROOMS, UP
from taskhier.learning.policy import LearnedPolicy
from taskhier.learning.problem import Problem

Goal = tuple[int, Action]

#: Per room, the (x goal, y goal) pairs of its doorway actions; the upper-left one leaves.
DOORWAYS: dict[str, tuple[tuple[Goal, Goal], ...]] = {
    "lower-left": (((2, NULL), (4, UP)), ((4, RIGHT), (2, NULL))),
    "lower-right": (((7, NULL), (4, UP)), ((5, LEFT), (2, NULL))),
    "upper-right": (((5, LEFT), (7, NULL)), ((7, NULL), (5, DOWN))),
    "upper-left": (((2, NULL), (9, UP)), ((2, NULL), (5, DOWN)), ((4, RIGHT), (7, NULL))),
}
CELLS = [(x, y) for x in range(SIZE) for y in range(SIZE)]


def _reach(target: int) -> Callable[[int], bool]:
    """A goal condition: at `target`, or out of the target's half of the house.

    Leaving the half (only exploration does) ends the child at once instead of leaving it
    pushing into a wall, which its one-coordinate state could not see.
    """

    def reached(position: int) -> bool:
        return position == target or position // ROOM != target // ROOM

    reached.__name__ = f"{target}|out"
    reached.target = target  # type: ignore[attr-defined]
    return reached


def off_target(position: int, goal: Exit | None) -> float:
    """Pseudo-reward: ending anywhere but the goal's target costs the child −100 (in its
    internal values only), so it learns not to leave its half of the house on purpose."""
    target = getattr(goal.when, "target", None) if goal is not None else None
    return 0.0 if target is None or position == target else -100.0


def _only_at(target: int, action: Action) -> Action:
    """The goal's exit action, taken only at the target (out of the half it stays put)."""
    if not isinstance(action, Primitive):
        return action
    value = action.value
    return Primitive(
        action.effector, lambda pos: value if pos == target else 0, name=f"{action.name}@{target}"
    )


def _goal(target: int, action: Action) -> Exit:
    return Exit(_reach(target), _only_at(target, action))


def _goals(options: tuple[Goal, Goal]) -> tuple[tuple[Any, Action | None], ...]:
    return tuple((g.when, g.action) for g in (_goal(v, a) for v, a in options))


def _axis(name: str, sensor: str, lower: Primitive, higher: Primitive) -> Module:
    return Module(
        name,
        inputs=(sensor,),
        partition=lambda v: v // ROOM,
        actions=(lower, higher, NULL),
        policy=LearnedPolicy(),
    )


def _room(cell: tuple[int, int]) -> str:
    return ROOMS[cell[0] // ROOM, cell[1] // ROOM]


def concurrent_house(scheme: Scheme | str = Scheme.ALL) -> Hierarchy:
    """House (learned) → X ⊗ Y (learned); in each room the doorway actions are on offer.

    The House's state is the cell; `FourRoomAbstraction` keys its values by room."""
    x_axis, y_axis = _axis("X", "x", LEFT, RIGHT), _axis("Y", "y", DOWN, UP)
    offered = {
        room: tuple(
            Concurrent(x_axis, y_axis, scheme=scheme, exit=_goals(goals)) for goals in options
        )
        for room, options in DOORWAYS.items()
    }
    house = Module(
        "House",
        inputs=("x", "y"),
        actions=tuple(a for actions in offered.values() for a in actions),
        available=lambda cell: offered[_room(cell)],
        policy=LearnedPolicy(),
    )
    return Hierarchy(house, sensors=("x", "y"))


def sequential_house() -> Hierarchy:
    """The baseline without concurrency: House invokes X or Y alone, with the goals of its
    room's doorways; its state is the cell, since it must know which axis is done."""
    x_axis, y_axis = _axis("X", "x", LEFT, RIGHT), _axis("Y", "y", DOWN, UP)
    offered: dict[str, list[Invoke]] = {}
    made: dict[tuple[str, Goal], Invoke] = {}
    for room, options in DOORWAYS.items():
        for gx, gy in options:
            for axis, goal in ((x_axis, gx), (y_axis, gy)):
                key = (axis.name, goal)
                if key not in made:
                    made[key] = Invoke(axis, _goal(*goal))
                if made[key] not in offered.setdefault(room, []):
                    offered[room].append(made[key])
    house = Module(
        "House",
        inputs=("x", "y"),
        actions=tuple(made.values()),
        available=lambda cell: offered[_room(cell)],
        policy=LearnedPolicy(),
    )
    return Hierarchy(house, sensors=("x", "y"))


class FourRoomAbstraction:
    """The House's completion values depend only on the room under ALL, where every ⊗ ends
    at a doorway (a funnel); under ANY and CONTINUE a ⊗ can end anywhere in the room, so
    they keep the cell. X's and Y's values depend on their own coordinate and goal."""

    def __init__(self, scheme: Scheme | str, sequential: bool = False) -> None:
        self.by_room = Scheme(scheme) is Scheme.ALL and not sequential

    def completion_key(
        self, module: str, params: tuple[Any, ...], action: str, state: Any
    ) -> Hashable:
        if module == "House":
            return (_room(state) if self.by_room else state, action)
        return (state, params, action)

    def leaf_key(self, module: str, action: str, state: Any) -> Hashable:
        return (state, action)


def flat_house() -> Module:
    """One module over the nine joint moves (x and y at once)."""
    moves = []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            moves.append(Concurrent(Primitive("x", dx), Primitive("y", dy)))
    return Module("Flat", inputs=("x", "y"), actions=tuple(moves), policy=LearnedPolicy())


def fourroom_problem(structure: str = "concurrent", scheme: Scheme | str = "all") -> Problem:
    """`structure` is "concurrent" (House → X ⊗ Y) or "sequential" (no concurrency)."""
    if structure == "concurrent":
        hierarchy = concurrent_house(scheme)
    elif structure == "sequential":
        hierarchy = sequential_house()
    else:
        raise ValueError(f"structure must be concurrent or sequential, got {structure!r}")
    return Problem(
        name=f"fourroom-{structure}",
        hierarchy=hierarchy,
        make_env=lambda: FourRoomEnv(max_steps=200),
        sensors=_sensors,
        encode=_encode,
        starts=CELLS,
        place=_place,
        abstraction=FourRoomAbstraction(scheme, sequential=structure == "sequential"),
        optimum=optimal_mean_return(),
        flat=flat_house(),
        pseudo_rewards={"X": off_target, "Y": off_target},
    )


def _encode(command: Mapping[str, Any]) -> Any:
    return FourRoomEnv.encode(dict(command))


def _sensors(obs: Any) -> dict[str, int]:
    return {"x": int(obs[0]), "y": int(obs[1])}


def _place(env: gym.Env[Any, Any], start: tuple[int, int]) -> Any:
    env.unwrapped.position = start  # type: ignore[attr-defined]
    return start


def move(cell: tuple[int, int], dx: int, dy: int) -> tuple[tuple[int, int], bool]:
    """The environment's dynamics: x first, then y; True when the robot leaves the house."""
    x, y = cell
    if not blocked_x(x, y, dx):
        x += dx
    if not blocked_y(x, y, dy):
        y += dy
    return (x, y), y == SIZE


def optimal_values() -> dict[tuple[int, int], float]:
    """Exact optimal return (−steps to leave, joint moves) of every cell, by value iteration."""
    value = dict.fromkeys(CELLS, 0.0)
    while True:
        changed = False
        for cell in CELLS:
            best = max(
                -1.0 + (0.0 if out else value[nxt])
                for dx in (-1, 0, 1)
                for dy in (-1, 0, 1)
                for nxt, out in [move(cell, dx, dy)]
            )
            if best != value[cell]:
                value[cell], changed = best, True
        if not changed:
            return value


def optimal_mean_return() -> float:
    """The exact optimum averaged over the 100 start cells."""
    values = optimal_values()
    return sum(values.values()) / len(values)


def hierarchy_values(scheme: Scheme | str) -> dict[tuple[int, int], float]:
    """Exact optimal values *within* the concurrent hierarchy under one scheme: the House
    chooses among its rooms' doorway actions, and each ⊗ runs X and Y straight to their goals.
    Under CONTINUE a child that exits is invoked again by the House's next decision, which
    must keep the other running: in this house only the same ⊗ does, so the exited child
    takes its exit action again each tick until the other exits too."""
    chosen = Scheme(scheme)
    outcome: dict[tuple[tuple[int, int], int], tuple[float, tuple[int, int], bool]] = {}
    for cell in CELLS:
        room = ROOMS[cell[0] // ROOM, cell[1] // ROOM]
        for index, goals in enumerate(DOORWAYS[room]):
            if chosen is Scheme.CONTINUE:
                outcome[cell, index] = _run_continue(cell, goals)
            else:
                outcome[cell, index] = _run_goals(cell, goals, chosen is Scheme.ALL)
    value = dict.fromkeys(CELLS, -1e9)
    for _ in range(200):
        for cell in CELLS:
            room = ROOMS[cell[0] // ROOM, cell[1] // ROOM]
            value[cell] = max(
                reward + (0.0 if out else value[nxt])
                for i in range(len(DOORWAYS[room]))
                for reward, nxt, out in [outcome[cell, i]]
            )
    return value


def sequential_values() -> dict[tuple[int, int], float]:
    """Exact optimal values within the sequential hierarchy: the House chooses one of its
    room's axis goals, and the axis invoked runs straight to its target, then takes its exit
    action, which takes a tick as every action does (a null one too: the engine's tick
    then commands nothing). A goal that already holds with a null exit is not offered."""
    outcome: dict[tuple[int, int], list[tuple[float, tuple[int, int], bool]]] = {}
    for cell in CELLS:
        goals = {goal for pair in DOORWAYS[_room(cell)] for goal in enumerate(pair)}
        outcome[cell] = [
            _run_axis(cell, axis, target, action)
            for axis, (target, action) in goals
            if isinstance(action, Primitive) or cell[axis] != target
        ]
    value = dict.fromkeys(CELLS, -1e9)
    for _ in range(200):
        for cell in CELLS:
            value[cell] = max(
                reward + (0.0 if out else value[nxt]) for reward, nxt, out in outcome[cell]
            )
    return value


def _run_axis(
    cell: tuple[int, int], axis: int, target: int, action: Action
) -> tuple[float, tuple[int, int], bool]:
    reward = 0.0
    for _ in range(SIZE):
        if cell[axis] == target:
            break
        step = 1 if cell[axis] < target else -1
        cell, out = move(cell, *((step, 0) if axis == 0 else (0, step)))
        reward -= 1.0
        if out:
            return reward, cell, out
    if not isinstance(action, Primitive):
        return reward - 1.0, cell, False
    value = int(action.value)
    cell, out = move(cell, *((value, 0) if axis == 0 else (0, value)))
    return reward - 1.0, cell, out


def hierarchy_mean_return(variant: str) -> float:
    """The best mean return over the 100 start cells that the hierarchy of a `taskhier learn
    fourroom` variant (concurrent-SCHEME or sequential) can reach: what a converged run
    approaches, below the joint-move optimum where the structure forbids it."""
    structure, _, scheme = variant.partition("-")
    if structure == "sequential":
        values = sequential_values()
    elif structure == "concurrent":
        values = hierarchy_values(scheme or "all")
    else:
        raise ValueError(f"unknown fourroom variant {variant!r}")
    return sum(values.values()) / len(values)


def _run_goals(
    cell: tuple[int, int], goals: tuple[Goal, Goal], every: bool
) -> tuple[float, tuple[int, int], bool]:
    (gx, ax), (gy, ay) = goals
    reward = 0.0
    for _ in range(4 * SIZE):
        x, y = cell
        at_x, at_y = x == gx, y == gy
        final = (at_x and at_y) if every else (at_x or at_y)
        dx = _step_to(x, gx, ax, at_x, final, every)
        dy = _step_to(y, gy, ay, at_y, final, every)
        cell, out = move(cell, dx, dy)
        reward -= 1.0
        if out or final:
            return reward, cell, out
    return reward, cell, False


def _run_continue(
    cell: tuple[int, int], goals: tuple[Goal, Goal]
) -> tuple[float, tuple[int, int], bool]:
    """One CONTINUE ⊗ from `cell` until every child has exited in the same tick: a child
    whose goal holds (its target, or out of its half) takes its exit action (at the target
    only), the others step towards their targets. In another room the ⊗ is no longer on
    offer, so the House chooses afresh there (the child still running is interrupted)."""
    (gx, ax), (gy, ay) = goals
    reward = 0.0
    room = _room(cell)
    for _ in range(4 * SIZE):
        x, y = cell
        done_x, done_y = _reach(gx)(x), _reach(gy)(y)
        dx = _exit_step(x, gx, ax) if done_x else (1 if x < gx else -1)
        dy = _exit_step(y, gy, ay) if done_y else (1 if y < gy else -1)
        cell, out = move(cell, dx, dy)
        reward -= 1.0
        if out or (done_x and done_y) or _room(cell) != room:
            return reward, cell, out
    return reward, cell, False


def _exit_step(v: int, goal: int, exit_action: Action) -> int:
    return int(exit_action.value) if v == goal and isinstance(exit_action, Primitive) else 0


def _step_to(v: int, goal: int, exit_action: Action, at: bool, final: bool, every: bool) -> int:
    if at:
        if final or not every:
            return int(exit_action.value) if isinstance(exit_action, Primitive) else 0
        return 0
    return 1 if v < goal else -1
