"""Compiled execution: one `run()` generated per instance, and one `go()` per leaf plan.

`Instance.interpret` and the plans' `step` methods are the reference: they decide at every
tick what kind of module, mode, policy and action they have. What is known when the engine
is built is decided here once instead, and the code that remains is generated as source
text, so each instance's tick is one Python function without loops over inputs, without
branches for other modes or for tracing, with the policy call and the sensing inlined and
its children's generated functions called directly. The cases a tick rarely meets (an
action ending, re-deciding in the same tick, interruptions) stay in the shared methods
(`Instance.settle`, `_switch`, `_finish`, `start`, `interrupt`).

Each generated function keeps, in its globals, the instance it runs for (`inst`) and a map
from its line numbers to the stage of the user's function called there (`__stages__`), so
that `failures.locate` can name the instance and the stage of a failure.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

from taskhier.core.actions import Action, Concurrent, Invoke, Null, Primitive, Scheme, Sequential
from taskhier.core.module import InstancePolicy
from taskhier.execution.compile import (
    GENERATED,
    SOURCE,
    Source,
    sense_lines,
)
from taskhier.execution.instance import ACTIVE, EXITED, STARTED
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
    return str(function.__globals__[SOURCE])


Built = tuple[list[tuple["Instance", Callable[[], int]]], dict[Plan, Callable[[], int]]]


class Variants:
    """An engine's generated functions, untraced and traced, each set built when first used.

    A parent's function calls its children's functions directly, so switching tracing means
    swapping every instance's `run` and every plan's `go` together (`use`)."""

    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        self.facts = Facts(engine.root)
        self._built: dict[bool, Built] = {}

    def use(self, traced: bool) -> None:
        """Install the traced or untraced functions (generating them the first time)."""
        built = self._built.get(traced)
        if built is None:
            self._built[traced] = self._build(traced)
            return
        runs, goes = built
        for inst, run in runs:
            inst.run = run
            for plan in inst.plans.values():  # a goal's plan made since steps itself
                plan.go = goes.get(plan, plan.step)

    def _build(self, traced: bool) -> Built:
        facts, engine = self.facts, self.engine
        runs: list[tuple[Instance, Callable[[], int]]] = []
        goes: dict[Plan, Callable[[], int]] = {}
        for inst in reversed(engine.root.walk()):  # children first: parents call them
            checked = inst in facts.checked
            for plan in inst.plans.values():
                plan.go = plan.step
                _compile_plan(plan, checked)
                goes[plan] = plan.go
            inst.run = compile_run(inst, engine, facts, checked, traced)
            runs.append((inst, inst.run))
        return runs, goes


def compile_engine(engine: Engine) -> Variants:
    """Replace every instance's `run` and its leaf plans' `go` by generated functions (traced
    as the engine is); the variants returned switch tracing later."""
    variants = Variants(engine)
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

    def instant_only(self, inst: Instance) -> bool:
        """Whether every action the instance may run lasts one tick and always acts."""
        return all(_instant(a, inst.module.period) for a in self.actions(inst))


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


def _instant(action: Action, period: int) -> bool:
    if isinstance(action, Primitive | Null):
        return True
    return (
        isinstance(action, Concurrent)
        and action.scheme is Scheme.ALL
        and period == 1
        and not action.invokes()
    )


# ----------------------------------------------------------------------- leaf plans
def _compile_plan(plan: Plan, checked: bool) -> None:
    if isinstance(plan, InvokePlan):
        plan.go = plan.child.run
    elif isinstance(plan, PrimitivePlan | NullPlan) or (
        isinstance(plan, ConcurrentPlan) and plan.instant
    ):
        plan.go = _compile_writes(plan, checked)
    elif isinstance(plan, ConcurrentPlan) and plan.scheme is Scheme.ALL:
        plan.go = _compile_all(plan, checked)
    elif isinstance(plan, ConcurrentPlan):
        plan.go = _compile_concurrent(plan, checked)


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
    """Lines writing the primitives into ``command`` (a local), with the conflict check
    only where the structure does not prove the effectors disjoint."""
    for leaf in leaves:
        key = f"p{len(env)}"
        env[key] = leaf
        if checked:
            src.add(f"if {leaf.effector!r} in command: engine.conflict({leaf.effector!r}, {key})")
        if leaf.dynamic:
            env[key + "v"] = leaf.value
            src.add(f"command[{leaf.effector!r}] = {key}v({state})", "value")
        else:
            env[key + "v"] = leaf.value
            src.add(f"command[{leaf.effector!r}] = {key}v")


def _compile_writes(plan: Plan, checked: bool) -> Callable[[], int]:
    """`go()` of a primitive, null or a ⊗ of primitives: write, and report DONE."""
    owner = plan.owner
    env: dict[str, Any] = {"inst": owner, "engine": owner.engine}
    src = Source("def go():")
    leaves = _leaves(plan)
    if leaves:
        src.add("command = engine.command")
        _write_lines(src, env, leaves, checked, "inst.state")
    src.add("return 1")
    return src.build("go", f"{GENERATED}go {owner.path} {plan.action.name}>", env)


def _compile_concurrent(plan: ConcurrentPlan, checked: bool) -> Callable[[], int]:
    """`go()` of an ANY or CONTINUE ⊗: write its primitives, run every child, and leave
    the rarer endings to `concurrent_end`."""
    owner = plan.owner
    env: dict[str, Any] = {"inst": owner, "engine": owner.engine, "plan": plan}
    env["end"] = concurrent_end
    src = Source("def go():")
    leaves = _leaves(plan)
    if leaves:
        src.add("command = engine.command")
        _write_lines(src, env, leaves, checked, "inst.state")
    outcomes = []
    for index, kid in enumerate(plan.kids):
        env[f"run{index}"] = kid.run
        src.add(f"o{index} = run{index}()")
        outcomes.append(f"o{index}")
    if outcomes:
        src.block(f"if not ({' or '.join(outcomes)}):")
        src.add("return 0")
        src.end()
        src.add(f"return end(plan, ({', '.join(outcomes)},))")
    else:
        src.add("return 0")
    return src.build("go", f"{GENERATED}go {owner.path} {plan.action.name}>", env)


def _compile_all(plan: ConcurrentPlan, checked: bool) -> Callable[[], int]:
    """`go()` of an ALL ⊗ with children (the same as `ConcurrentPlan._step_all`): unless
    every child's exit holds, the children at their exits wait and the others run."""
    owner = plan.owner
    env: dict[str, Any] = {"inst": owner, "engine": owner.engine, "plan": plan}
    src = Source("def go():")
    leaves = _leaves(plan)
    if leaves:
        src.add("command = engine.command")
        _write_lines(src, env, leaves, checked, "inst.state")
    src.add("tick = engine.tick_no")
    for index, kid in enumerate(plan.kids):
        env[f"k{index}"] = kid
        env[f"run{index}"] = kid.run
        src.add(f"if k{index}.sensed != tick: k{index}.sense()")
        src.block(f"if k{index}.exit_found is not None:")
    src.add("return plan._finish_all(plan.kids)")
    src.depth = 1
    for index in range(len(plan.kids)):
        src.add(f"if k{index}.sensed != tick: k{index}.sense()")
        src.add(f"if k{index}.exit_found is None: run{index}()")
        src.add(f"else: k{index}.wait()")
    src.add("return 0")
    return src.build("go", f"{GENERATED}go {owner.path} {plan.action.name}>", env)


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


