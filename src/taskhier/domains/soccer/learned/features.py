"""What the learned kick decision sees: the Striker's own inputs (its ball tracker, localiser
and attack direction), as numbers and as the cells of the value table."""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Final

from taskhier.domains.soccer.nao.kick_spot import KICK_X
from taskhier.domains.soccer.runswift.geometry import goal_bearing
from taskhier.execution.instance import Instance

#: The decision's choices, named as the Striker's actions they run: keep approaching
#: (``localise⊕approach``: align with the hand-coded walk types) or kick with one foot.
ACTIONS: Final = ("approach", "kick(L)", "kick(R)")
#: The Striker action each choice runs.
STRIKER_ACTION: Final = {
    "approach": "localise⊕approach",
    "kick(L)": "kick(L)",
    "kick(R)": "kick(R)",
}
#: The choice is learned only with the ball this near (m); farther away the Striker
#: approaches, as the hand-coded one does.
DECISION_DISTANCE: Final = 0.45
#: Cell edges of the value table: the ball ahead of the kick spot's x (m), the ball to the
#: left of the feet's middle (m; the two kick spots are at ±0.055), the goal's bearing (rad).
AHEAD_EDGES: Final = (-0.05, -0.02, 0.0, 0.035, 0.07, 0.12)
SIDE_EDGES: Final = (-0.10, -0.08, -0.03, 0.0, 0.03, 0.08, 0.10)
GOAL_EDGES: Final = (-0.7, -0.35, -0.15, 0.15, 0.35, 0.7)
#: The variables a distilled tree reads (see :meth:`KickView.variables`).
FEATURES: Final = ("ahead", "side", "goal", "ball_dist")

Cell = tuple[int, int, int]


@dataclass(frozen=True, slots=True)
class KickView:
    """The ball relative to the feet's middle (``feet_x`` ahead, ``feet_y`` left, m), its
    distance from the robot (m), the opponent goal's bearing (rad) from the localiser's
    pose, whether the localiser is localised, and the Striker's phase (``ready``: the
    hand-coded kick spot holds for the Striker's foot ``leg``)."""

    feet_x: float
    feet_y: float
    distance: float
    goal: float
    localised: bool
    phase: str
    leg: str

    @classmethod
    def of(cls, striker: Instance) -> KickView:
        """What a Striker instance reads this tick (its state and its perception inputs)."""
        kids = striker.children
        ball = kids["BallTracker"].block
        pose = kids["Localiser"].block
        attack = kids["Attack"].block
        state = striker.state
        return cls(
            ball.feet_x,
            ball.feet_y,
            ball.distance,
            goal_bearing(pose, attack),
            pose.block == "localised",
            state.phase,
            state.leg,
        )

    @property
    def decides(self) -> bool:
        """Whether the learned choice applies: the ball seen, near, no kick under way."""
        return self.phase == "ready" or (
            self.phase == "approach" and self.distance <= DECISION_DISTANCE
        )

    def cell(self) -> Cell:
        """The value table's cell of this view."""
        return cell_of(self.feet_x, self.feet_y, self.goal)

    def variables(self) -> dict[str, float]:
        """The named variables a decision tree reads: ``ahead`` (the ball ahead of the kick
        spot's x), ``side`` (left of the feet's middle), ``goal``, ``ball_dist``."""
        return {
            "ahead": self.feet_x - KICK_X,
            "side": self.feet_y,
            "goal": self.goal,
            "ball_dist": self.distance,
        }


def cell_of(feet_x: float, feet_y: float, goal: float) -> Cell:
    """The value table's cell of the ball at (``feet_x``, ``feet_y``) from the feet's middle
    with the goal at bearing ``goal``."""
    return (
        bisect.bisect(AHEAD_EDGES, feet_x - KICK_X),
        bisect.bisect(SIDE_EDGES, feet_y),
        bisect.bisect(GOAL_EDGES, goal),
    )
