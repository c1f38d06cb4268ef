"""The hierarchy as learners see it: nodes with pure state functions and indexed actions.

Learning needs each module's state as a pure function of the sensors (no per-instance
memory), its termination conditions and its actions with the child contexts they create.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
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


@dataclass
class Node:
    """A module definition compiled for learning."""

    module: Module
    state_of: StateFunction
    learned: bool
    actions: list[ActionRef] = field(default_factory=list)
    by_action: dict[Action, ActionRef] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.module.name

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
    return nodes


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
            if any(not isinstance(a, Primitive | Null) for a in child.module.actions):
                raise HierarchyError(
                    f"module {node.name!r}: learning runs the children of {action.name} in "
                    f"lockstep, so {child.name!r} may only take primitive or null actions"
                )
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
