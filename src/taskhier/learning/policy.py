"""Learned policies: module policies that read a learner's values, executed by the engine."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

from taskhier.core.actions import Action, Invoke
from taskhier.core.errors import ExecutionError
from taskhier.execution.engine import Mode
from taskhier.learning.graph import Context

if TYPE_CHECKING:
    from taskhier.execution.instance import Instance
    from taskhier.learning.graph import ActionRef, Node


class ValueSource(Protocol):
    """What a learned policy asks of its learner."""

    def greedy(
        self, node: Node, ctx: Context, sensors: Any, running: tuple[Invoke | None, ...] = ()
    ) -> ActionRef: ...


class LearnedPolicy:
    """The policy of a module whose values are learned.

    Put it on a module (`Module(..., policy=LearnedPolicy())`); a learner binds it when it
    is built. In an engine it acts greedily on the learned values: every tick under polling
    (hierarchically greedy execution), at each decision under hierarchical execution.
    """

    learns = True

    def __init__(self) -> None:
        self.learner: ValueSource | None = None
        self.node: Node | None = None

    def bind(self, learner: ValueSource, node: Node) -> None:
        """Attach the learner whose values this policy follows."""
        self.learner = learner
        self.node = node

    def choose(self, instance: Instance) -> Action:
        learner, node = self.learner, self.node
        if learner is None or node is None:
            raise ExecutionError(
                f"{instance.path}: module {instance.module.name!r} has a learned policy that "
                "no learner has been bound to yet (build a learner on the problem first)"
            )
        running: tuple[Invoke | None, ...] = ()
        if instance.engine.mode is Mode.HIERARCHICAL:
            running = tuple(kid.call for kid in instance.children.values() if kid.active)
        context = Context.of(instance.call)
        return learner.greedy(node, context, instance.engine.sensors, running).action
