"""The hierarchy as learners see it: nodes with pure state functions and indexed actions.

Learning needs each module's state as a pure function of the sensors (no per-instance
memory), its termination conditions and its actions with the child contexts they create.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

from taskhier.core.actions import Action, Concurrent, Invoke, Null, Primitive, Scheme
from taskhier.core.errors import HierarchyError
from taskhier.core.exits import Exit
from taskhier.core.hierarchy import Hierarchy
from taskhier.core.module import InstancePolicy, Module

StateFunction = Callable[[Mapping[str, Any]], Any]


@dataclass(frozen=True)
class Context:
    """One invocation of a module: its params (the value key) and its goal exit."""

    params: tuple[tuple[str, Any], ...] = ()
    goal: Exit | None = None

    @classmethod
    def of(cls, call: Invoke | None) -> Context:
        """The context of an invocation; its key holds the params and a description of the
        goal, so invocations with equal params and goals share values."""
        if call is None:
            return cls()
        params = tuple(sorted(call.params.items()))
        goal = call.goal
        if goal is not None:
            when = goal.when
            shown = getattr(when, "__name__", "goal") if callable(when) else when
            params += (("goal", (shown, None if goal.action is None else goal.action.name)),)
        return cls(params, goal)


@dataclass
class ActionRef:
    """A module's action as learners index it.

    A unitary action has a `child`; a concurrent action has `parts` (children, each with its
    context) and a `scheme`; `leaves` are the primitives it issues itself (a ⊗ of primitives
    is a joint primitive action).
    """

    index: int
    action: Action
    name: str
    child: Node | None = None
    context: Context = Context()
    parts: tuple[tuple[Node, Context], ...] = ()
    scheme: Scheme | None = None
    leaves: tuple[Primitive, ...] = ()
    pos: int = -1
    call: Call | None = None
    part_calls: tuple[Call, ...] = ()

    @property
    def primitive(self) -> bool:
        return self.child is None and not self.parts

    def command(self, state: Any) -> dict[str, Any]:
        """The joint command of a primitive, null or all-primitive concurrent action."""
        out: dict[str, Any] = {}
        for leaf in self.leaves:
            value = leaf.value
            out[leaf.effector] = value(state) if callable(value) else value
        return out


@dataclass(eq=False)
class Node:
    """A module definition compiled for learning.

    `refs` holds every action the node can take (its own and its exit actions), each at its
    `pos`; `signature` is shared by nodes whose states are the same function of the sensors;
    `simple` says every action is primitive and always available; `store` holds a
    learner's tables of the node; `version` counts the
    updates of every table in the node's subtree, and `upward` lists the node and every node
    above it, whose versions an update of this node's tables changes.
    """

    module: Module
    state_of: StateFunction
    learned: bool
    actions: list[ActionRef] = field(default_factory=list)
    by_action: dict[Action, ActionRef] = field(default_factory=dict)
    refs: list[ActionRef] = field(default_factory=list)
    signature: Hashable = None
    simple: bool = False
    store: Any = None
    version: int = 0
    upward: list[Node] = field(default_factory=list)
    name: str = field(init=False)

    def __post_init__(self) -> None:
        self.name = self.module.name

    def exit_in(self, context: Context, state: Any) -> Exit | None:
        """The exit that holds in `state` for this invocation, if any."""
        for ex in self.module.exits:
            if ex.test(state):
                return ex
        goal = context.goal
        if goal is not None and goal.test(state):
            return goal
        return None

    def fixed_choice(self, state: Any, context: Context, call: Invoke | None) -> ActionRef:
        """The action of a hand-coded (not learned) module."""
        policy = self.module.policy
        if policy is None:
            return self.actions[0]
        if isinstance(policy, Mapping):
            action = policy[state]
        elif self.module.policy_takes_invocation:
            action = policy(state, call)  # type: ignore[operator]
        else:
            action = policy(state)  # type: ignore[operator]
        return self.by_action[action]


@dataclass(eq=False)
class Call:
    """A node under one invocation context, with the caches of its values: each keyed by a
    view (one set of sensor values) and the node's version, so that a value is computed once
    per view and recomputed only after a table below it changed. `keys` and `rows` keep
    its value keys per state, `options` and `eligible` its choices per view, `exit` the
    exit that holds in the view."""

    node: Node
    context: Context
    keys: dict[Any, list[Any]] = field(default_factory=dict)
    rows: dict[Any, Any] = field(default_factory=dict)
    value_view: int = -1
    value_version: int = -1
    value: float = 0.0
    values_view: int = -1
    values_version: int = -1
    values_of: list[ActionRef] | None = None
    values: list[float] = field(default_factory=list)
    options_view: int = -1
    options: list[ActionRef] = field(default_factory=list)
    eligible_view: int = -1
    eligible: list[ActionRef] = field(default_factory=list)
    exit_view: int = -1
    exit: Exit | None = None


def state_function(hierarchy: Hierarchy, module: Module) -> StateFunction:
    """The module's state as a pure function of the sensors (inputs, observe, partition)."""
    if module.memory is not None:
        raise HierarchyError(
            f"module {module.name!r} keeps per-instance memory; learned hierarchies need "
            "states that are functions of the sensors"
        )
    children = hierarchy.children(module)
    sources: list[Callable[[Mapping[str, Any]], Any]] = []
    for inp in module.inputs:
        name = inp if isinstance(inp, str) else inp.name
        if name in children:
            child_state = state_function(hierarchy, children[name])
            part = children[name].partition
            sources.append(_block(child_state, part))
        else:
            sources.append(_sensor(name))
    observe = module.observe

    def state(sensors: Mapping[str, Any]) -> Any:
        values = [read(sensors) for read in sources]
        if observe is not None:
            return observe(*values)
        if not values:
            return None
        return values[0] if len(values) == 1 else tuple(values)

    return state


