"""Compiled actions: one plan object per (instance, action), built once, stepped every tick.

A plan's `step()` executes one tick of its action and returns RUNNING (acted, continues),
DONE (acted, finished this tick), SKIPPED (finished without acting, e.g. a child whose
termination condition already held, so the owner re-decides in the same tick) or STOPPED
(acted, then ended by an ANY / CONTINUE scheme before every child reached its exit: the
action is over but its exit tuple was not reached).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from taskhier.core.actions import Action, Invoke, Scheme
from taskhier.core.errors import ExecutionError

if TYPE_CHECKING:
    from taskhier.execution.instance import Instance

RUNNING = 0
DONE = 1
SKIPPED = 2
STOPPED = 3


class Plan(ABC):
    """Base plan: the action it runs and the instance that owns it.

    `instant` plans (primitive, null, a ⊗ of primitives) last one tick and are re-decided
    every tick in both modes; they stay the owner's running plan only so that it can be
    inspected. `go` is what a compiled instance calls to step the plan: `step` itself, or a
    function generated for it (`execution/codegen.py`) that does the same.
    """

    __slots__ = ("action", "go", "owner")
    instant = False

    def __init__(self, owner: Instance, action: Action) -> None:
        self.owner = owner
        self.action = action
        self.go: Callable[[], int] = self.step

    def start(self) -> None:
        """Called when the owner switches to this plan."""

    @abstractmethod
    def step(self) -> int:
        """Execute one tick; return RUNNING, DONE, SKIPPED or STOPPED."""

    def interrupt(self) -> None:
        """Called when the owner leaves this plan before it finished."""

    def children(self) -> tuple[Instance, ...]:
        """Child instances this plan may run."""
        return ()

    def commands(self, effector: str) -> bool:
        """Whether this plan itself writes `effector` (used to explain a conflict)."""
        return False


class PrimitivePlan(Plan):
    """Writes one effector of the joint command; a callable value is evaluated on the state."""

    __slots__ = ("dynamic", "effector", "value")
    instant = True

    def __init__(self, owner: Instance, action: Action, effector: str, value: Any) -> None:
        super().__init__(owner, action)
        self.effector = effector
        self.value = value
        self.dynamic = callable(value)

    def step(self) -> int:
        owner = self.owner
        command = owner.engine.command
        effector = self.effector
        if effector in command:
            owner.engine.conflict(effector, self)
        command[effector] = self.value(owner.state) if self.dynamic else self.value
        return DONE

    def commands(self, effector: str) -> bool:
        return effector == self.effector


class NullPlan(Plan):
    """Does nothing for one tick."""

    __slots__ = ()
    instant = True

    def step(self) -> int:
        return DONE


class InvokePlan(Plan):
    """Unitary abstract action: starts the child with this invocation and runs it."""

    __slots__ = ("call", "child")

    def __init__(self, owner: Instance, action: Invoke, child: Instance) -> None:
        super().__init__(owner, action)
        self.child = child
        self.call = action

    def start(self) -> None:
        self.child.start(self.call)

    def step(self) -> int:
        return self.child.run()

    def interrupt(self) -> None:
        self.child.interrupt()

    def children(self) -> tuple[Instance, ...]:
        return (self.child,)


class SequentialPlan(Plan):
    """⊕: one child at a time, each once; the next child is chosen at run time by state.

    Under polling the chooser is consulted every tick, and a change interrupts the current
    child (which stays to be done); under hierarchical execution a child keeps control.
    """

    __slots__ = ("calls", "choose", "current", "kids", "last_calls", "remaining")

    def __init__(
        self,
        owner: Instance,
        action: Action,
        kids: Sequence[Instance],
        calls: Sequence[Invoke],
        last_calls: Sequence[Invoke],
        choose: Callable[[Any, Sequence[Invoke]], Invoke] | None,
    ) -> None:
        super().__init__(owner, action)
        self.kids = tuple(kids)
        self.calls = tuple(calls)
        self.last_calls = tuple(last_calls)
        self.choose = choose
        self.remaining: list[int] = []
        self.current = -1

    def start(self) -> None:
        self.remaining = list(range(len(self.kids)))
        self.current = -1

    def _pick(self) -> int:
        remaining = self.remaining
        if self.choose is None:
            return remaining[0]
        options = [self.calls[i] for i in remaining]
        chosen = self.choose(self.owner.state, options)
        for i in remaining:
            if self.calls[i] is chosen:
                return i
        raise ExecutionError(
            f"{self.owner.path}: sequential chooser returned {chosen!r}, which is not one of "
            f"the remaining parts {[c.name for c in options]}"
        )

    def step(self) -> int:
        polling = self.owner.engine.polling
        while True:
            index = self.current
            if index < 0 or (polling and len(self.remaining) > 1):
                chosen = self._pick()
                if chosen != index:
                    if index >= 0:
                        self.kids[index].interrupt()
                    index = self.current = chosen
                    last = len(self.remaining) == 1
                    self.kids[index].start(self.last_calls[index] if last else self.calls[index])
            outcome = self.kids[index].run()
            if outcome == RUNNING:
                return RUNNING
            self.remaining.remove(index)
            self.current = -1
            if not self.remaining:
                return outcome
            if outcome == DONE:
                return RUNNING

    def interrupt(self) -> None:
        if self.current >= 0:
            self.kids[self.current].interrupt()
            self.current = -1

    def children(self) -> tuple[Instance, ...]:
        return self.kids


class ConcurrentPlan(Plan):
    """⊗: all children at once, ended by the ALL, ANY or CONTINUE termination scheme.

    An ALL ⊗ made only of primitives (a robot's motors) completes in the tick it starts, so
    it is `instant`, like one primitive: it stays the running plan instead of being dropped,
    switched to and started again each tick, and an owner with a decision period keeps it
    between decisions as it keeps a primitive.
    """

    __slots__ = ("calls", "instant", "kids", "leaves", "scheme")

    def __init__(
        self,
        owner: Instance,
        action: Action,
        kids: Sequence[Instance],
        calls: Sequence[Invoke],
        leaves: Sequence[Plan],
        scheme: Scheme,
    ) -> None:
        super().__init__(owner, action)
        self.kids = tuple(kids)
        self.calls = tuple(calls)
        self.leaves = tuple(leaves)
        self.scheme = scheme
        self.instant = not self.kids and scheme is Scheme.ALL

    def start(self) -> None:
        keep = self.scheme is Scheme.CONTINUE
        for kid, call in zip(self.kids, self.calls, strict=True):
            if keep and kid.active and kid.call is call:
                continue
            kid.start(call)

    def step(self) -> int:
        for leaf in self.leaves:
            leaf.step()
        kids = self.kids
        if self.scheme is Scheme.ALL:
            return self._step_all(kids)
        finished = skipped = 0
        for kid in kids:
            outcome = kid.run()
            if outcome != RUNNING:
                finished += 1
                if outcome == SKIPPED:
                    skipped += 1
        if not finished:
            return RUNNING
        if self.scheme is Scheme.ANY:
            for kid in kids:
                if kid.active:
                    kid.interrupt()
        if finished < len(kids):
            return STOPPED
        return SKIPPED if skipped == len(kids) and not self.leaves else DONE

    def _step_all(self, kids: tuple[Instance, ...]) -> int:
        tick = self.owner.engine.tick_no
        for kid in kids:
            if kid.sensed != tick:
                kid.sense()
            if kid.exit_found is None:
                break
        else:
            return self._finish_all(kids)
        for kid in kids:
            if kid.sensed != tick:
                kid.sense()
            if kid.exit_found is None:
                kid.run()
            else:
                kid.wait()
        return RUNNING

    def _finish_all(self, kids: tuple[Instance, ...]) -> int:
        running = skipped = 0
        for kid in kids:
            outcome = kid.run()
            if outcome == RUNNING:
                running += 1
            elif outcome == SKIPPED:
                skipped += 1
        if running:
            return RUNNING
        return SKIPPED if skipped == len(kids) and not self.leaves else DONE

    def interrupt(self) -> None:
        for kid in self.kids:
            if kid.active:
                kid.interrupt()

    def children(self) -> tuple[Instance, ...]:
        return self.kids

    def commands(self, effector: str) -> bool:
        return any(leaf.commands(effector) for leaf in self.leaves)
