"""Actions a module can take: primitive, null, unitary, sequential ⊕ and concurrent ⊗.

Actions are definitions with identity semantics: a policy returns one of the action objects
its module declared, and the engine compares them by identity on the hot path.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from enum import Enum
from typing import TYPE_CHECKING, Any

from taskhier.core.exits import Exit

if TYPE_CHECKING:
    from taskhier.core.module import Module


class Scheme(Enum):
    """Termination schemes of a concurrent action (paper §II-C)."""

    ALL = "all"
    ANY = "any"
    CONTINUE = "continue"


class Action:
    """Base of all actions; `name` is computed once, never per tick."""

    __slots__ = ("name",)
    kind = "action"

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}>"


class Primitive(Action):
    """A one-tick command to one effector; `value` may be a function of the module's state."""

    __slots__ = ("effector", "value")
    kind = "primitive"

    def __init__(self, effector: str, value: Any, name: str | None = None) -> None:
        if not isinstance(effector, str) or not effector:
            raise TypeError(f"Primitive effector must be a non-empty string, got {effector!r}")
        shown = getattr(value, "__name__", "f(s)") if callable(value) else repr(value)
        super().__init__(name or f"{effector}={shown}")
        self.effector = effector
        self.value = value


class Null(Action):
    """Do nothing for one tick (what children waiting under the ALL scheme run)."""

    __slots__ = ()
    kind = "null"

    def __init__(self) -> None:
        super().__init__("null")


NULL = Null()


class Invoke(Action):
    """Unitary abstract action: run one child module, optionally with a goal exit and params.

    `instance` names the child instance under its parent (default: the module's name); two
    invocations of one module need two names. The goal is added to the child's exits for the
    duration of the invocation; params are passed to the child's policy, and its inputs
    named ``@param`` read them (a callable param is evaluated every tick on this invoking
    module's state: parameters set by state, like a walk's speed). A `scope` (e.g. a
    robot's name) prefixes every sensor the child's subtree reads and every effector it
    commands with ``scope + "."``, so one definition can run for several robots at once.
    """

    __slots__ = ("goal", "instance", "module", "params", "scope")
    kind = "unitary"

    def __init__(
        self,
        module: Module | str,
        goal: Exit | None = None,
        *,
        instance: str | None = None,
        name: str | None = None,
        scope: str = "",
        **params: Any,
    ) -> None:
        from taskhier.core.module import Module

        if not isinstance(module, Module | str) or not module:
            raise TypeError(f"Invoke expects a Module or a module name, got {module!r}")
        if goal is not None and not isinstance(goal, Exit):
            raise TypeError(f"Invoke goal must be an Exit, got {goal!r}")
        if not isinstance(scope, str) or "/" in scope:
            raise TypeError(f"Invoke scope must be a string without '/', got {scope!r}")
        self.module = module
        self.goal = goal
        self.instance = instance or self.module_name
        self.scope = scope
        self.params = params
        super().__init__(name or _invoke_name(self.instance, goal, params))

    @property
    def module_name(self) -> str:
        """The invoked module's name (the module may be given by name, resolved on build)."""
        return self.module if isinstance(self.module, str) else self.module.name

    def with_goal(self, goal: Exit) -> Invoke:
        """A copy of this invocation with another goal (used to distribute tuple exits)."""
        return Invoke(self.module, goal, instance=self.instance, scope=self.scope, **self.params)


def _invoke_name(instance: str, goal: Exit | None, params: dict[str, Any]) -> str:
    bits = [] if goal is None else [_goal_text(goal)]
    bits += [f"{k}={param_text(v)}" for k, v in params.items()]
    return f"{instance}({', '.join(bits)})" if bits else instance


def param_text(value: Any) -> str:
    """A parameter as shown in names and drawings: a function by its name, else its repr."""
    return str(getattr(value, "__name__", "f")) if callable(value) else repr(value)


