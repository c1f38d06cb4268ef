"""The rUNSWift Striker's kick decision learned with SMDP-Q in the simulator (issue 13, goal
4): when to stop aligning and kick, and with which foot, among the Striker's own child
actions, from what the robot's own perception gives; distilled into a decision tree
(paper §II-E) that can replace the hand-coded choice. See docs/learning-soccer.md."""

from taskhier.domains.soccer.learned.features import ACTIONS, DECISION_DISTANCE, KickView
from taskhier.domains.soccer.learned.policy import StrikerPolicy, TablePolicy, TreePolicy

__all__ = [
    "ACTIONS",
    "DECISION_DISTANCE",
    "KickView",
    "StrikerPolicy",
    "TablePolicy",
    "TreePolicy",
]
