"""Perception filters for robot modules: a Kalman ball tracker and a particle-filter localiser.

Both are plain classes meant to live in a module's memory (see ``docs/perception.md``): the
module's ``observe`` feeds them each frame and returns their estimate, whose ``block`` is the
module's output to its parent.
"""

from taskhier.perception.ball_tracker import BallBlock, BallEstimate, BallTracker
from taskhier.perception.frames import Frame, by_block, localise, track_ball
from taskhier.perception.localiser import (
    HasGoalPosts,
    Localiser,
    LocaliserBlock,
    Observation,
    PoseEstimate,
    field_bounds,
    goal_post_landmarks,
)

__all__ = [
    "BallBlock",
    "BallEstimate",
    "BallTracker",
    "Frame",
    "HasGoalPosts",
    "Localiser",
    "LocaliserBlock",
    "Observation",
    "PoseEstimate",
    "by_block",
    "field_bounds",
    "goal_post_landmarks",
    "localise",
    "track_ball",
]
