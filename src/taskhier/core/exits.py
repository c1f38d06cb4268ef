"""Exits: the conditions under which a module terminates and returns control to its parent."""

from __future__ import annotations

import operator
from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from taskhier.core.actions import Action


class Exit:
    """An exit (s, a): in a state matching `when` the module takes `action`, then terminates.

    `when` is a state value (compared with ==) or a predicate on the state. With
    `action=None` the exit is a pure termination condition: the module ends at once,
    before acting, as in MAXQ.
    """

    __slots__ = ("action", "test", "when")

    def __init__(self, when: Any, action: Action | None = None) -> None:
        self.when = when
        self.action = action
        self.test: Callable[[Any], bool] = when if callable(when) else partial(operator.eq, when)

    def __repr__(self) -> str:
        when = getattr(self.when, "__name__", None) if callable(self.when) else repr(self.when)
        if self.action is None:
            return f"Exit({when})"
        return f"Exit({when}, {self.action.name})"
