"""Module instances: one per invocation path, each with its own runtime state.

The instance tree is unrolled from the hierarchy once, when an engine is built; every tick
only touches the instances that are sensed or active.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from taskhier.core.actions import NULL, Action, Concurrent, Invoke, Null, Primitive, Sequential
from taskhier.core.errors import ExecutionError, module_error
from taskhier.core.exits import Exit
from taskhier.core.module import InstancePolicy, Module
from taskhier.execution.compile import compile_sense
from taskhier.execution.plans import (
    RUNNING,
    SKIPPED,
    STOPPED,
    ConcurrentPlan,
    InvokePlan,
    NullPlan,
    Plan,
    PrimitivePlan,
    SequentialPlan,
)

if TYPE_CHECKING:
    from taskhier.core.hierarchy import Hierarchy
    from taskhier.execution.engine import Engine

STARTED = "started"
ACTIVE = "running"
WAITING = "waiting"
EXITED = "exited"
INTERRUPTED = "interrupted"

_NEVER = -1


class Instance:
    """The running copy of a module at one path (e.g. ``House/X``).

    Public, read-only for users: `path`, `module`, `state`, `block`, `memory`, `active`,
    `call` (the current invocation), `action` (the running action) and `children`.
    """

    __slots__ = (
        "active",
        "block",
        "call",
        "children",
        "decide",
        "decided",
        "engine",
        "exit_found",
        "exiting",
        "exits",
        "lingering",
        "memory",
        "module",
        "name",
        "observe",
        "parent",
        "partition",
        "path",
        "period",
        "plans",
        "prefix",
        "run",
        "running",
        "sense",
        "sensed",
        "sources",
        "started",
        "state",
        "steady",
        "uses_memory",
    )

    def __init__(
        self,
        engine: Engine,
        hierarchy: Hierarchy,
        module: Module,
        name: str,
        parent: Instance | None,
        prefix: str = "",
    ) -> None:
        self.engine = engine
        self.module = module
        self.name = name
        self.parent = parent
        self.path: str = name if parent is None else f"{parent.path}/{name}"
        self.prefix = prefix
        shared = {
            p.name: self._perception(engine, hierarchy, p) for p in module.perception_inputs()
        }
        scopes = hierarchy.scopes(module)
        self.children: dict[str, Instance] = {
            child_name: shared.get(child_name)
            or Instance(
                engine,
                hierarchy,
                child,
                child_name,
                self,
                f"{prefix}{scopes[child_name]}." if scopes.get(child_name) else prefix,
            )
            for child_name, child in hierarchy.children(module).items()
        }
        self.sources: tuple[str | Instance, ...] = tuple(
            self.children[i.name] if isinstance(i, Module) else self.children.get(i, i)
            for i in module.inputs
        )
        self.observe = module.observe
        self.partition = module.partition
        self.uses_memory = module.memory is not None
        self.memory: Any = self._new_memory()
        self.plans: dict[Action, Plan] = {}
        for action in (*module.actions, *(e.action for e in module.exits if e.action)):
            self._plan_for(action)
        self.decide = self._make_decide()
        self.period = module.period
        self.decided = _NEVER
        self.sense: Callable[[], None] = compile_sense(self)
        self.run: Callable[[], int] = self.interpret
        """One tick of this instance; the engine may replace it by a function generated
        for this instance (`execution/codegen.py`) that does the same."""
        self.state: Any = None
        self.block: Any = None
        self.sensed = _NEVER
        self.exits: tuple[Exit, ...] = ()
        self.exit_found: Exit | None = None
        self.call: Invoke | None = None
        self.running: Plan | None = None
        self.lingering: Plan | None = None
        self.exiting = False
        self.started = _NEVER
        """The tick of the last start: the instance's status is `STARTED` in that tick."""
        self.active = False
        self.steady: Plan | None = None
        """The plan the instance runs at every tick it is active, made the running plan by
        `start` (set by the engine: `codegen.Facts.steady`)."""

    # ----------------------------------------------------------------- building
    def _perception(self, engine: Engine, hierarchy: Hierarchy, module: Module) -> Instance:
        """The one instance of a perception module in this scope: made under its first
        reader, read by every other reader in the scope (one filter per robot)."""
        key = (self.prefix, module.name)
        found = engine.perception.get(key)
        if found is None:
            found = Instance(engine, hierarchy, module, module.name, self, self.prefix)
            engine.perception[key] = found
        return found

    def _new_memory(self) -> Any:
        """A fresh memory from the module's factory; a failing factory is a ModuleError."""
        factory = self.module.memory
        if factory is None:
            return None
        try:
            return factory()
        except Exception as error:
            name = self.module.name
            failure = module_error(error, path=self.path, module=name, tick=0, stage="memory")
            raise failure from error

    def _plan_for(self, action: Action) -> Plan:
        plan = self.plans.get(action)
        if plan is not None:
            return plan
        if isinstance(action, Primitive):
            plan = PrimitivePlan(self, action, self.prefix + action.effector, action.value)
        elif isinstance(action, Null):
            plan = NullPlan(self, action)
        elif isinstance(action, Invoke):
            plan = InvokePlan(self, action, self.children[action.instance])
        elif isinstance(action, Sequential):
            kids = [self.children[p.instance] for p in action.parts]
            plan = SequentialPlan(
                self, action, kids, action.parts, action.last_parts, action.choose
            )
        elif isinstance(action, Concurrent):
            invokes = action.invokes()
            leaves = [self._plan_for(p) for p in action.parts if not isinstance(p, Invoke)]
            plan = ConcurrentPlan(
                self,
                action,
                [self.children[p.instance] for p in invokes],
                invokes,
                leaves,
                action.scheme,
            )
        else:
            raise TypeError(f"{self.path}: unknown action kind {action!r}")
        self.plans[action] = plan
        return plan

    def _make_decide(self) -> Callable[[], Plan]:
        module = self.module
        policy = module.policy
        plans = self.plans
        if policy is None:
            only = (
                plans[module.actions[0]]
                if module.actions
                else plans.setdefault(NULL, NullPlan(self, NULL))
            )
            return lambda: only

        unknown = self.unknown
        if isinstance(policy, InstancePolicy):
            choose = policy.choose

            def from_instance() -> Plan:
                action = choose(self)
                plan = plans.get(action)
                if plan is None:
                    raise unknown(action)
                return plan

            return from_instance
        if isinstance(policy, Mapping):
            table = policy

            def from_table() -> Plan:
                try:
                    return plans[table[self.state]]
                except KeyError:
                    raise self.no_entry() from None

            return from_table
        available = module.available
        with_call = module.policy_takes_invocation

        if available is None and not with_call:

            def from_state() -> Plan:
                action = policy(self.state)
                plan = plans.get(action)
                if plan is None:
                    raise unknown(action)
                return plan

            return from_state
        if available is None:

            def from_state_and_call() -> Plan:
                action = policy(self.state, self.call)
                plan = plans.get(action)
                if plan is None:
                    raise unknown(action)
                return plan

            return from_state_and_call

        def checked() -> Plan:
            state = self.state
            action = policy(state, self.call) if with_call else policy(state)
            plan = plans.get(action)
            if plan is None:
                raise unknown(action)
            if action not in available(state):
                raise self.unavailable(action)
            return plan

        return checked

    def unknown(self, action: Any) -> ExecutionError:
        """The error for a policy that chose an action its module does not declare."""
        return ExecutionError(
            f"{self.path}: policy chose {action!r} in state {self.state!r}, which is not "
            f"one of the actions module {self.module.name!r} declares"
        )

    def no_entry(self) -> ExecutionError:
        """The error for a policy table without an action for the current state."""
        return ExecutionError(f"{self.path}: policy table has no action for state {self.state!r}")

    def unavailable(self, action: Action) -> ExecutionError:
        """The error for a policy that chose an action not available in the current state."""
        return ExecutionError(
            f"{self.path}: policy chose {action.name} in state {self.state!r}, but it is "
            "not available there"
        )

    # ----------------------------------------------------------------- control
    def start(self, call: Invoke) -> None:
        """Begin an invocation: the goal joins the module's exits until it ends.

        `on_start` may reset memory the state depends on; an instance already sensed this
        tick is then sensed again so that its state reflects the new invocation.
        """
        if self.active:
            self.interrupt()
        self.call = call
        goal = call.goal
        exits = self.module.exits
        if goal is not None:
            exits = (*exits, goal)
            if goal.action is not None:
                self._plan_for(goal.action)
        self.exits = exits
        self.running = None
        self.lingering = None
        self.exiting = False
        self.started = self.engine.tick_no
        self.active = True
        if self.module.on_start is not None:
            self.module.on_start(self)
            if self.sensed == self.engine.tick_no:
                self.sense()
        elif self.sensed == self.engine.tick_no:
            found = None
            for ex in exits:
                if ex.test(self.state):
                    found = ex
                    break
            self.exit_found = found
        if self.steady is not None:
            self.running = self.steady

    def interpret(self) -> int:
        """One tick of this instance, interpreted: check exits, decide (per mode), step."""
        engine = self.engine
        if self.sensed != engine.tick_no:
            self.sense()
        trace = engine.raw
        slot = -1
        if trace is not None:
            slot = len(trace)
            trace.append(None)
        status = STARTED if self.started == engine.tick_no else ACTIVE
        found = self.exit_found
        plan = self.running
        if plan is None:
            free = True
        elif self.period > 1 and engine.tick_no - self.decided < self.period:
            free = False
        else:
            free = engine.polling or plan.instant
        if found is not None and (free or found.action is None or plan.action is found.action):  # type: ignore[union-attr]
            if found.action is None:
                self._finish()
                if slot >= 0:
                    trace[slot] = (self, self.state, self.block, None, EXITED)  # type: ignore[index]
                return SKIPPED
            chosen = self.plans[found.action]
            self.exiting = True
        elif free:
            chosen = self.decide()
            self.decided = engine.tick_no
            if chosen is not plan:
                self.exiting = False
        else:
            chosen = plan  # type: ignore[assignment]
        if chosen is not plan:
            self._switch(chosen)
        outcome = chosen.step()
        if outcome == RUNNING:
            if slot >= 0:
                trace[slot] = (self, self.state, self.block, chosen.action, status)  # type: ignore[index]
            return RUNNING
        return self.settle(chosen, outcome, slot, status)

    def settle(self, chosen: Plan, outcome: int, slot: int, status: str) -> int:
        """The rest of a tick after the chosen plan stepped without running on: drop a
        finished plan, exit, or re-decide in the same tick when the plan did not act.

        `slot` is this instance's place in the tick's trace (-1 untraced)."""
        engine = self.engine
        trace = engine.raw
        attempts = 0
        while True:
            if not chosen.instant:
                self.running = None
                for kid in chosen.children():
                    if kid.active:
                        self.lingering = chosen
                        break
            if self.exiting and outcome != STOPPED:
                self._finish()
                if slot >= 0:
                    trace[slot] = (self, self.state, self.block, chosen.action, EXITED)  # type: ignore[index]
                return outcome
            if outcome != SKIPPED:
                if slot >= 0:
                    trace[slot] = (self, self.state, self.block, chosen.action, status)  # type: ignore[index]
                return RUNNING
            attempts += 1
            if attempts >= engine.max_redecisions:
                break
            chosen = self.decide()
            self.decided = engine.tick_no
            self.exiting = False
            if chosen is not self.running:
                self._switch(chosen)
            outcome = chosen.step()
            if outcome == RUNNING:
                if slot >= 0:
                    trace[slot] = (self, self.state, self.block, chosen.action, status)  # type: ignore[index]
                return RUNNING
        raise ExecutionError(
            f"{self.path}: in state {self.state!r} the policy kept choosing actions that end "
            f"at once ({engine.max_redecisions} times in tick {engine.tick_no}); the last was "
            f"{chosen.action.name}"
        )

    def _switch(self, plan: Plan) -> None:
        old = self.running
        if old is not None:
            old.interrupt()
        self.running = plan
        plan.start()
        lingering = self.lingering
        if lingering is not None:
            self.lingering = None
            keep = plan.children()
            for kid in lingering.children():
                if kid.active and kid not in keep:
                    kid.interrupt()

    def wait(self) -> None:
        """Run Null this tick because the parent's ALL scheme waits for siblings."""
        if self.running is not None:
            self.running.interrupt()
            self.running = None
        trace = self.engine.raw
        if trace is not None:
            trace.append((self, self.state, self.block, NULL, WAITING))

    def interrupt(self) -> None:
        """Stop this instance and its running subtree, notifying each instance stopped."""
        if not self.active:
            return
        if self.running is not None:
            self.running.interrupt()
            self.running = None
        self._drop_lingering()
        self.active = False
        engine = self.engine
        engine.interruptions += 1
        if engine.raw is not None:
            engine.raw.append((self, self.state, self.block, None, INTERRUPTED))
        if self.module.on_interrupt is not None:
            self.module.on_interrupt(self)
        for listener in engine.interrupt_listeners:
            listener(self)

    def _finish(self) -> None:
        if self.running is not None:
            self.running.interrupt()
            self.running = None
        self._drop_lingering()
        self.active = False

    def _drop_lingering(self) -> None:
        lingering = self.lingering
        if lingering is not None:
            self.lingering = None
            for kid in lingering.children():
                kid.interrupt()

    # ----------------------------------------------------------------- inspection
    @property
    def action(self) -> Action | None:
        """The action this instance is running, if any."""
        return None if self.running is None else self.running.action

    def walk(self) -> list[Instance]:
        """This instance and all below it, depth first."""
        out = [self]
        for child in self.children.values():
            if child.parent is self:
                out.extend(child.walk())
        return out

    def reset(self) -> None:
        """Forget all runtime state (a fresh episode); memory is rebuilt by its factory."""
        self.memory = self._new_memory()
        self.state = self.block = None
        self.sensed = self.decided = self.started = _NEVER
        self.exits = ()
        self.exit_found = None
        self.call = None
        self.running = self.lingering = None
        self.exiting = self.active = False
        for child in self.children.values():
            if child.parent is self:
                child.reset()

    def __repr__(self) -> str:
        return f"<Instance {self.path} state={self.state!r}>"
