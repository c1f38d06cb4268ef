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

from taskhier.core.actions import Primitive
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
        if ref.child is None:
            return self.leaf_value(node, ref, state) + completion
        return self.value(ref.child, ref.context, sensors) + completion

    def value(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> float:
        """V(i, s) = max over i's eligible actions of Q(i, s, a) (external values)."""
        key = (node.name, ctx.params, tuple(sensors.values()))
        found = self._memo.get(key)
        if found is not None:
            return found
        refs = self.eligible(node, ctx, sensors)
        if not node.learned:
            state = node.state_of(sensors)
            choice = node.fixed_choice(state, ctx, None)
            best = self.action_value(node, ctx, choice, sensors, internal=False)
        else:
            best = max(self.action_value(node, ctx, r, sensors, internal=False) for r in refs)
        self._memo[key] = best
        return best

    def eligible(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> list[ActionRef]:
        """Actions that may be started: not a child whose termination already holds."""
        out = []
        for ref in node.actions:
            child = ref.child
            if child is not None:
                ex = child.exit_in(ref.context, child.state_of(sensors))
                if ex is not None and ex.action is None:
                    continue
            out.append(ref)
        if not out:
            raise ExecutionError(
                f"{node.name}: no action can be started in state {node.state_of(sensors)!r} "
                "(every child's termination already holds)"
            )
        return out

    def greedy(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> ActionRef:
        """The greedy action of a learned module (internal values)."""
        key = (node.name, ctx.params, tuple(sensors.values()))
        found = self._greedy_memo.get(key)
        if found is None:
            refs = self.eligible(node, ctx, sensors)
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

    def _step(self, ref: ActionRef, state: Any) -> float:
        action = ref.action
        command: dict[str, Any] = {}
        if isinstance(action, Primitive):
            value = action.value
            command[action.effector] = value(state) if callable(value) else value
        obs, reward, terminated, truncated, _ = self.env.step(self.problem.encode(command))
        self.sensors = self.problem.sensors(obs)
        self.terminated = bool(terminated)
        self.truncated = bool(truncated)
        self.steps += 1
        return float(reward)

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
            if ref.child is None:
                reward = self._step(ref, state)
                if self.method == "maxq":
                    key = self.abstraction.leaf_key(node.name, ref.name, state)
                    self.leaves[node.name].update(key, reward, self.alpha)
                    self.clear_memo()
                child_seq, child_reward, child_steps = [before], reward, 1
            else:
                child_seq, child_reward, child_steps = self._run(
                    ref.child, ref.context, ref.action, inner
                )
                if child_steps == 0:
                    raise ExecutionError(
                        f"{node.name}: child {ref.name} ended without acting in state {state!r}"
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
            if ended:
                future = 0.0
            elif node.learned:
                future = max(
                    self.action_value(node, ctx, r, after, True)
                    for r in self.eligible(node, ctx, after)
                )
            else:
                choice = node.fixed_choice(node.state_of(after), ctx, None)
                future = self.action_value(node, ctx, choice, after, True)
            key = (node.state_of(seq[0]), ctx.params, ref.name)
            self.q[node.name].update(key, reward + gamma**steps * future, self.alpha)
            self.clear_memo()
            return
        pseudo = self.problem.pseudo_rewards.get(node.name)
        if ended:
            external = 0.0
            internal = pseudo(node.state_of(after)) if pseudo is not None else 0.0
        else:
            if node.learned:
                best = self.greedy(node, ctx, after)
            else:
                best = node.fixed_choice(node.state_of(after), ctx, None)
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
