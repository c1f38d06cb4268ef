"""Hierarchical learners on a task-hierarchy: MAXQ-Q (Dietterich 2000) and SMDP Q-learning.

Both learn while the engine executes the hierarchy strictly (hierarchical mode: a child runs
until its termination, or until an ancestor's termination holds, which ends it too — the
ancestor-termination rule), one primitive step of the environment per tick. The learner
adds no execution of its own: every learned or hand-coded module gets an `InstancePolicy`
in the learner's engine, and the updates happen at the moments the engine gives: a module
decides (its last primitive, or its ended child, is learned from first), a waiting or
exiting ⊗ child is seen after the tick, an ended child is closed when its parent decides.

- **MAXQ-Q** decomposes values: V(a, s) for primitives (expected reward), and completion
  functions C(i, s, a), the value of finishing module i after a ends. With pseudo-rewards,
  a second table C̃ (internal, what i optimises) is learned beside C (what i reports upward).
  All-states updating also updates C for every state the child passed through.
- **SMDP-Q** learns Q(i, s, a) for each module from the discounted reward a child collected
  and its duration: recursively optimal, with no decomposition, so it keys its values by the
  module's whole state (state abstraction cannot apply to values that include a child's cost).
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import repeat
from operator import add
from typing import Any

from taskhier.core.actions import Concurrent, Invoke, Null, Scheme
from taskhier.core.errors import ExecutionError
from taskhier.core.exits import Exit
from taskhier.execution.instance import Instance
from taskhier.learning.exploration import (
    EpsilonGreedy,
    Exploration,
    epsilon_greedy_index,
    greedy_index,
)
from taskhier.learning.graph import ActionRef, Call, Context, Node, compile_graph, is_learned
from taskhier.learning.problem import NoAbstraction, Problem
from taskhier.learning.rates import Rate
from taskhier.learning.runner import EngineLearner, Slot
from taskhier.learning.tables import LOOPING, UNTRIED_LIMIT, ValueTable, known, stays_a_loop

METHODS = ("maxq", "smdp")
_MISSING = object()


def kept(refs: list[ActionRef], running: list[Invoke | None]) -> list[ActionRef]:
    """Under CONTINUE the children that did not exit keep running: the parent chooses among
    the ⊗ actions that invoke each of them the same way (the engine compares invocations
    by identity), or freely when none does."""
    if not running:
        return refs
    keep = [
        r
        for r in refs
        if r.scheme is Scheme.CONTINUE
        and all(any(inv is call for inv in r.action.invokes()) for call in running)  # type: ignore[attr-defined]
    ]
    return keep or refs


class _Store:
    """The tables of one node, and whether its decisions may take `_decide_leaf` (`quick`)."""

    __slots__ = ("completion", "internal", "leaves", "q", "quick")

    def __init__(
        self, completion: ValueTable, internal: ValueTable | None, leaves: ValueTable, q: ValueTable
    ) -> None:
        self.completion = completion
        self.internal = internal
        self.leaves = leaves
        self.q = q
        self.quick = False


class _Row:
    """The value keys of a leaf-level call's actions in one state, and which of them are
    known self-loops (as of `loops_version`)."""

    __slots__ = ("completion", "leaf", "lookups", "looping", "loops_version", "refs")

    def __init__(self, refs: list[ActionRef], name: str, keys: list[tuple[Any, Any]]) -> None:
        self.refs = refs
        self.completion = [k for k, _ in keys]
        self.leaf = [leaf for _, leaf in keys]
        self.lookups = [(name, k) for k in self.completion]
        self.looping: list[int] = []
        self.loops_version = -1


class HierarchicalLearner(EngineLearner):
    """Learns the policies of the modules whose policy is a `LearnedPolicy`.

    `method` is "maxq" or "smdp"; `alpha` the learning rate, or `rate` its schedule per
    entry visit (which then overrides `alpha`); `all_states` switches on all-states
    updating (MAXQ only). Hand-coded modules in the same hierarchy keep their policy, and
    MAXQ still learns their completion values (policy evaluation).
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
        rate: Rate | None = None,
    ) -> None:
        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
        self.rate = rate = rate or Rate(alpha)
        self.method = method
        self.smdp = method == "smdp"
        self.alpha = rate.alpha
        self.gamma = problem.gamma
        self.all_states = all_states and method == "maxq"
        self.nodes = compile_graph(problem.hierarchy, is_learned)
        self.root = self.nodes[problem.hierarchy.root.name]
        self.abstraction = problem.abstraction if method == "maxq" else NoAbstraction()
        self.completion = {n: ValueTable(f"C[{n}]", rate=rate) for n in self.nodes}
        self.internal = {n: ValueTable(f"C~[{n}]", rate=rate) for n in problem.pseudo_rewards}
        self.leaves = {n: ValueTable(f"V[{n}]", rate=rate) for n in self.nodes}
        self.q = {n: ValueTable(f"Q[{n}]", rate=rate) for n in self.nodes}
        for name, node in self.nodes.items():
            node.store = _Store(
                self.completion[name], self.internal.get(name), self.leaves[name], self.q[name]
            )
            node.store.quick = (
                method == "maxq" and node.simple and node.learned and node.store.internal is None
            )
        self.gamma_once = self.gamma**1
        self.calls: dict[tuple[str, Context], Call] = {}
        self.call_of: dict[Invoke, Call] = {}
        for node in self.nodes.values():
            for ref in node.refs:
                self._index(ref)
        self.root_call = self._call(self.root, Context())
        self.greedy_memo: dict[tuple[Call, tuple[Any, ...]], tuple[int, ActionRef]] = {}
        self.loops: dict[tuple[str, Any], bool] = {}
        self.loops_version = 0
        super().__init__(
            problem,
            problem.hierarchy,
            {node.module: node for node in self.nodes.values()},
            exploration or EpsilonGreedy(0.1),
            seed,
        )
        self.by_instance: dict[Instance, Slot] = {}
        for slot in self.slots:
            self.by_instance[slot.inst] = slot
        for slot in self.slots:
            for ref in slot.node.refs:
                slot.kids[ref.pos] = self._kid_slots(slot, ref)
        self.root_slot = self.by_instance[self.engine.instance(problem.hierarchy.root.name)]
        self.engine.on_interrupt(self._interrupted)
        for module in problem.hierarchy.modules.values():
            if is_learned(module):
                module.policy.bind(self, self.nodes[module.name])  # type: ignore[union-attr]

    # ----------------------------------------------------------------- building
    def _call(self, node: Node, ctx: Context) -> Call:
        return self.calls.setdefault((node.name, ctx), Call(node, ctx))

    def _index(self, ref: ActionRef) -> None:
        if ref.call is not None:
            self.calls.setdefault((ref.call.node.name, ref.call.context), ref.call)
            if isinstance(ref.action, Invoke):
                self.call_of[ref.action] = ref.call
        if isinstance(ref.action, Concurrent):
            for invoke, call in zip(ref.action.invokes(), ref.part_calls, strict=True):
                self.calls.setdefault((call.node.name, call.context), call)
                self.call_of[invoke] = call

    def _kid_slots(self, slot: Slot, ref: ActionRef) -> tuple[Slot, ...]:
        action = ref.action
        children = slot.inst.children
        if isinstance(action, Invoke) and ref.call is not None:
            return (self.by_instance[children[action.instance]],)
        if isinstance(action, Concurrent):
            return tuple(self.by_instance[children[i.instance]] for i in action.invokes())
        return ()

    # ----------------------------------------------------------------- values
    def _state(self, node: Node) -> Any:
        """The node's state in the current view: as the engine sensed it when it has, else
        from the node's state function (for children that are not running)."""
        states = self.states
        state = states.get(node.signature, _MISSING)
        if state is _MISSING:
            state = states[node.signature] = node.state_of(self.sensors)
        return state

    def _keys(self, call: Call, ref: ActionRef, state: Any) -> tuple[Any, Any]:
        """The (completion or Q key, primitive reward key) of one action in one state."""
        row = call.keys.get(state)
        if row is None:
            row = call.keys[state] = [None] * len(call.node.refs)
        keys = row[ref.pos]
        if keys is None:
            node = call.node.name
            params = call.context.params
            if self.smdp:
                keys = row[ref.pos] = ((state, params, ref.name), None)
            else:
                leaf = self.abstraction.leaf_key(node, ref.name, state) if ref.primitive else None
                completion = self.abstraction.completion_key(node, params, ref.name, state)
                keys = row[ref.pos] = (completion, leaf)
        return keys  # type: ignore[no-any-return]

    def _qvalue(self, call: Call, ref: ActionRef, state: Any, internal: bool) -> float:
        store: _Store = call.node.store
        key, leaf = self._keys(call, ref, state)
        loops = self.loops
        if loops and loops.get((call.node.name, key)):
            return LOOPING
        if self.smdp:
            q = store.q
            return q.values.get(key, q.default)
        table = store.internal if internal and store.internal else store.completion
        completion = table.values.get(key, table.default)
        if ref.parts:
            return self._concurrent_value(ref) + completion
        if ref.call is None:
            leaves = store.leaves
            return leaves.values.get(leaf, leaves.default) + completion
        return self._value(ref.call) + completion

    def _internal_values(self, call: Call, refs: list[ActionRef], state: Any) -> list[float]:
        """The internal values of `refs` in the current view, kept until a table below the
        node changes (a leaf-level node's own updates patch them: see `_patch`)."""
        if (
            call.values_view == self.view
            and call.values_version == call.node.version
            and call.values_of is refs
        ):
            return call.values
        if call.node.simple:
            values = self._leaf_values(call, refs, state, True)
        else:
            values = [self._qvalue(call, r, state, True) for r in refs]
        call.values_view, call.values_version = self.view, call.node.version
        call.values_of, call.values = refs, values
        return values

    def _leaf_values(
        self, call: Call, refs: list[ActionRef], state: Any, internal: bool
    ) -> list[float]:
        """The values of a leaf-level node's primitives, in one pass over its tables."""
        store: _Store = call.node.store
        row = call.rows.get(state)
        if row is None or row.refs is not refs:
            row = self._row(call, refs, state)
        if self.smdp:
            q = store.q
            values = list(map(q.values.get, row.completion, repeat(q.default)))
        else:
            table = store.internal if internal and store.internal else store.completion
            leaves = store.leaves
            values = list(
                map(
                    add,
                    map(leaves.values.get, row.leaf, repeat(leaves.default)),
                    map(table.values.get, row.completion, repeat(table.default)),
                )
            )
        if self.loops:
            if row.loops_version != self.loops_version:
                loops = self.loops
                row.looping = [i for i, k in enumerate(row.lookups) if loops.get(k)]
                row.loops_version = self.loops_version
            for i in row.looping:
                values[i] = LOOPING
        return values

    def _row(self, call: Call, refs: list[ActionRef], state: Any) -> _Row:
        """The keys of `refs` in `state`, kept per call and state."""
        row: _Row | None = call.rows.get(state)
        if row is None or row.refs is not refs:
            keys = [self._keys(call, r, state) for r in refs]
            row = call.rows[state] = _Row(refs, call.node.name, keys)
        return row

    def _patch(self, call: Call, key: Any, leaf: Any) -> None:
        """After a leaf-level node's update of `key` (and `leaf`), recompute only the kept
        values that read them: the others are unchanged, bit for bit."""
        refs = call.values_of
        if call.values_view != self.view or refs is None:
            return
        if call.values_version == call.node.version:
            return
        state = self._state(call.node)
        values = call.values
        row = self._row(call, refs, state)
        leaves = row.leaf
        for i, ck in enumerate(row.completion):
            if ck == key or (leaves[i] is not None and leaves[i] == leaf):
                values[i] = self._qvalue(call, refs[i], state, True)
        call.values_version = call.node.version

    def _concurrent_value(self, ref: ActionRef) -> float:
        values = [self._value(call) for call in ref.part_calls]
        if all(call.node.name in self.problem.reward_channels for call in ref.part_calls):
            return sum(values)
        return min(values) if ref.scheme is Scheme.ALL else max(values)

    def _value(self, call: Call) -> float:
        """V(i, s): the external value of the option the module would choose, cached per
        view and version (a value is recomputed only after a table below the node changed).
        With pseudo-rewards the module chooses by its internal values, so its parent must
        count what that choice earns, not the best external value: a shortcut its
        pseudo-reward forbids it is not one it will take. Without pseudo-rewards the two are
        the same, read through (and kept by) `_internal_values`, where the module's own
        decision finds them."""
        node = call.node
        if call.value_view == self.view and call.value_version == node.version:
            return call.value
        state = self._state(node)
        refs = self._options(call, state)
        if self.smdp or not node.store.internal:
            best = max(self._internal_values(call, refs, state))
        else:
            chosen = greedy_index(self._internal_values(call, refs, state))
            if node.simple:
                best = self._leaf_values(call, refs, state, False)[chosen]
            else:
                best = self._qvalue(call, refs[chosen], state, False)
        best = known(best)
        call.value_view, call.value_version, call.value = self.view, node.version, best
        return best

    def _greedy(
        self, call: Call, state: Any, running: list[Invoke | None] | None = None
    ) -> tuple[ActionRef, float]:
        """The greedy action (internal values, an untried action only when none was tried)
        and its internal value (0 when nothing was tried); with `running` children of a
        CONTINUE ⊗, among the ⊗ actions that keep them running."""
        refs = self._options(call, state)
        if running:
            refs = kept(refs, running)
        values = self._internal_values(call, refs, state)
        index = greedy_index(values)
        return refs[index], known(values[index])

    def _options(self, call: Call, state: Any) -> list[ActionRef]:
        """What the module may do: its exit action when an exit with an action holds
        (forced), a hand-coded module's own choice, else the eligible actions."""
        if call.options_view == self.view:
            return call.options
        node = call.node
        ex = call.exit if call.exit_view == self.view else self._exit(call, state)
        if ex is not None and ex.action is not None:
            options = [node.by_action[ex.action]]
        elif not node.learned:
            options = [node.fixed_choice(state, call.context, None)]
        else:
            options = self._eligible(call, state)
        call.options_view, call.options = self.view, options
        return options

    def _eligible(self, call: Call, state: Any) -> list[ActionRef]:
        """Actions that may be started: not a child whose termination already holds."""
        node = call.node
        if node.simple:
            return node.actions
        if call.eligible_view == self.view:
            return call.eligible
        out = []
        allowed = node.module.available
        offered = None if allowed is None else allowed(state)
        for ref in node.actions:
            if offered is not None and ref.action not in offered:
                continue
            if ref.call is not None and self._ended_at_once(ref.call, alone=True):
                continue
            if ref.parts:
                ended = [self._ended_at_once(c) for c in ref.part_calls]
                if all(ended) or (ref.scheme is Scheme.ANY and any(ended)):
                    continue
            out.append(ref)
        if not out:
            raise ExecutionError(
                f"{node.name}: no action can be started in state {state!r} "
                "(every child's termination already holds)"
            )
        call.eligible_view, call.eligible = self.view, out
        return out

    def _ended_at_once(self, call: Call, alone: bool = False) -> bool:
        """Whether invoking the call now would end it at once: its termination holds with no
        exit action, or, for a child invoked `alone` (not in a ⊗), with a null one, which
        would only spend a tick doing nothing and come back to the same decision."""
        fresh = call.exit_view != self.view
        ex = self._exit(call, self._state(call.node)) if fresh else call.exit
        if ex is None:
            return False
        return ex.action is None or (alone and isinstance(ex.action, Null))

    def _exit(self, call: Call, state: Any) -> Exit | None:
        """The exit that holds for the call in the current view (its state there), tested
        once per view: a parent weighing its children and the child itself both ask (they
        read `call.exit` first while it is of this view)."""
        ex = call.node.exit_in(call.context, state)
        call.exit_view, call.exit = self.view, ex
        return ex

    # ----------------------------------------------------------------- public values
    def _at(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> Call:
        self.new_view(sensors)
        return self._call(node, ctx)

    def value(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> float:
        """V(i, s) = max over i's eligible actions of Q(i, s, a) (external values)."""
        return self._value(self._at(node, ctx, sensors))

    def action_value(
        self, node: Node, ctx: Context, ref: ActionRef, sensors: Mapping[str, Any], internal: bool
    ) -> float:
        """Q(i, s, a): V(a, s) + C(i, s, a) for MAXQ, the learned Q for SMDP."""
        call = self._at(node, ctx, sensors)
        return self._qvalue(call, ref, self._state(node), internal)

    def options(self, node: Node, ctx: Context, sensors: Mapping[str, Any]) -> list[ActionRef]:
        """What the module may do in these sensors (see `_options`)."""
        call = self._at(node, ctx, sensors)
        return self._options(call, self._state(node))

    def greedy(
        self,
        node: Node,
        ctx: Context,
        sensors: Mapping[str, Any],
        running: tuple[Invoke | None, ...] = (),
    ) -> ActionRef:
        """The greedy action of a learned module (internal values), as `LearnedPolicy`
        asks for it; kept per sensor values until a table below the module changes. With
        the invocations of `running` children (of a CONTINUE ⊗ that stopped), among the
        ⊗ actions that keep them running."""
        call = self._call(node, ctx)
        if running:
            self.new_view(sensors)
            return self._greedy(call, self._state(node), list(running))[0]
        key = (call, tuple(sensors.values()))
        found = self.greedy_memo.get(key)
        if found is not None and found[0] == node.version:
            return found[1]
        self.new_view(sensors)
        best = self._greedy(call, self._state(node))[0]
        self.greedy_memo[key] = (node.version, best)
        return best

    def run_episode(self, max_steps: int | None = None) -> tuple[float, int]:
        """One learning episode (see `EngineLearner.run_episode`); greedy choices kept for
        evaluations are forgotten, since the values change."""
        self.greedy_memo.clear()
        return super().run_episode(max_steps)

    # ----------------------------------------------------------------- deciding
    def decide(self, inst: Instance) -> Any:
        """The policy of every module in the learner's engine: learn from what the instance
        did since its last decision, then choose (explore) and note what it started."""
        slot = self.by_instance[inst]
        node = slot.node
        state = inst.state
        self.states[node.signature] = state
        if self.flushing:
            return self._flush_choice(slot, inst, state)
        if slot.open:
            if slot.pending is not None:
                if node.store.quick and not slot.lockstep:
                    return self._decide_leaf(slot, state)
                self.settle(slot, False, state)
        else:
            self.open_slot(slot, self.call_of.get(inst.call, self.root_call), False)  # type: ignore[arg-type]
        call = slot.call
        assert call is not None
        if node.learned:
            refs = self._eligible(call, state)
            if slot.continuing:
                refs = kept(refs, [k.inst.call for k in slot.continuing])
            values = self._internal_values(call, refs, state)
            ref = refs[self.exploration.pick(node.name, values, self.rng)]
        else:
            given = None if slot.lockstep or slot is self.root_slot else inst.call
            ref = node.fixed_choice(state, call.context, given)
        self.begin(slot, ref, state)
        return ref.action

    def _decide_leaf(self, slot: Slot, state: Any) -> Any:
        """`decide` at its commonest moment, inline: a leaf-level learned module (every
        action primitive and always available, no pseudo-reward, not in lockstep) learns
        from the primitive that just finished and chooses the next. The same steps in the
        same order as `settle`, `_learn`, `_patch` and `begin` take, so the same values and
        draws: only the kept values whose completion entry the update changed are read
        again (the leaf update, if any, came before they were computed)."""
        call: Call = slot.call  # type: ignore[assignment]
        node = slot.node
        store: _Store = node.store
        ref: ActionRef = slot.pending  # type: ignore[assignment]
        reward = slot.reward
        key, leaf = self._keys(call, ref, slot.pending_state)
        if store.leaves.update(leaf, reward):
            self._changed(node)
        if self.loops.get((node.name, key)) is not False:
            self._note_loop(slot, reward, state, key, False)
        refs = self._options(call, state)
        values = self._internal_values(call, refs, state)
        top = max(values)
        if top <= UNTRIED_LIMIT:
            top = 0.0
        if store.completion.update(key, self.gamma_once * top):
            self._changed(node)
            completions = self._row(call, refs, state).completion
            if key in completions:  # (the move stayed in its state)
                for i, completion in enumerate(completions):
                    if completion == key:
                        values[i] = self._qvalue(call, refs[i], state, True)
            call.values_version = node.version
        slot.total += (self.gamma**slot.duration) * reward
        slot.duration += 1
        actions = node.actions
        if refs is not actions:
            values = self._internal_values(call, actions, state)
        exploration = self.exploration
        if type(exploration) is EpsilonGreedy:
            index = epsilon_greedy_index(values, exploration.epsilon, self.rng)
        else:
            index = exploration.pick(node.name, values, self.rng)
        ref = actions[index]
        slot.start(ref, state, self.sensors, self.tick)
        self.acting.append(slot)
        return ref.action

    def _flush_choice(self, slot: Slot, inst: Instance, state: Any) -> Any:
        """At the end of a truncated episode: learn, but start nothing and draw nothing."""
        if slot.open and slot.pending is not None:
            self.settle(slot, False, state)
        call = slot.call if slot.open else self.call_of.get(inst.call, self.root_call)  # type: ignore[arg-type]
        assert call is not None
        if call.node.learned:
            return self._eligible(call, state)[0].action
        return call.node.fixed_choice(state, call.context, None).action

    def begin(self, slot: Slot, ref: ActionRef, state: Any) -> None:
        """Note the action the slot starts now; open the children it invokes (a child of a
        CONTINUE ⊗ still running under the same invocation goes on; one not chosen again
        is interrupted)."""
        going = set()
        for kid in slot.continuing:
            if ref.parts and any(inv is kid.inst.call for inv in ref.action.invokes()):  # type: ignore[attr-defined]
                going.add(id(kid))
            else:
                self.shut(kid)
        slot.continuing = ()
        slot.start(ref, state, self.sensors, self.tick)
        if ref.call is not None:
            child = slot.kids[ref.pos][0]
            self.open_slot(child, ref.call, False)
            child.channel = slot.channel
        elif ref.parts:
            channels = self.problem.reward_channels
            for kid, call in zip(slot.kids[ref.pos], ref.part_calls, strict=True):
                if id(kid) not in going:
                    self.open_slot(kid, call, True)
                    kid.channel = channels.get(kid.node.name, slot.channel)
            slot.acc_total = 0.0
            slot.acc_steps = 0
            self.owners.append(slot)
        else:
            self.acting.append(slot)

    def _interrupted(self, inst: Instance) -> None:
        """An ancestor's exit or an ANY ⊗ ended the instance; a slot with nothing pending
        (opened, about to be restarted) has nothing to learn from it."""
        slot = self.by_instance.get(inst)
        if slot is not None and slot.open and slot.pending is not None:
            slot.interrupted = True

    # ----------------------------------------------------------------- after a tick
    def after_tick(self) -> None:
        """What the engine did without asking: an ALL ⊗'s child waited at its exit, a
        child took its exit action or ended without one; running parents note their state."""
        now = self.tick
        for slot in list(self.open):
            if slot.tick == now:
                continue
            inst = slot.inst
            pending = slot.pending
            if inst.active:
                if pending is None:
                    continue
                if pending.call is None and not pending.parts:
                    self.states[slot.node.signature] = inst.state
                    self.settle(slot, False, inst.state)
                elif not self.flushing:
                    slot.seq.append(inst.state)
                continue
            if slot.interrupted or slot.exit_taken:
                continue
            call = slot.call
            assert call is not None
            ex = slot.node.exit_in(call.context, inst.state)
            if ex is None or (ex.action is None and not slot.lockstep):
                continue
            self.states[slot.node.signature] = inst.state
            if pending is not None:
                self.settle(slot, False, inst.state)
            if ex.action is not None and not self.flushing:
                ref = slot.node.by_action[ex.action]
                if not ref.primitive:
                    raise ExecutionError(
                        f"{slot.inst.path}: learning supports primitive exit actions only, "
                        f"not {ref.name}"
                    )
                self.begin(slot, ref, inst.state)
                slot.exit_taken = True

    # ----------------------------------------------------------------- learning
    def settle(self, slot: Slot, ended: bool, after: Any = _MISSING) -> None:
        """Learn from the slot's pending action, which has just finished: a primitive
        (its reward is known), an ended child (closed first), or a ⊗ (its children first)."""
        ref = slot.pending
        assert ref is not None and slot.call is not None
        node = slot.node
        if ref.parts:
            kids = [k for k in slot.kids[ref.pos] if k.open]
            keep = ref.scheme is Scheme.CONTINUE and not (self.terminated or self.flushing)
            going = []
            for kid in kids:
                if keep and kid.inst.active and not kid.exit_taken and not kid.interrupted:
                    going.append(kid)
                elif kid.pending is not None:
                    self.settle(kid, kid.exit_taken or self.terminated)
            for kid in kids:
                if kid not in going:
                    self.shut(kid)
            slot.continuing = tuple(going)
            reward, steps = slot.acc_total, slot.acc_steps
            self.owners.remove(slot)
            if steps == 0:
                raise ExecutionError(
                    f"{node.name}: {ref.name} ended without acting in state {slot.pending_state!r}"
                )
        elif ref.call is not None:
            child = slot.kids[ref.pos][0]
            reward, steps = self.close(child, self.terminated or not child.inst.active)
            if steps == 0:
                raise ExecutionError(
                    f"{node.name}: {ref.name} ended without acting in state {slot.pending_state!r}"
                )
        else:
            reward, steps = slot.reward, 1
            key, leaf = self._keys(slot.call, ref, slot.pending_state)
            if not self.smdp and node.store.leaves.update(leaf, reward):
                self._changed(node)
        if not ref.primitive:
            key, leaf = self._keys(slot.call, ref, slot.pending_state)
        if after is _MISSING:
            after = self._state(node)
        if node.learned and not slot.lockstep:
            self._note_loop(slot, reward, after, key, ended)
        self._learn(slot, ref, reward, steps, ended, after, key)
        if node.simple:
            self._patch(slot.call, key, None if self.smdp else leaf)
        slot.total += (self.gamma**slot.duration) * reward
        slot.duration += steps
        slot.pending = None

    def _note_loop(
        self, slot: Slot, reward: float, after: Any, completion: Any, ended: bool
    ) -> None:
        """Keep whether the action just settled (a primitive, a child's invocation or a ⊗)
        is a known self-loop in its state: each time it was taken there, the sensors were
        the same when it ended, at a cost, and the module went on. Such an
        action ranks below every other in greedy choices and targets: the module would
        decide the same again, so repeating it can only lose. (Learned modules outside a
        ⊗ only: a ⊗ child standing still can let its sibling end the ⊗.) `completion` is
        the action's completion (or Q) key in the state it started in. An action that
        `ended` the module is an outcome that did not loop: a rainy move that once
        stayed short of its goal is cleared by the first time it reaches it."""
        key = (slot.node.name, completion)
        was = self.loops.get(key)
        if was is False:
            return
        stayed = not ended and after == slot.pending_state and self.sensors == slot.pending_sensors
        now = stays_a_loop(was, stayed and reward < 0)
        if now != was:
            self.loops[key] = now
            if now or was:
                self.loops_version += 1
                self._changed(slot.node)

    def set_loops(self, loops: dict[Any, bool]) -> None:
        """Put back the known self-loops of a checkpoint (every value is recomputed)."""
        self.loops = dict(loops)
        self.loops_version += 1
        for node in self.nodes.values():
            node.version += 1

    def _changed(self, node: Node) -> None:
        for above in node.upward:
            above.version += 1

    def _exit_action_holds(self, call: Call, state: Any) -> bool:
        """Whether an exit with an exit action holds for the call in `state`, the current
        view's (the call's options in it have just been asked, so it is usually kept)."""
        ex = call.exit if call.exit_view == self.view else self._exit(call, state)
        return ex is not None and ex.action is not None

    def _learn(
        self,
        slot: Slot,
        ref: ActionRef,
        reward: float,
        steps: int,
        ended: bool,
        after: Any,
        first: Any,
    ) -> None:
        """Update the values of `ref`, which just ended, in the states it ran from (the key
        `first` in the state it started in)."""
        call = slot.call
        assert call is not None
        node = call.node
        gamma = self.gamma
        seq = slot.seq
        if self.smdp:
            future = 0.0
            if not ended:
                future = known(
                    max(self._qvalue(call, r, after, True) for r in self._options(call, after))
                )
            if node.store.q.update(first, reward + gamma**steps * future):
                self._changed(node)
            return
        store: _Store = node.store
        pseudo = self.problem.pseudo_rewards.get(node.name)
        if ended:
            external = 0.0
            # An exit action is judged where the exit held, not where it took the module.
            judged = slot.pending_state if slot.exit_taken else after
            internal = pseudo(judged, call.context.goal) if pseudo is not None else 0.0
        else:
            running = [k.inst.call for k in slot.continuing] if slot.continuing else None
            best, internal = self._greedy(call, after, running)
            same = not store.internal
            external = internal if same else known(self._qvalue(call, best, after, False))
            if pseudo is not None and not slot.lockstep and self._exit_action_holds(call, after):
                # The module takes its exit action and ends: what follows is known, not learned
                # (an untried exit read as 0 made a move off target look like a shortcut). A
                # ⊗ child whose exit holds may wait there for its siblings instead.
                leaves = store.leaves
                exit_reward = known(
                    leaves.values.get(self._keys(call, best, after)[1], leaves.default)
                )
                internal = exit_reward + pseudo(after, call.context.goal)
                external = exit_reward
        table = store.completion
        inner = store.internal
        changed = inner is not None and not inner
        # (internal values read C until C~ has an entry: its first one changes them all)
        patchable = not changed and not ended and not node.simple
        if self.all_states and len(seq) > 1:
            rows, pos, update = call.keys, ref.pos, table.update
            updated = set()
            for n, state in enumerate(reversed(seq), 1):
                row = rows.get(state)
                keys = None if row is None else row[pos]
                key = (self._keys(call, ref, state) if keys is None else keys)[0]
                updated.add(key)
                changed |= update(key, gamma**n * external)
                if inner is not None:
                    changed |= inner.update(key, gamma**n * internal)
        else:
            updated = {first}
            n = len(seq) if self.all_states else steps
            changed |= table.update(first, gamma**n * external)
            if inner is not None:
                changed |= inner.update(first, gamma**n * internal)
        if changed:
            kept_now = (
                patchable and call.values_view == self.view and call.values_version == node.version
            )
            self._changed(node)
            if kept_now:
                self._repatch(call, updated, after)

    def _repatch(self, call: Call, updated: set[Any], state: Any) -> None:
        """After an update of a module's own entries `updated`, read again only the kept
        values (computed before it, in this view) that read one of them; the others read
        entries and child values that did not change, so they are the same bit for bit."""
        refs = call.values_of
        assert refs is not None
        values = call.values
        for i, ref in enumerate(refs):
            if self._keys(call, ref, state)[0] in updated:
                values[i] = self._qvalue(call, ref, state, True)
        call.values_version = call.node.version

    # ----------------------------------------------------------------- reporting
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
