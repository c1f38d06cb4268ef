"""The domains `taskhier learn` and `taskhier solve` know, with their variants and optima."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from taskhier.domains.fourroom.learning import fourroom_problem, hierarchy_values
from taskhier.domains.fourroom.learning import optimal_mean_return as fourroom_optimum
from taskhier.domains.taxi.env import VARIANTS
from taskhier.domains.taxi.model import optimal_mean_return as taxi_optimum
from taskhier.domains.taxi.problem import taxi_problem
from taskhier.domains.twoagent import twoagent_problem
from taskhier.domains.twotaxi import solve_two_taxis
from taskhier.learning.problem import Problem


@dataclass(frozen=True)
class LearningDomain:
    """A named domain: its variants, how to build a problem, and its exact optimum."""

    variants: tuple[str, ...]
    make: Callable[[str, bool], Problem] | None
    optimum: Callable[[str], float]
    notes: Callable[[str], str]

    def require_learnable(self, name: str) -> Callable[[str, bool], Problem]:
        """The problem factory, or an error for a domain that is only solved exactly."""
        if self.make is None:
            raise ValueError(f"{name} has an exact solver only; `taskhier solve {name}`")
        return self.make

    def check(self, name: str, variant: str) -> None:
        if variant not in self.variants:
            raise ValueError(
                f"unknown {name} variant {variant!r} (known: {', '.join(self.variants)})"
            )


def _fourroom(variant: str, abstraction: bool) -> Problem:
    structure, _, scheme = variant.partition("-")
    return fourroom_problem(structure, scheme or "all").with_abstraction(abstraction)


def _fourroom_notes(variant: str) -> str:
    if variant == "sequential":
        return "joint-move optimum; one axis at a time cannot reach it"
    scheme = variant.partition("-")[2]
    best = sum(hierarchy_values(scheme).values()) / 100
    return f"best within the hierarchy: {best:.3f}"


def _soccer_striker(variant: str, abstraction: bool) -> Problem:
    raise ValueError(
        "soccer-striker is a simulator sub-task with its own SMDP-Q trainer, not a tabular "
        "Problem: `taskhier learn soccer-striker` or `python -m "
        "taskhier.domains.soccer.learned train` (docs/learning-soccer.md)"
    )


DOMAINS: dict[str, LearningDomain] = {
    "taxi": LearningDomain(
        tuple(VARIANTS),
        taxi_problem,
        taxi_optimum,
        lambda v: "upper bound: the redraw phase is hidden" if "fickle" in v else "",
    ),
    "fourroom": LearningDomain(
        ("concurrent-all", "concurrent-any", "concurrent-continue", "sequential"),
        _fourroom,
        lambda v: fourroom_optimum(),
        _fourroom_notes,
    ),
    "twotaxi": LearningDomain(
        ("dry", "dietterich"),
        None,
        lambda v: solve_two_taxis(v).mean_start_return,
        lambda v: (
            f"joint value iteration; |joint − sum of parts| ≤ {solve_two_taxis(v).max_abs_gap}"
        ),
    ),
    "twoagent": LearningDomain(
        ("default",),
        lambda v, a: twoagent_problem(),
        lambda v: float(twoagent_problem().optimum or 0.0),
        lambda v: "sum of the agents' optima",
    ),
    "soccer-striker": LearningDomain(
        ("kick",),
        _soccer_striker,
        lambda v: math.nan,
        lambda v: "the Striker's kick decision in the simulator: no exact optimum",
    ),
}
