"""Learning episodes executed by the engine: the environment steps on the engine's commands.

A learner gives every module of its hierarchy an `InstancePolicy` in an engine of its own
(strict, hierarchical mode), so that what runs while it learns is exactly what the engine
runs. Its updates wait for the moments the engine gives: an instance deciding again, a ⊗
child seen waiting or exiting after a tick, a parent deciding after its child ended. A
truncated episode ends with one more tick on the final sensors that draws nothing and
starts nothing, so that the engine says which instances the last step ended.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any

import numpy as np

from taskhier.core.errors import ExecutionError
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import InstancePolicy, Module, Policy
from taskhier.execution.engine import Engine, Mode
from taskhier.execution.instance import Instance
from taskhier.learning.exploration import Exploration
from taskhier.learning.graph import ActionRef, Call, Node
from taskhier.learning.problem import Problem


class Deciding:
    """An `InstancePolicy` that hands every decision to a learner's `decide(instance)`."""

    def __init__(self, decide: Any) -> None:
        self.choose = decide


def build_engine(hierarchy: Hierarchy, policies: Mapping[Module, InstancePolicy]) -> Engine:
    """A strict engine in which the given modules decide by the given policies.

    The policies are in place only while the engine is built (an engine keeps the policies
    its modules had then), so the hierarchy's own policies are untouched afterwards.
    """
    saved: dict[Module, Policy | None] = {module: module.policy for module in policies}
    try:
        for module, deciding in policies.items():
            module.set_policy(deciding)
        return Engine(hierarchy, mode=Mode.HIERARCHICAL)
    finally:
        for module, policy in saved.items():
            module.set_policy(policy)


class Slot:
    """One instance of a node in a learner's engine, and what its open invocation has done:
    the action it started (`pending`) in `pending_state` at `tick`, the states it has been
    in since (`seq`), its reward when primitive, its invocation's return and duration, and
    the children of its last CONTINUE ⊗ that are still running (`continuing`), and the
    reward channel it learns from (`channel`: its own, or the ⊗ child's it serves)."""

    __slots__ = (
        "acc_steps",
        "acc_total",
        "call",
        "channel",
        "continuing",
        "duration",
        "exit_taken",
        "inst",
        "interrupted",
        "kids",
        "lockstep",
        "node",
        "open",
        "pending",
        "pending_sensors",
        "pending_state",
        "reward",
        "seq",
        "tick",
        "total",
    )

    def __init__(self, inst: Instance, node: Node) -> None:
        self.inst = inst
        self.node = node
        self.kids: list[tuple[Slot, ...]] = [() for _ in node.refs]
        self.call: Call | None = None
        self.open = False
        self.lockstep = False
        self.pending: ActionRef | None = None
        self.pending_state: Any = None
        self.pending_sensors: Mapping[str, Any] = {}
        self.seq: list[Any] = []
        self.tick = -1
        self.reward = 0.0
        self.exit_taken = False
        self.interrupted = False
        self.total = 0.0
        self.duration = 0
        self.acc_total = 0.0
        self.acc_steps = 0
        self.continuing: tuple[Slot, ...] = ()
        self.channel: str | None = None

    def start(self, ref: ActionRef, state: Any, sensors: Mapping[str, Any], tick: int) -> None:
        """Note `ref` as the action started now, in `state` under `sensors`."""
        self.pending = ref
        self.pending_state = state
        self.pending_sensors = sensors
        self.seq = [state]
        self.tick = tick
        self.exit_taken = False
        self.interrupted = False