# ----------------------------------------------------------------------- instances
def compile_run(
    inst: Instance, engine: Engine, facts: Facts, checked: bool, traced: bool
) -> Callable[[], int]:
    """The generated `run()` of one instance: the same tick as `Instance.interpret`."""
    module = inst.module
    policy = module.policy
    may_exit = facts.may_exit(inst)
    env: dict[str, Any] = {
        "inst": inst,
        "engine": engine,
        "plans": inst.plans,
        "plans_get": inst.plans.get,
        "switch": inst._switch,
        "finish": inst._finish,
        "settle": inst.settle,
        "STARTED": STARTED,
        "ACTIVE": ACTIVE,
        "EXITED": EXITED,
    }
    src = Source("def run():")
    src.add("tick = engine.tick_no")
    needs_state = policy is not None and not isinstance(policy, InstancePolicy)
    only = _only_plan(inst)
    instant = facts.instant_only(inst)
    inline = only if instant and not may_exit else None
    if inline is not None:
        needs_state = needs_state or any(leaf.dynamic for leaf in _leaves(inline))
    _sense_lines(src, env, inst, may_exit, needs_state)
    if traced:
        src.add("trace = engine.raw")
        if not instant:  # children append their records after this one's place
            src.add("slot = len(trace)")
            src.add("trace.append(None)")
        src.add("status = STARTED if inst.fresh else ACTIVE")
        src.add("inst.fresh = False")
    record = "trace[slot] = (inst, inst.state, inst.block, {}, {})"
    if instant:  # nothing below it is traced: its record goes straight to the end
        record = "trace.append((inst, inst.state, inst.block, {}, {}))"
    src.add("plan = inst.running")
    free = _free_test(inst, engine)
    if may_exit:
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
        src.add("act = found.action")
        src.block("if act is None:")
        src.add("finish()")
        if traced:
            src.add(record.format("None", "EXITED"))
        src.add("return 2")
        src.end()
        src.add("chosen = plans[act]")
        src.add("inst.exiting = True")
        src.end()
        src.block("else:" if free == "True" else f"elif {free}:")
    elif free != "True":
        src.block(f"if {free}:")
    _decide_lines(src, env, inst, only)
    if module.period > 1:
        src.add("inst.decided = tick")
    if may_exit:
        src.add("if chosen is not plan: inst.exiting = False")
    if may_exit or free != "True":
        src.end()
        if free != "True":
            src.block("else:")
            src.add("chosen = plan")
            src.end()
    if instant:
        # A module that only ever issues one-tick primitives: nothing to start or stop,
        # and its one action (without a policy) is written here.
        src.add("if chosen is not plan: inst.running = chosen")
        if inline is None:
            src.add("chosen.go()")
        elif _leaves(inline):
            src.add("command = engine.command")
            _write_lines(src, env, _leaves(inline), checked, "state")
        if may_exit:
            src.block("if inst.exiting:")
            src.add("finish()")
            if traced:
                src.add(record.format("chosen.action", "EXITED"))
            src.add("return 1")
            src.end()
        if traced:
            src.add(record.format("chosen.action", "status"))
        src.add("return 0")
    else:
        src.add("if chosen is not plan: switch(chosen)")
        src.add("outcome = chosen.go()")
        fast = "outcome == 0 or (outcome == 1 and chosen.instant"
        fast += " and not inst.exiting)" if may_exit else ")"
        src.block(f"if {fast}:")
        if traced:
            src.add(record.format("chosen.action", "status"))
        src.add("return 0")
        src.end()
        if traced:
            src.add("return settle(chosen, outcome, slot, status)")
        else:
            src.add("return settle(chosen, outcome, -1, ACTIVE)")
    kind = "traced run" if traced else "run"
    return src.build("run", f"{GENERATED}{kind} {inst.path}>", env)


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


def _sense_lines(
    src: Source, env: dict[str, Any], inst: Instance, may_exit: bool, needs_state: bool
) -> None:
    """Sensing inlined (the lines of `compile.compile_sense`) unless already sensed this tick,
    leaving the state in ``state`` when the rest of the function needs it."""
    src.block("if inst.sensed != tick:")
    sense_lines(src, env, inst, may_exit=may_exit)
    src.end()
    if needs_state:
        src.block("else:")
        src.add("state = inst.state")
        src.end()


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
