"""Compiled execution: one `run()` generated per instance, and one `go()` per leaf plan.

`Instance.interpret` and the plans' `step` methods are the reference: they decide at every
tick what kind of module, mode, policy and action they have. What is known when the engine
is built is decided here once instead, and the code that remains is generated as source
text, so each instance's tick is one Python function without loops over inputs, without
branches for other modes or for tracing, with the policy call and the sensing inlined, and
with the bodies of the children it runs inlined too where they are known (`Builder`). The
cases a tick rarely meets (an action ending, re-deciding in the same tick, interruptions)
stay in the shared methods (`Instance.settle`, `_switch`, `start`, `interrupt`), and a tick in
which an exit holds is interpreted (`Instance.interpret`).

Each generated function is a closure over the objects it runs for (``inst`` and, for
inlined code, ``i0_inst`` …), and its factory's globals map its line numbers to the
instance and the stage of the user's function called there (`__stages__`), so that
`failures.locate` can name both for a failure.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any, cast

from taskhier.core.actions import Action, Concurrent, Invoke, Null, Primitive, Scheme, Sequential
from taskhier.core.module import InstancePolicy
from taskhier.execution.clock import StepClock
from taskhier.execution.compile import (
    GENERATED,
    SOURCE,
    Source,
    sense_lines,
)
from taskhier.execution.failures import explain
from taskhier.execution.instance import ACTIVE, STARTED
from taskhier.execution.plans import (
    ConcurrentPlan,
    InvokePlan,
    NullPlan,
    Plan,
    PrimitivePlan,
)

if TYPE_CHECKING:
    from taskhier.execution.engine import Engine
    from taskhier.execution.instance import Instance


def generated_source(function: Callable[..., Any]) -> str:
    """The source text of a generated function (to read what an instance's tick does)."""
    factory = str(function.__globals__[SOURCE]).splitlines()[1:-1]  # without the factory
    return "\n".join(line[4:] for line in factory) + "\n"


class Variants:
    """An engine's generated functions, untraced and traced, each set built when first used.

    A parent's function calls (or contains) its children's functions, so switching tracing
    means swapping every instance's `run` and every plan's `go` together (`use`)."""

    def __init__(self, engine: Engine, facts: Facts) -> None:
        self.engine = engine
        self.facts = facts
        self._built: dict[bool, Builder] = {}

    def use(self, traced: bool) -> None:
        """Install the traced or untraced functions (generating them the first time)."""
        built = self._built.get(traced)
        if built is None:
            built = self._built[traced] = Builder(self.engine, self.facts, traced)
        else:
            for inst, run in built.runs:
                inst.run = run
                for plan in inst.plans.values():  # a goal's plan made since steps itself
                    plan.go = built.goes.get(plan, plan.step)
        self.engine._fast_tick = built.tick
        self.engine._bind_tick()


def compile_engine(engine: Engine, facts: Facts) -> Variants:
    """Replace every instance's `run` and its leaf plans' `go` by generated functions (traced
    as the engine is); the variants returned switch tracing later."""
    variants = Variants(engine, facts)
    variants.use(engine.tracing)
    return variants


# ----------------------------------------------------------------------- facts
class Facts:
    """What the structure of the instance tree proves, worked out once per engine.

    - `calls[inst]`: every invocation that may start the instance (its goals add exits);
    - `checked`: the instances whose primitive writes must look for a second writer, those
      below a ⊗ whose branches may command one effector; under every other ⊗ the branches
      are disjoint, so no effector can be written twice in a tick;
    """

    def __init__(self, root: Instance) -> None:
        self.calls: dict[Instance, list[Invoke]] = {inst: [] for inst in root.walk()}
        self.calls[root].append(Invoke(root.module))
        for inst in root.walk():  # parents first: a goal's action may invoke grandchildren
            for action in self.actions(inst):
                for call in _invocations(action):
                    self.calls[inst.children[call.instance]].append(call)
        self._reach: dict[Instance, frozenset[str]] = {}
        self.checked: set[Instance] = set()
        for inst in root.walk():
            for action in self.actions(inst):
                if isinstance(action, Concurrent) and not self._disjoint(inst, action):
                    self.checked.update(inst.walk())

    def actions(self, inst: Instance) -> list[Action]:
        """Every action the instance may run: its own, its exits' and its goals' actions."""
        found = list(_own_actions(inst))
        for call in self.calls[inst]:
            if call.goal is not None and call.goal.action is not None:
                found.append(call.goal.action)
        return found

    def goals(self, inst: Instance) -> bool:
        """Whether an invocation that may start the instance has a goal."""
        return any(c.goal is not None for c in self.calls[inst])

    def may_exit(self, inst: Instance) -> bool:
        """Whether any exit can hold for the instance (its module's or a goal)."""
        return bool(inst.module.exits) or any(c.goal is not None for c in self.calls[inst])

    def reach(self, inst: Instance) -> frozenset[str]:
        """Every effector the instance and its descendants may command (scopes applied)."""
        found = self._reach.get(inst)
        if found is None:
            self._reach[inst] = frozenset()  # the hierarchy is acyclic; this only guards
            out: set[str] = set()
            for action in self.actions(inst):
                out |= self._effectors(inst, action)
            found = self._reach[inst] = frozenset(out)
        return found

    def _effectors(self, inst: Instance, action: Action) -> frozenset[str]:
        if isinstance(action, Primitive):
            return frozenset((inst.prefix + action.effector,))
        if isinstance(action, Invoke):
            return self.reach(inst.children[action.instance])
        if isinstance(action, Sequential | Concurrent):
            out: set[str] = set()
            for part in _parts(action):
                out |= self._effectors(inst, part)
            return frozenset(out)
        return frozenset()

    def _disjoint(self, inst: Instance, action: Concurrent) -> bool:
        seen: set[str] = set()
        for part in action.parts:
            effectors = self._effectors(inst, part)
            if not seen.isdisjoint(effectors):
                return False
            seen |= effectors
        return True

    def steady(self, inst: Instance, polling: bool) -> Plan | None:
        """The plan the instance runs at every tick while it is active, when it has one: a
        module without a policy or exits, deciding every tick by polling, whose one action
        lasts a tick (so `Instance.start` can make it the running plan at once)."""
        module = inst.module
        if not polling or module.period != 1 or module.policy is not None:
            return None
        if self.may_exit(inst) or not self.instant_only(inst):
            return None
        return inst.decide()

    def instant_only(self, inst: Instance) -> bool:
        """Whether every action the instance may run lasts one tick and always acts."""
        return all(_instant(a) for a in self.actions(inst))


def _own_actions(inst: Instance) -> Iterable[Action]:
    yield from inst.module.actions
    for ex in inst.module.exits:
        if ex.action is not None:
            yield ex.action


def _parts(action: Sequential | Concurrent) -> tuple[Action, ...]:
    if isinstance(action, Sequential):
        return (*action.parts, *action.last_parts)
    return action.parts


def _invocations(action: Action) -> tuple[Invoke, ...]:
    if isinstance(action, Invoke):
        return (action,)
    if isinstance(action, Sequential | Concurrent):
        return tuple(p for p in _parts(action) if isinstance(p, Invoke))
    return ()


def _instant(action: Action) -> bool:
    if isinstance(action, Primitive | Null):
        return True
    return isinstance(action, Concurrent) and action.scheme is Scheme.ALL and not action.invokes()


# ----------------------------------------------------------------------- building
#: The longest body (in lines) inlined into its caller; a longer one is called instead.
INLINE_LINES = 400
#: How long a function may grow by inlining before the rest of its callees are called.
HOST_LINES = 1500

Body = tuple[Source, dict[str, Any]]
#: The key of the bodies of instances entered by an ALL ⊗ (`Builder._run`).
ENTERED = "entered"


class Builder:
    """One variant (traced or not) of every generated function of an engine, built children
    first; each function's source is kept so that its callers can inline it.

    Where the callee is known when the engine is built (a module's only action, a ⊗'s
    children, each action a policy may choose, an input instance's sensing), the callee's
    body is written into the caller instead of a call, so a chain such as walk → legs →
    motors is one function.
    The callee keeps its own function for the callers that are not generated (`settle`,
    a ⊕, a goal's action).
    """

    def __init__(self, engine: Engine, facts: Facts, traced: bool) -> None:
        self.engine = engine
        self.facts = facts
        self.traced = traced
        self.bodies: dict[object, Body] = {}  # by instance (its run) and plan (its go)
        self.senses: dict[Instance, Body] = {}
        self.runs: list[tuple[Instance, Callable[[], int]]] = []
        self.goes: dict[Plan, Callable[[], int]] = {}
        for inst in reversed(engine.root.walk()):  # children first
            checked = inst in facts.checked
            for plan in inst.plans.values():
                plan.go = plan.step
                self._plan(plan, checked)
                self.goes[plan] = plan.go
            inst.run = self._run(inst, checked)
            self.runs.append((inst, inst.run))
        self.tick = self._tick()
        self.bodies.clear()  # the sources served inlining; 600 engines must not keep them
        self.senses.clear()

    # ------------------------------------------------------------------- helpers
    def _fits(self, key: object, src: Source, longest: int = INLINE_LINES) -> bool:
        """Whether the body generated for `key` is known and short enough to inline."""
        body = self.bodies.get(key)
        if body is None:
            return False
        size = len(body[0].lines)
        return size <= longest and len(src.lines) + size <= HOST_LINES

    def _call(
        self,
        src: Source,
        env: dict[str, Any],
        key: object,
        function: Callable[[], int],
        out: str,
        longest: int = INLINE_LINES,
    ) -> int | None:
        """Lines that set `out` to what `function()` returns: its body inlined when known
        and short enough (`longest` lines), else a call. An inlined body whose result is
        always one number leaves `out` unset and returns that number (None otherwise)."""
        if self._fits(key, src, longest):
            body, mine = self.bodies[key]
            value = body.constant()
            size = len(src.lines)
            body.inline(src, env, mine, out, constant=value is not None)
            if len(src.lines) == size:
                src.add("pass")
            return value
        name = f"f{len(env)}"
        env[name] = function
        src.add(f"{out} = {name}()")
        return None

    def _call_of(self, inst: Instance) -> Invoke | None:
        """The one invocation that can start the instance, if there is only one."""
        calls = self.facts.calls[inst]
        return calls[0] if len(calls) == 1 else None

    def _sense(self, src: Source, env: dict[str, Any], inst: Instance) -> None:
        """The sensing of an input instance, inlined (as its `sense()` does it)."""
        found = self.senses.get(inst)
        if found is None:
            body = Source("def sense():")
            mine: dict[str, Any] = {"inst": inst, "engine": self.engine}
            may_exit = self.facts.may_exit(inst)
            call = self._call_of(inst)
            goals = self.facts.goals(inst)
            sense_lines(
                body,
                mine,
                inst,
                may_exit=may_exit,
                call=call,
                sense=self._sense,
                goals=goals,
                keep_state=False,
            )
            body.build("sense", f"{GENERATED}sense {inst.path}>", mine)
            found = self.senses[inst] = (body, mine)
        found[0].inline(src, env, found[1], "_")

    def _build(
        self, src: Source, env: dict[str, Any], key: object, name: str, title: str
    ) -> Callable[[], int]:
        function: Callable[[], int] = src.build(name, f"{GENERATED}{title}>", env)
        self.bodies[key] = (src, env)
        return function

    # ------------------------------------------------------------------- the tick
    def _tick(self) -> Callable[[Mapping[str, Any]], dict[str, Any]]:
        """`Engine.tick` for this engine, with the root's run inlined: the tick number,
        sensors, command and trace are locals from the start, and a `StepClock` (the
        default) is advanced without a call (any other clock is called)."""
        engine = self.engine
        root = engine.root
        env: dict[str, Any] = {
            "engine": engine,
            "root": root,
            "root_call": engine._root_call,
            "StepClock": StepClock,
            "explain": explain,
        }
        src = Source("def tick(sensors):")
        src.add("if engine.done: engine._halted()")
        src.add("engine.tick_no = tick = engine.tick_no + 1")
        src.add("clock = engine.clock")
        src.block("if clock.__class__ is StepClock:")
        src.add("clock.count = count = clock.count + 1")
        src.add("engine.time = now = count * clock.period")
        src.end()
        src.add("else: engine.time = now = clock.tick()")
        src.add("engine.sensors = sensors")
        src.add("engine.command = command = {}")
        if self.traced:  # the record is made here, its command copied by `record()`
            env["new"] = object.__new__
            env["Recorded"] = engine._record_type
            src.add("engine.raw = trace = []")
            src.add("append = trace.append")
            src.add("engine._record = record = new(Recorded)")
            src.add("record._tick = tick")
            src.add("record._time = now")
            src.add("record._nodes = trace")
            src.add("record._command = None")
        src.block("try:")
        src.add("if not root.active: root.start(root_call)")
        value = self._call(src, env, root, root.run, "result", HOST_LINES)  # its only caller
        if value is None:
            src.add("if result: engine.done = True")
        elif value:
            src.add("engine.done = True")
        src.end()
        src.block("except Exception as error:")
        src.add("failure = explain(error, tick)")
        src.add("if failure is None: raise")
        src.add("raise failure from error")
        src.end()
        src.add("return command")
        src.needs.clear()  # the prologue's names are this function's own locals
        kind = "traced tick" if self.traced else "tick"
        function = src.build("tick", f"{GENERATED}{kind} {root.path}>", env)
        return cast(Callable[[Mapping[str, Any]], dict[str, Any]], function)

    # ------------------------------------------------------------------- plans
    def _plan(self, plan: Plan, checked: bool) -> None:
        if isinstance(plan, InvokePlan):
            plan.go = plan.child.run
            body = self.bodies.get(plan.child)
            if body is not None:
                self.bodies[plan] = body
        elif isinstance(plan, PrimitivePlan | NullPlan) or (
            isinstance(plan, ConcurrentPlan) and plan.instant
        ):
            plan.go = self._writes(plan, checked)
        elif isinstance(plan, ConcurrentPlan) and plan.scheme is Scheme.ALL:
            plan.go = self._all(plan, checked)
        elif isinstance(plan, ConcurrentPlan):
            plan.go = self._concurrent(plan, checked)

    def _start(self, plan: Plan) -> tuple[Source, dict[str, Any]]:
        owner = plan.owner
        env: dict[str, Any] = {"inst": owner, "engine": owner.engine, "plan": plan}
        return Source("def go():"), env

    def _writes(self, plan: Plan, checked: bool) -> Callable[[], int]:
        """`go()` of a primitive, null or a ⊗ of primitives: write, and report DONE."""
        src, env = self._start(plan)
        _write_lines(src, env, _leaves(plan), checked, "inst.state")
        src.add("result = 1")
        src.add("return result")
        return self._build(src, env, plan, "go", f"go {plan.owner.path} {plan.action.name}")

    def _concurrent(self, plan: ConcurrentPlan, checked: bool) -> Callable[[], int]:
        """`go()` of an ANY or CONTINUE ⊗: write its primitives, run every child, and leave
        the rarer endings to `concurrent_end`."""
        src, env = self._start(plan)
        env["end"] = concurrent_end
        _write_lines(src, env, _leaves(plan), checked, "inst.state")
        outcomes = []
        for index, kid in enumerate(plan.kids):
            value = self._call(src, env, kid, kid.run, f"o{index}")
            outcomes.append(f"o{index}" if value is None else str(value))
        ended = [o for o in outcomes if o != "0"]
        if ended:
            src.add(f"result = end(plan, ({', '.join(outcomes)},)) if {' or '.join(ended)} else 0")
        else:
            src.add("result = 0")
        src.add("return result")
        return self._build(src, env, plan, "go", f"go {plan.owner.path} {plan.action.name}")

    def _all(self, plan: ConcurrentPlan, checked: bool) -> Callable[[], int]:
        """`go()` of an ALL ⊗ with children (the same as `ConcurrentPlan._step_all`): unless
        every child's exit holds, the children at their exits wait and the others run. A
        child that can never exit ends the search for exits (and is sensed in that order)."""
        src, env = self._start(plan)
        src.need("tick")
        _write_lines(src, env, _leaves(plan), checked, "inst.state")
        exits = [self.facts.may_exit(kid) for kid in plan.kids]
        for index, kid in enumerate(plan.kids):
            env[f"k{index}"] = kid
        if exits[0]:  # otherwise the first child ends the search at once
            src.add("every = False")
        opened = 0
        for index, may_exit in enumerate(exits):
            if may_exit or index:
                src.add(f"if k{index}.sensed != tick: k{index}.sense()")
            if not may_exit:
                break
            src.block(f"if k{index}.exit_found is not None:")
            opened += 1
        else:
            src.add("every = True")
        src.depth -= opened
        if exits[0]:
            src.block("if every:")
            src.add("result = plan._finish_all(plan.kids)")
            src.end()
            src.block("else:")
        for index, (kid, may_exit) in enumerate(zip(plan.kids, exits, strict=True)):
            if may_exit:
                if index:  # the first child is sensed above
                    src.add(f"if k{index}.sensed != tick: k{index}.sense()")
                src.block(f"if k{index}.exit_found is None:")
                entered = self._run(kid, kid in self.facts.checked, entered=True)
                self._call(src, env, (ENTERED, kid), entered, "_")
                src.end()
                src.add(f"else: k{index}.wait()")
            else:
                self._call(src, env, kid, kid.run, "_")
        src.add("result = 0")
        if exits[0]:
            src.end()
        src.add("return result")
        return self._build(src, env, plan, "go", f"go {plan.owner.path} {plan.action.name}")

    # ------------------------------------------------------------------- instances
    def _run(self, inst: Instance, checked: bool, entered: bool = False) -> Callable[[], int]:
        """The generated `run()` of one instance: the same tick as `Instance.interpret`.

        `entered`: the variant an ALL ⊗ runs once it has sensed the child and found no
        exit holding (so neither is done again)."""
        traced = self.traced
        facts = self.facts
        module = inst.module
        policy = module.policy
        may_exit = facts.may_exit(inst)
        env: dict[str, Any] = {
            "inst": inst,
            "engine": self.engine,
            "plans": inst.plans,
            "plans_get": inst.plans.get,
            "switch": inst._switch,
            "settle": inst.settle,
            "resettle": resettle,
            "ACTIVE": ACTIVE,
        }
        src = Source("def run():")
        src.need("tick")
        only = _only_plan(inst)
        instant = facts.instant_only(inst)
        free = _free_test(inst, self.engine)
        simple = only is not None and not may_exit and free == "True"  # always runs `only`
        needs_state = traced or (policy is not None and not isinstance(policy, InstancePolicy))
        if simple and instant:
            needs_state = needs_state or any(leaf.dynamic for leaf in _leaves(only))  # type: ignore[arg-type]
        if entered:
            if needs_state:
                src.add("state = inst.state")
        else:
            src.block("if inst.sensed != tick:")
            call = self._call_of(inst)
            goals = facts.goals(inst)
            sense = self._sense
            sense_lines(
                src,
                env,
                inst,
                may_exit=may_exit,
                call=call,
                sense=sense,
                goals=goals,
                keep_state=needs_state,
            )
            src.end()
            if needs_state:
                src.block("else:")
                src.add("state = inst.state")
                src.end()
        if traced:
            src.need("append")
        if simple:
            assert only is not None
            self._simple(src, env, inst, checked, only, instant)
        else:
            self._general(src, env, inst, checked, only, instant, may_exit, free, entered)
        src.add("return result")
        kind = "traced run" if traced else "run"
        key = (ENTERED, inst) if entered else inst
        return self._build(src, env, key, "run", f"{kind} {inst.path}")

    def _simple(
        self,
        src: Source,
        env: dict[str, Any],
        inst: Instance,
        checked: bool,
        only: Plan,
        instant: bool,
    ) -> None:
        """The tick of a module that runs its one action every tick and cannot exit."""
        env["only"] = only
        env["only_action"] = only.action
        record = f"(inst, state, {_block(inst)}, only_action, inst.started)"
        if instant:
            if inst.steady is not only:  # otherwise start() made it the running plan
                src.add("if inst.running is not only: inst.running = only")
            if isinstance(only, PrimitivePlan | NullPlan | ConcurrentPlan):
                _write_lines(src, env, _leaves(only), checked, "state")
            else:
                self._call(src, env, only, only.go, "_")
            if self.traced:
                src.add(f"append({record})")
            src.add("result = 0")
            return
        if self.traced:  # this record goes before those of the subtree
            src.add(f"append({record})")
        src.add("if inst.running is not only: switch(only)")
        value = self._call(src, env, only, only.go, "outcome")
        if value == 0 or (value == 1 and only.instant):
            src.add("result = 0")
            return
        if value is not None:
            src.add(f"outcome = {value}")
        src.block("if outcome < 2:" if only.instant else "if outcome == 0:")
        src.add("result = 0")
        src.end()
        src.block("else:")
        if self.traced:
            src.add("result = resettle(inst, only, outcome)")
        else:
            src.add("result = settle(only, outcome, -1, ACTIVE)")
        src.end()

    def _general(
        self,
        src: Source,
        env: dict[str, Any],
        inst: Instance,
        checked: bool,
        only: Plan | None,
        instant: bool,
        may_exit: bool,
        free: str,
        entered: bool,
    ) -> None:
        """Exits, the decision (per mode and period), then the step of the chosen plan.

        A tick in which an exit holds is left to `Instance.interpret` (it meets one at most
        once per invocation), so the code generated is that of a tick without an exit: a
        module whose actions all last one tick is never exiting there."""
        # the running plan, read once where the decision needs it, else where it is switched
        current = "inst.running" if free == "True" else "plan"
        if free != "True":
            src.add("plan = inst.running")
        tested = may_exit and not entered
        if tested:
            env["interpret"] = inst.interpret
            src.add("found = inst.exit_found")
            if free == "True":
                src.block("if found is not None:")
            else:
                src.add(f"free = {free}")
                src.block(
                    "if found is not None and (free or found.action is None "
                    "or plan.action is found.action):"
                )
                free = "free"
            src.add("result = interpret()")
            src.end()
            src.block("else:")
        exiting = may_exit and not instant  # an exit's action may still be running
        if free != "True":
            src.block(f"if {free}:")
        _decide_lines(src, env, inst, only)
        if inst.module.period > 1:
            src.add("inst.decided = tick")
        if exiting and free != "True":  # otherwise at the switch
            src.add("if chosen is not plan: inst.exiting = False")
        if free != "True":
            src.end()
            src.block("else:")
            src.add("chosen = plan")
            src.end()
        if instant:
            self._instant(src, env, inst, only, current)
        else:
            self._step(src, env, inst, only, exiting, exiting and free == "True", current)
        if tested:
            src.end()

    def _instant(
        self, src: Source, env: dict[str, Any], inst: Instance, only: Plan | None, current: str
    ) -> None:
        """A module that only ever issues one-tick actions: nothing to start or stop."""
        src.add(f"if chosen is not {current}: inst.running = chosen")
        self._dispatch(src, env, inst, only, "_")
        if self.traced:
            src.add(f"append((inst, state, {_block(inst)}, chosen.action, inst.started))")
        src.add("result = 0")

    def _step(
        self,
        src: Source,
        env: dict[str, Any],
        inst: Instance,
        only: Plan | None,
        exiting: bool,
        reset: bool,
        current: str,
    ) -> None:
        """Switch to the chosen plan, step it, and leave the rarer endings to `settle`
        (`exiting`: whether an exit's action may be running; `reset`: a new choice ends it;
        `current`: the running plan)."""
        if self.traced:  # this record goes before those of the subtree
            src.add(f"append((inst, state, {_block(inst)}, chosen.action, inst.started))")
        if reset:
            src.block(f"if chosen is not {current}:")
            src.add("inst.exiting = False")
            src.add("switch(chosen)")
            src.end()
        else:
            src.add(f"if chosen is not {current}: switch(chosen)")

        def after(value: int | None) -> None:
            if value == 0:  # the usual outcome, known when the step is generated
                src.add("result = 0")
                return
            if value is not None:
                src.add(f"outcome = {value}")
            fast = "outcome == 0 or (outcome == 1 and chosen.instant"
            fast += " and not inst.exiting)" if exiting else ")"
            src.block(f"if {fast}:")
            src.add("result = 0")
            src.end()
            src.block("else:")
            if self.traced:
                src.add("result = resettle(inst, chosen, outcome)")
            else:
                src.add("result = settle(chosen, outcome, -1, ACTIVE)")
            src.end()

        self._dispatch(src, env, inst, only, "outcome", after)

    def _dispatch(
        self,
        src: Source,
        env: dict[str, Any],
        inst: Instance,
        only: Plan | None,
        out: str,
        after: Callable[[int | None], None] | None = None,
    ) -> None:
        """``out = chosen.go()``, with the body of each plan the module may choose inlined
        behind an identity test (a goal's plan, made later, is called); `after(value)`
        adds the lines that follow in each branch, `value` being the outcome when it is
        known there. The module's own actions are tested first (the policy chooses them)."""
        if only is not None:
            plans = [only]
        else:
            mine = [inst.plans[a] for a in inst.module.actions if a in inst.plans]
            plans = list(dict.fromkeys([*mine, *inst.plans.values()]))
        opened = False
        for plan in plans:
            if not self._fits(plan, src):
                continue
            key = f"q{len(env)}"
            env[key] = plan
            src.block(f"{'elif' if opened else 'if'} chosen is {key}:")
            value = self._call(src, env, plan, plan.go, out)
            if after is not None:
                after(value)
            src.end()
            opened = True
        if opened:
            src.block("else:")
        src.add(f"{out} = chosen.go()")
        if after is not None:
            after(None)
        if opened:
            src.end()


def _block(inst: Instance) -> str:
    """The instance's block in its run: its state when it has no partition."""
    return "state" if inst.partition is None else "inst.block"


def resettle(inst: Instance, chosen: Plan, outcome: int) -> int:
    """`Instance.settle` for a traced generated run, whose record is already in the trace:
    the instance's last one (its subtree's follow it; the rare path searches, not every
    tick)."""
    trace = inst.engine.raw
    assert trace is not None
    slot = len(trace) - 1
    while True:
        entry = trace[slot]
        if entry is not None and entry[0] is inst:
            status = STARTED if inst.started == inst.engine.tick_no else ACTIVE
            return inst.settle(chosen, outcome, slot, status)
        slot -= 1


def _leaves(plan: Plan) -> tuple[PrimitivePlan, ...]:
    """The primitives a plan writes itself: one, or a ⊗'s primitive parts."""
    if isinstance(plan, PrimitivePlan):
        return (plan,)
    if isinstance(plan, ConcurrentPlan):
        return tuple(p for p in plan.leaves if isinstance(p, PrimitivePlan))
    return ()


def _write_lines(
    src: Source, env: dict[str, Any], leaves: tuple[PrimitivePlan, ...], checked: bool, state: str
) -> None:
    """Lines writing the primitives into ``command``, with the conflict check only where
    the structure does not prove the effectors disjoint."""
    if leaves:
        src.need("command")
    for leaf in leaves:
        key = f"p{len(env)}"
        env[key] = leaf
        env[key + "v"] = leaf.value
        if checked:
            src.add(f"if {leaf.effector!r} in command: engine.conflict({leaf.effector!r}, {key})")
        if leaf.dynamic:
            src.add(f"command[{leaf.effector!r}] = {key}v({state})", "value")
        else:
            src.add(f"command[{leaf.effector!r}] = {key}v")


def concurrent_end(plan: ConcurrentPlan, outcomes: tuple[int, ...]) -> int:
    """How an ANY or CONTINUE ⊗ ends in a tick in which at least one child finished (the
    same rules as `ConcurrentPlan.step`)."""
    finished = sum(1 for o in outcomes if o)
    skipped = sum(1 for o in outcomes if o == 2)
    if plan.scheme is Scheme.ANY:
        for kid in plan.kids:
            if kid.active:
                kid.interrupt()
    if finished < len(outcomes):
        return 3
    return 2 if skipped == len(outcomes) and not plan.leaves else 1


def _only_plan(inst: Instance) -> Plan | None:
    """The plan of a module without a policy (it always runs its one action)."""
    if inst.module.policy is not None:
        return None
    return inst.decide()


def _free_test(inst: Instance, engine: Engine) -> str:
    """The expression for "the instance may decide now" (`Instance.interpret`'s `free`)."""
    period = inst.module.period
    if engine.polling:
        return "True" if period == 1 else f"plan is None or tick - inst.decided >= {period}"
    if period == 1:
        return "plan is None or plan.instant"
    return f"plan is None or (tick - inst.decided >= {period} and plan.instant)"


def _decide_lines(src: Source, env: dict[str, Any], inst: Instance, only: Plan | None) -> None:
    """The policy call inlined (the same as the closures of `Instance._make_decide`)."""
    module = inst.module
    policy = module.policy
    if only is not None:
        env["only"] = only
        src.add("chosen = only")
        return
    if isinstance(policy, InstancePolicy):
        env["choose"] = policy.choose
        src.add("action = choose(inst)", "policy")
        src.add("chosen = plans_get(action)", "policy")
        src.add("if chosen is None: raise inst.unknown(action)")
        return
    if isinstance(policy, Mapping):
        env["table"] = policy
        src.block("try:")
        src.add("chosen = plans[table[state]]", "policy")
        src.end()
        src.block("except KeyError:")
        src.add("raise inst.no_entry() from None")
        src.end()
        return
    env["policy"] = policy
    call = "policy(state, inst.call)" if module.policy_takes_invocation else "policy(state)"
    src.add(f"action = {call}", "policy")
    src.add("chosen = plans_get(action)", "policy")
    src.add("if chosen is None: raise inst.unknown(action)")
    if module.available is not None:
        env["available"] = module.available
        src.add("if action not in available(state): raise inst.unavailable(action)", "available")