class EngineLearner(ABC):
    """Episodes of a learner whose hierarchy runs in its own engine (see the module doc)."""

    def __init__(
        self,
        problem: Problem,
        hierarchy: Hierarchy,
        nodes: Mapping[Module, Node],
        exploration: Exploration,
        seed: int,
    ) -> None:
        self.problem = problem
        self.exploration = exploration
        self.rng = np.random.default_rng(seed)
        deciding = Deciding(self.decide)
        self.engine = build_engine(hierarchy, dict.fromkeys(nodes, deciding))
        self.slots = [
            Slot(inst, nodes[inst.module]) for inst in self.engine.instances if inst.module in nodes
        ]
        self.env = problem.make_env()
        self.env_seed = seed
        self.sensors: Mapping[str, Any] = {}
        self.info: dict[str, Any] = {}
        self.states: dict[Any, Any] = {}
        self.view = 0
        self.tick = 0
        self.flushing = False
        self.terminated = False
        self.truncated = False
        self.steps = 0
        self.episodes = 0
        self.open: list[Slot] = []
        self.acting: list[Slot] = []
        self.owners: list[Slot] = []
        self.root_slot: Slot

    # ----------------------------------------------------------------- hooks
    @abstractmethod
    def decide(self, inst: Instance) -> Any:
        """The action an instance of a learning node takes now."""

    @abstractmethod
    def after_tick(self) -> None:
        """Learn from what the engine did in the tick without asking a policy."""

    @abstractmethod
    def settle(self, slot: Slot, ended: bool, after: Any = ...) -> None:
        """Learn from the slot's pending action, which has just finished."""

    # ----------------------------------------------------------------- slots
    def new_view(self, sensors: Mapping[str, Any]) -> None:
        """New sensor values: states and values are computed afresh for them."""
        self.sensors = sensors
        self.view += 1
        self.states = {}

    def open_slot(self, slot: Slot, call: Call, lockstep: bool) -> None:
        """A new invocation of the slot's instance begins (its parent chose it)."""
        if slot.open:
            self.open.remove(slot)
        slot.open = True
        slot.call = call
        slot.lockstep = lockstep
        slot.pending = None
        slot.exit_taken = False
        slot.interrupted = False
        slot.total = 0.0
        slot.duration = 0
        slot.continuing = ()
        self.open.append(slot)

    def shut(self, slot: Slot) -> None:
        """The slot's invocation is over: its subtask ended (Boltzmann cools)."""
        self.exploration.subtask_ended(slot.node.name)
        slot.open = False
        self.open.remove(slot)

    def close(self, slot: Slot, ended: bool) -> tuple[float, int]:
        """End the slot's invocation, learning from its last action first; return the
        invocation's discounted reward and duration."""
        if slot.pending is not None:
            self.settle(slot, ended)
        self.shut(slot)
        return slot.total, slot.duration

    # ----------------------------------------------------------------- episodes
    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]:
        """One learning episode from a random start; returns (return, primitive steps).

        A root that exits before the environment ends the episode is started again (the
        episode stops there instead once `max_steps` steps have been taken).
        """
        problem, env, engine = self.problem, self.env, self.engine
        seed = self.env_seed if self.episodes == 0 else None
        obs, _ = env.reset(seed=seed)
        sensors = problem.sensors(obs)
        self.terminated = self.truncated = False
        for slot in self.open:
            slot.open = False
        self.open.clear()
        self.acting.clear()
        self.owners.clear()
        engine.reset()
        start = self.steps
        total = 0.0
        root = self.root_slot
        gamma = problem.gamma
        channels = problem.reward_channels
        tick, after_tick = engine.tick, self.after_tick
        step, encode, sense = env.step, problem.encode, problem.sensors
        acting, owners = self.acting, self.owners
        while True:
            self.sensors = sensors  # `new_view`, inline
            self.view += 1
            self.states = {}
            self.tick += 1
            command = tick(sensors)
            after_tick()
            if engine.done and not root.exit_taken:
                total += self._end_root()
                if max_steps is not None and self.steps - start >= max_steps:
                    break
                engine.reset()
                continue
            obs, reward, terminated, truncated, info = step(encode(command))
            self.steps += 1
            reward = float(reward)
            self.info = info
            if channels:
                for slot in acting:
                    if slot.channel is not None:
                        slot.reward = float(info["rewards"][slot.channel])
                    else:
                        slot.reward = reward
            else:
                for slot in acting:
                    slot.reward = reward
            acting.clear()
            for slot in owners:
                slot.acc_total += (gamma**slot.acc_steps) * reward
                slot.acc_steps += 1
            sensors = sense(obs)
            self.terminated = bool(terminated)
            self.truncated = bool(truncated)
            if engine.done:
                self.new_view(sensors)
                total += self._end_root()
                if self.terminated or self.truncated:
                    break
                if max_steps is not None and self.steps - start >= max_steps:
                    break
                engine.reset()
                continue
            if self.terminated or self.truncated:
                total += self._end_episode(sensors)
                break
        self.episodes += 1
        return total, self.steps - start

    def _end_root(self) -> float:
        """The root exited: close it (its descendants were interrupted)."""
        root = self.root_slot
        if not root.open:
            raise ExecutionError(
                f"{root.node.name}: the root terminates at once in state {root.inst.state!r}"
            )
        total, duration = self.close(root, True)
        if duration == 0:
            raise ExecutionError(
                f"{root.node.name}: the root terminates at once in state {root.inst.state!r}"
            )
        return total

    def _end_episode(self, sensors: Mapping[str, Any]) -> float:
        """The environment ended the episode: learn from every open invocation, bottom-up.

        After a truncation one more tick on the final sensors tells which instances the
        last step ended (it learns, but draws nothing and starts nothing)."""
        self.new_view(sensors)
        if not self.terminated:
            self.flushing = True
            try:
                self.tick += 1
                self.engine.tick(sensors)
                self.after_tick()
            finally:
                self.flushing = False
            if self.engine.done:
                return self._end_root()
        root = self.root_slot
        if not root.open:
            return 0.0
        return self.close(root, self.terminated or not root.inst.active)[0]
