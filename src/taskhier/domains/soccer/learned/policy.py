"""The Striker's policy with its kick decision taken by a chooser (a value table, a tree, or
an agent through the sub-task environment); everything else is the hand-coded Striker's."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from taskhier.core.actions import Action
from taskhier.domains.soccer.learned.features import ACTIONS, STRIKER_ACTION, Cell, KickView
from taskhier.execution.instance import Instance
from taskhier.learning.exploration import greedy_index
from taskhier.policies import DecisionTree

Chooser = Callable[[KickView], str]


class StrikerPolicy:
    """An ``InstancePolicy`` for the Striker (``RunswiftTeam(striker_policy=...)``): a kick
    under way goes on, a lost ball is searched for, a far ball approached, all as the
    hand-coded Striker does; with the ball near, ``chooser`` picks one of :data:`ACTIONS`.
    In the ``ready`` phase ApproachBall would end at once, so ``approach`` there kicks with
    the Striker's foot (as the hand-coded Striker does)."""

    def __init__(self, chooser: Chooser) -> None:
        self.chooser = chooser

    def choose(self, instance: Instance) -> Action:
        """The Striker's action this tick."""
        actions = {a.name: a for a in instance.module.actions}
        state = instance.state
        if state.phase == "kick":
            return actions[f"kick({state.leg})"]
        if state.phase == "search":
            return actions["Search"]
        view = KickView.of(instance)
        if not view.decides:
            return actions[STRIKER_ACTION["approach"]]
        pick = self.chooser(view)
        if pick == "approach" and view.phase == "ready":
            pick = f"kick({view.leg})"
        return actions[STRIKER_ACTION[pick]]


class TablePolicy:
    """A chooser acting greedily on SMDP-Q values per table cell (ties, and cells never
    visited, go to ``approach``: the hand-coded default)."""

    def __init__(self, values: Mapping[Cell, Sequence[float]]) -> None:
        self.values = {cell: list(v) for cell, v in values.items()}

    def __call__(self, view: KickView) -> str:
        return self.action_in(view.cell())

    def action_in(self, cell: Cell) -> str:
        """The greedy choice in a table cell."""
        row = self.values.get(cell)
        return ACTIONS[0] if row is None else ACTIONS[greedy_index(row)]

    def __getstate__(self) -> dict[str, Any]:
        return {"values": self.values}


class TreePolicy:
    """A chooser following a decision tree over :meth:`KickView.variables`, given in the
    text form (``taskhier.policies.text``); compiled on first use, so it pickles as text."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.tree = DecisionTree.parse(text)
        self._decide: Callable[[Mapping[str, Any]], Any] | None = None

    def __call__(self, view: KickView) -> str:
        if self._decide is None:
            self._decide = self.tree.compile("mapping")
        return str(self._decide(view.variables()))

    def __getstate__(self) -> dict[str, Any]:
        return {"text": self.text}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["text"])  # type: ignore[misc]
