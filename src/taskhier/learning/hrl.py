"""Hierarchical learners on a task-hierarchy: MAXQ-Q (Dietterich 2000) and SMDP Q-learning.

Both execute the hierarchy strictly (a child runs until its termination, or until an
ancestor's termination holds, which ends it too — the ancestor-termination rule) while they
learn, one primitive step of the environment at a time.

- **MAXQ-Q** decomposes values: V(a, s) for primitives (expected reward), and completion
  functions C(i, s, a), the value of finishing module i after a ends. With pseudo-rewards,
  a second table C̃ (internal, what i optimises) is learned beside C (what i reports upward).
  All-states updating also updates C for every state the child passed through.
- **SMDP-Q** learns Q(i, s, a) for each module from the discounted reward a child collected
  and its duration: recursively optimal, with no decomposition, so it keys its values by the
  module's whole state (state abstraction cannot apply to values that include a child's cost).
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from typing import Any

import numpy as np

from taskhier.core.actions import Scheme
from taskhier.core.errors import ExecutionError
from taskhier.learning.exploration import EpsilonGreedy, Exploration, greedy_index
from taskhier.learning.graph import ActionRef, Context, Node, compile_graph, is_learned
from taskhier.learning.problem import NoAbstraction, Problem
from taskhier.learning.tables import ValueTable

METHODS = ("maxq", "smdp")

Frame = tuple[Node, Context]


class HierarchicalLearner:
    """Learns the policies of the modules whose policy is a `LearnedPolicy`.

    `method` is "maxq" or "smdp"; `alpha` the learning rate; `all_states` switches on
    all-states updating (MAXQ only). Hand-coded modules in the same hierarchy keep their
    policy, and MAXQ still learns their completion values (policy evaluation).
    """

    def __init__(
        self,
        problem: Problem,
        *,
        method: str = "maxq",
        alpha: float = 0.25,
        exploration: Exploration | None = None,
        all_states: bool = True,
        seed: int = 0,
    ) -> None:
        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
        if not 0 < alpha <= 1:
            raise ValueError(f"alpha must be in (0, 1], got {alpha}")
        self.problem = problem
        self.method = method
        self.alpha = alpha
        self.gamma = problem.gamma
        self.exploration: Exploration = exploration or EpsilonGreedy(0.1)
        self.all_states = all_states and method == "maxq"
        self.rng = np.random.default_rng(seed)
        self.nodes = compile_graph(problem.hierarchy, is_learned)
        self.root = self.nodes[problem.hierarchy.root.name]
        self.abstraction = problem.abstraction if method == "maxq" else NoAbstraction()
        self.completion = {n: ValueTable(f"C[{n}]") for n in self.nodes}
        self.internal = {n: ValueTable(f"C~[{n}]") for n in problem.pseudo_rewards}
        self.leaves = {n: ValueTable(f"V[{n}]") for n in self.nodes}
        self.q = {n: ValueTable(f"Q[{n}]") for n in self.nodes}
        self.env = problem.make_env()
        self.env_seed = seed
        self.sensors: dict[str, Any] = {}
        self.info: dict[str, Any] = {}
        self.terminated = False
        self.truncated = False
        self.steps = 0
        self.episodes = 0
        self._memo: dict[Hashable, float] = {}
        self._greedy_memo: dict[Hashable, ActionRef] = {}
        for module in problem.hierarchy.modules.values():
            policy = module.policy
            if is_learned(module):
                policy.bind(self, self.nodes[module.name])  # type: ignore[union-attr]

    # ----------------------------------------------------------------- values
    def _ckey(self, node: Node, ctx: Context, ref: ActionRef, state: Any) -> Hashable:
        return self.abstraction.completion_key(node.name, ctx.params, ref.name, state)

    def leaf_value(self, node: Node, ref: ActionRef, state: Any) -> float:
        return self.leaves[node.name].get(self.abstraction.leaf_key(node.name, ref.name, state))

    def action_value(
        self, node: Node, ctx: Context, ref: ActionRef, sensors: Mapping[str, Any], internal: bool
    ) -> float:
        """Q(i, s, a): V(a, s) + C(i, s, a) for MAXQ, the learned Q for SMDP."""
        state = node.state_of(sensors)
        if self.method == "smdp":
            return self.q[node.name].get((state, ctx.params, ref.name))
        table = self.internal.get(node.name) if internal else None
        table = table or self.completion[node.name]
        completion = table.get(self._ckey(node, ctx, ref, state))
        if ref.parts:
            return self.concurrent_value(ref, sensors) + completion
        if ref.child is None:
            return self.leaf_value(node, ref, state) + completion
        return self.value(ref.child, ref.context, sensors) + completion

    def concurrent_value(self, ref: ActionRef, sensors: Mapping[str, Any]) -> float:
        """V(⊗, s) from the children's values: their sum with independent rewards; with a
        common reward the slowest child's (ALL) or the fastest child's (ANY, CONTINUE).

        With stochastic durations the min/max of expected values only approximates the
        value of the min/max duration."""
        values = [self.value(child, cctx, sensors) for child, cctx in ref.parts]
        if all(child.name in self.problem.reward_channels for child, _ in ref.parts):
            return sum(values)
        return min(values) if ref.scheme is Scheme.ALL else max(values)

    def value(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> float:
        """V(i, s) = max over i's eligible actions of Q(i, s, a) (external values)."""
        key = (node.name, ctx.params, tuple(sensors.values()))
        found = self._memo.get(key)
        if found is not None:
            return found
        refs = self.options(node, ctx, sensors)
        best = max(self.action_value(node, ctx, r, sensors, internal=False) for r in refs)
        self._memo[key] = best
        return best

    def options(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> list[ActionRef]:
        """What the module may do in this state: its exit action when an exit with an action
        holds (forced), a hand-coded module's own choice, else the eligible actions."""
        state = node.state_of(sensors)
        ex = node.exit_in(ctx, state)
        if ex is not None and ex.action is not None:
            return [node.by_action[ex.action]]
        if not node.learned:
            return [node.fixed_choice(state, ctx, None)]
        return self.eligible(node, ctx, sensors)

    def eligible(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> list[ActionRef]:
        """Actions that may be started: not a child whose termination already holds."""
        out = []
        allowed = node.module.available
        offered = None if allowed is None else allowed(node.state_of(sensors))
        for ref in node.actions:
            if offered is not None and ref.action not in offered:
                continue
            child = ref.child
            if child is not None:
                ex = child.exit_in(ref.context, child.state_of(sensors))
                if ex is not None and ex.action is None:
                    continue
            if ref.parts:
                ended = [self._ended_at_once(c, cctx, sensors) for c, cctx in ref.parts]
                if all(ended) or (ref.scheme is not Scheme.ALL and any(ended)):
                    continue
            out.append(ref)
        if not out:
            raise ExecutionError(
                f"{node.name}: no action can be started in state {node.state_of(sensors)!r} "
                "(every child's termination already holds)"
            )
        return out

    @staticmethod
    def _ended_at_once(node: Node, ctx: Context, sensors: Mapping[str, Any]) -> bool:
        ex = node.exit_in(ctx, node.state_of(sensors))
        return ex is not None and ex.action is None

    def greedy(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> ActionRef:
        """The greedy action of a learned module (internal values)."""
        key = (node.name, ctx.params, tuple(sensors.values()))
        found = self._greedy_memo.get(key)
        if found is None:
            refs = self.options(node, ctx, sensors)
            values = [self.action_value(node, ctx, r, sensors, internal=True) for r in refs]
            found = self._greedy_memo[key] = refs[greedy_index(values)]
        return found

    def clear_memo(self) -> None:
        """Forget cached values and greedy choices after values change (both are keyed by
        the sensors, so while nothing is learned they stay valid across ticks)."""
        self._memo.clear()
        self._greedy_memo.clear()

    # ----------------------------------------------------------------- acting
    def _choose(self, node: Node, ctx: Context, call: Any) -> ActionRef:
        sensors = self.sensors
        if not node.learned:
            return node.fixed_choice(node.state_of(sensors), ctx, call)
        refs = self.eligible(node, ctx, sensors)
        values = [self.action_value(node, ctx, r, sensors, internal=True) for r in refs]
        return refs[self.exploration.pick(node.name, values, self.rng)]

    def _step(self, command: Mapping[str, Any]) -> float:
        obs, reward, terminated, truncated, info = self.env.step(self.problem.encode(command))
        self.sensors = self.problem.sensors(obs)
        self.info = info
        self.terminated = bool(terminated)
        self.truncated = bool(truncated)
        self.steps += 1
        return float(reward)

    def _channel(self, node: Node, reward: float) -> float:
        channel = self.problem.reward_channels.get(node.name)
        return reward if channel is None else float(self.info["rewards"][channel])

    def _ancestor_done(self, stack: tuple[Frame, ...]) -> bool:
        for node, ctx in stack:
            ex = node.exit_in(ctx, node.state_of(self.sensors))
            if ex is not None and ex.action is None:
                return True
        return False

    def _run(
        self, node: Node, ctx: Context, call: Any, stack: tuple[Frame, ...]
    ) -> tuple[list[dict[str, Any]], float, int]:
        """Execute `node` until it terminates; return the states passed, reward and duration."""
        seq: list[dict[str, Any]] = []
        total = 0.0
        duration = 0
        inner = (*stack, (node, ctx))
        while not (self.terminated or self.truncated):
            before = self.sensors
            state = node.state_of(before)
            ex = node.exit_in(ctx, state)
            if (ex is not None and ex.action is None) or self._ancestor_done(stack):
                break
            forced = ex.action if ex is not None else None
            ref = node.by_action[forced] if forced is not None else self._choose(node, ctx, call)
            if ref.child is None and not ref.parts:
                reward = self._step(ref.command(state))
                self._learn_leaf(node, ref, state, reward)
                child_seq, child_reward, child_steps = [before], reward, 1
            else:
                if ref.parts:
                    child_seq, child_reward, child_steps = self._run_concurrent(ref, inner)
                else:
                    assert ref.child is not None
                    child_seq, child_reward, child_steps = self._run(
                        ref.child, ref.context, ref.action, inner
                    )
                if child_steps == 0:
                    raise ExecutionError(
                        f"{node.name}: {ref.name} ended without acting in state {state!r}"
                    )
            ended = ex is not None or self._ends(node, ctx, stack)
            self._learn(node, ctx, ref, child_seq, child_reward, child_steps, ended)
            total += (self.gamma**duration) * child_reward
            duration += child_steps
            seq.extend(child_seq)
            if ex is not None:
                break
        self.exploration.subtask_ended(node.name)
        return seq, total, duration

    def _learn_leaf(self, node: Node, ref: ActionRef, state: Any, reward: float) -> None:
        if self.method == "maxq":
            key = self.abstraction.leaf_key(node.name, ref.name, state)
            self.leaves[node.name].update(key, reward, self.alpha)
            self.clear_memo()

    def _run_concurrent(
        self, ref: ActionRef, stack: tuple[Frame, ...]
    ) -> tuple[list[dict[str, Any]], float, int]:
        """Run a ⊗'s children in lockstep under its scheme; each learns from its own steps."""
        seq: list[dict[str, Any]] = []
        total = 0.0
        duration = 0
        parts = ref.parts
        every = ref.scheme is Scheme.ALL
        while not (self.terminated or self.truncated) and not self._ancestor_done(stack):
            before = self.sensors
            states = [child.state_of(before) for child, _ in parts]
            exits = [c.exit_in(cctx, st) for (c, cctx), st in zip(parts, states, strict=True)]
            at_exit = [ex is not None for ex in exits]
            if every and all(at_exit) and all(ex.action is None for ex in exits if ex):
                break
            if not every and any(ex is not None and ex.action is None for ex in exits):
                break
            final = all(at_exit) if every else any(at_exit)
            chosen: list[ActionRef | None] = []
            for (child, cctx), ex in zip(parts, exits, strict=True):
                if ex is not None and (final or not every):
                    chosen.append(None if ex.action is None else child.by_action[ex.action])
                elif ex is not None:
                    chosen.append(None)
                else:
                    chosen.append(self._choose(child, cctx, None))
            command = ref.command(before)
            for kid, st in zip(chosen, states, strict=True):
                if kid is not None:
                    command.update(kid.command(st))
            reward = self._step(command)
            for (child, cctx), kid, st, ended in zip(parts, chosen, states, at_exit, strict=True):
                if kid is None:
                    continue
                own = self._channel(child, reward)
                self._learn_leaf(child, kid, st, own)
                self._learn(child, cctx, kid, [before], own, 1, ended or self.terminated)
            total += (self.gamma**duration) * reward
            duration += 1
            seq.append(before)
            if final:
                break
        for child, _ in parts:
            self.exploration.subtask_ended(child.name)
        return seq, total, duration

    def _ends(self, node: Node, ctx: Context, stack: tuple[Frame, ...]) -> bool:
        if self.terminated:
            return True
        ex = node.exit_in(ctx, node.state_of(self.sensors))
        return (ex is not None and ex.action is None) or self._ancestor_done(stack)

    def _learn(
        self,
        node: Node,
        ctx: Context,
        ref: ActionRef,
        seq: list[dict[str, Any]],
        reward: float,
        steps: int,
        ended: bool,
    ) -> None:
        after = self.sensors
        gamma = self.gamma
        if self.method == "smdp":
            future = 0.0
            if not ended:
                future = max(
                    self.action_value(node, ctx, r, after, True)
                    for r in self.options(node, ctx, after)
                )
            key = (node.state_of(seq[0]), ctx.params, ref.name)
            self.q[node.name].update(key, reward + gamma**steps * future, self.alpha)
            self.clear_memo()
            return
        pseudo = self.problem.pseudo_rewards.get(node.name)
        if ended:
            external = 0.0
            internal = pseudo(node.state_of(after), ctx.goal) if pseudo is not None else 0.0
        else:
            best = self.greedy(node, ctx, after)
            external = self.action_value(node, ctx, best, after, internal=False)
            internal = self.action_value(node, ctx, best, after, internal=True)
        starts = list(enumerate(reversed(seq), 1)) if self.all_states else [(steps, seq[0])]
        table = self.completion[node.name]
        inner = self.internal.get(node.name)
        for n, sensors in starts:
            ckey = self._ckey(node, ctx, ref, node.state_of(sensors))
            table.update(ckey, gamma**n * external, self.alpha)
            if inner is not None:
                inner.update(ckey, gamma**n * internal, self.alpha)
        self.clear_memo()

    # ----------------------------------------------------------------- episodes
    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]:
        """One learning episode from a random start; returns (return, primitive steps).

        A root that exits before the environment ends the episode is started again.
        """
        seed = self.env_seed if self.episodes == 0 else None
        obs, _ = self.env.reset(seed=seed)
        self.sensors = self.problem.sensors(obs)
        self.terminated = self.truncated = False
        self.clear_memo()
        start = self.steps
        total = 0.0
        while not (self.terminated or self.truncated):
            _, more, steps = self._run(self.root, Context(), None, ())
            total += more
            if steps == 0:
                raise ExecutionError(
                    f"{self.root.name}: the root terminates at once in state "
                    f"{self.root.state_of(self.sensors)!r}"
                )
            if max_steps is not None and self.steps - start >= max_steps:
                break
        self.episodes += 1
        return total, self.steps - start

    def stored_values(self) -> dict[str, int]:
        """How many values each table holds (only written entries count)."""
        tables: list[ValueTable] = []
        if self.method == "smdp":
            tables = list(self.q.values())
        else:
            tables = [*self.completion.values(), *self.internal.values(), *self.leaves.values()]
        return {t.name: len(t) for t in tables if len(t)}

    def tables(self) -> list[ValueTable]:
        """Every table, for checkpoints."""
        return [
            *self.completion.values(),
            *self.internal.values(),
            *self.leaves.values(),
            *self.q.values(),
        ]