def _goal_text(goal: Exit) -> str:
    when = getattr(goal.when, "__name__", "pred") if callable(goal.when) else repr(goal.when)
    return when if goal.action is None else f"{when}, {goal.action.name}"


Part = Invoke | Primitive | Null


def as_invoke(item: Any) -> Invoke:
    """Accept a Module (or its name) where an Invoke is meant: a bare child with no goal."""
    from taskhier.core.module import Module

    if isinstance(item, Invoke):
        return item
    if isinstance(item, Module | str):
        return Invoke(item)
    raise TypeError(f"expected a Module, a module name or an Invoke, got {item!r}")


class Sequential(Action):
    """⊕: run several children one at a time, each to completion once, in an order chosen
    at run time by `choose(state, remaining)` (default: declaration order).

    `exit=(s1, ..., sk, a)` gives child i the goal state s_i; whichever child runs last
    also takes the exit action a.
    """

    __slots__ = ("choose", "exit", "last_parts", "parts")
    kind = "sequential"

    def __init__(
        self,
        *parts: Module | str | Invoke,
        choose: Callable[[Any, Sequence[Invoke]], Invoke] | None = None,
        exit: Sequence[Any] | None = None,
        name: str | None = None,
    ) -> None:
        if len(parts) < 1:
            raise TypeError("Sequential needs at least one child")
        invokes = tuple(as_invoke(p) for p in parts)
        self.exit = tuple(exit) if exit is not None else None
        self.parts = invokes
        self.last_parts = invokes
        if self.exit is not None and len(self.exit) == len(invokes) + 1:
            *states, final = self.exit
            self.parts = tuple(p.with_goal(Exit(s)) for p, s in zip(invokes, states, strict=True))
            self.last_parts = tuple(
                p.with_goal(Exit(s, final)) for p, s in zip(invokes, states, strict=True)
            )
        self.choose = choose
        super().__init__(name or "⊕(" + ", ".join(p.name for p in self.parts) + ")")


class Concurrent(Action):
    """⊗: run several children at the same time under a termination scheme.

    Parts are child invocations or primitives (re-issued every tick the action runs).
    `exit=((s1, a1), ..., (sk, ak))` gives the i-th child invocation the goal Exit(s_i, a_i).
    """

    __slots__ = ("exit", "parts", "scheme")
    kind = "concurrent"

    def __init__(
        self,
        *parts: Module | str | Invoke | Primitive | Null,
        scheme: Scheme | str = Scheme.ALL,
        exit: Sequence[tuple[Any, Action | None]] | None = None,
        name: str | None = None,
    ) -> None:
        if len(parts) < 2:
            raise TypeError("Concurrent needs at least two parts")
        items: list[Part] = [p if isinstance(p, Primitive | Null) else as_invoke(p) for p in parts]
        self.exit = tuple(exit) if exit is not None else None
        if self.exit is not None and not all(
            isinstance(e, tuple) and len(e) == 2 for e in self.exit
        ):
            raise TypeError(f"Concurrent exit entries must be (state, action) pairs: {exit!r}")
        slots = [i for i, p in enumerate(items) if isinstance(p, Invoke)]
        if self.exit is not None and len(self.exit) == len(slots):
            for i, pair in zip(slots, self.exit, strict=True):
                when, action = pair
                item = items[i]
                assert isinstance(item, Invoke)
                items[i] = item.with_goal(Exit(when, action))
        self.parts: tuple[Part, ...] = tuple(items)
        self.scheme = Scheme(scheme) if isinstance(scheme, str) else scheme
        label = "⊗" if self.scheme is Scheme.ALL else f"⊗{self.scheme.value}"
        super().__init__(name or label + "(" + ", ".join(p.name for p in self.parts) + ")")

    def invokes(self) -> tuple[Invoke, ...]:
        """The child invocations among the parts."""
        return tuple(p for p in self.parts if isinstance(p, Invoke))