def _sensor(name: str) -> Callable[[Mapping[str, Any]], Any]:
    return lambda sensors: sensors[name]


def _block(
    child_state: StateFunction, partition: Callable[[Any], Any] | None
) -> Callable[[Mapping[str, Any]], Any]:
    if partition is None:
        return child_state
    return lambda sensors: partition(child_state(sensors))


def compile_graph(hierarchy: Hierarchy, learned: Callable[[Module], bool]) -> dict[str, Node]:
    """Nodes for every module with actions, linked through their invocations."""
    nodes: dict[str, Node] = {}
    for name, module in hierarchy.modules.items():
        if module.is_perception:
            continue
        nodes[name] = Node(module, state_function(hierarchy, module), learned(module))
    for node in nodes.values():
        for index, action in enumerate(node.module.actions):
            ref = _action_ref(hierarchy, nodes, node, index, action)
            node.actions.append(ref)
            node.by_action[action] = ref
        for ex in node.module.exits:
            if ex.action is not None and ex.action not in node.by_action:
                node.by_action[ex.action] = _leaf_ref(len(node.actions), ex.action)
    for node in nodes.values():
        for ref in node.actions:
            invoked = ref.parts if ref.child is None else ((ref.child, ref.context),)
            for child, ctx in invoked:
                goal = ctx.goal
                if goal is not None and goal.action is not None:
                    child.by_action.setdefault(goal.action, _leaf_ref(-1, goal.action))
    _link(hierarchy, nodes)
    return nodes


def _link(hierarchy: Hierarchy, nodes: dict[str, Node]) -> None:
    """Positions, shared calls, state signatures and the nodes above each node."""
    calls: dict[tuple[str, Context], Call] = {}

    def call(child: Node, ctx: Context) -> Call:
        return calls.setdefault((child.name, ctx), Call(child, ctx))

    above: dict[str, set[str]] = {name: set() for name in nodes}
    for node in nodes.values():
        node.refs = list({id(r): r for r in (*node.actions, *node.by_action.values())}.values())
        for pos, ref in enumerate(node.refs):
            ref.pos = pos
            if ref.child is not None:
                ref.call = call(ref.child, ref.context)
                above[ref.child.name].add(node.name)
            ref.part_calls = tuple(call(child, ctx) for child, ctx in ref.parts)
            for child, _ in ref.parts:
                above[child.name].add(node.name)
        node.signature = _signature(hierarchy, node.module)
        node.simple = node.module.available is None and all(r.primitive for r in node.refs)
    for node in nodes.values():
        seen = {node.name}
        pending = list(above[node.name])
        while pending:
            name = pending.pop()
            if name not in seen:
                seen.add(name)
                pending.extend(above[name])
        node.upward = [node, *(nodes[n] for n in sorted(seen - {node.name}))]


def _signature(hierarchy: Hierarchy, module: Module) -> Hashable:
    """Modules that read the same sensors through the same observation share states."""
    children = hierarchy.children(module)
    names = tuple(i if isinstance(i, str) else i.name for i in module.inputs)
    if any(name in children for name in names):
        return module.name
    return (names, module.observe)


def _leaf_ref(index: int, action: Action) -> ActionRef:
    leaves = (action,) if isinstance(action, Primitive) else ()
    return ActionRef(index, action, action.name, leaves=leaves)


def _action_ref(
    hierarchy: Hierarchy, nodes: dict[str, Node], node: Node, index: int, action: Action
) -> ActionRef:
    if isinstance(action, Invoke):
        child = nodes[hierarchy.resolve(action).name]
        return ActionRef(index, action, action.name, child, Context.of(action))
    if isinstance(action, Primitive | Null):
        return _leaf_ref(index, action)
    if isinstance(action, Concurrent):
        leaves = tuple(p for p in action.parts if isinstance(p, Primitive))
        parts = []
        for invoke in action.invokes():
            child = nodes[hierarchy.resolve(invoke).name]
            parts.append((child, Context.of(invoke)))
        return ActionRef(
            index, action, action.name, parts=tuple(parts), scheme=action.scheme, leaves=leaves
        )
    raise HierarchyError(
        f"module {node.name!r}: learning supports primitive, unitary and concurrent actions; "
        f"{action.name} is {action.kind}"
    )


def is_learned(module: Module) -> bool:
    """A module learns when its policy is a learned one (an unbound `LearnedPolicy`)."""
    return isinstance(module.policy, InstancePolicy) and getattr(module.policy, "learns", False)
