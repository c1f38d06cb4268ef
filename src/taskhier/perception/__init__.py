"""Perception filters for robot modules: a Kalman ball tracker and a particle-filter localiser
over a field map of posts, lines, corners and the centre circle.

Both are plain classes meant to live in a module's memory (see ``docs/perception.md``): the
module's ``observe`` feeds them each frame and returns their estimate, whose ``block`` is the
module's output to its parent.
"""

from taskhier.perception.ball_tracker import BallBlock, BallEstimate, BallTracker
from taskhier.perception.distance_map import DistanceMap
from taskhier.perception.field_map import FieldMap, FieldShape, field_map
from taskhier.perception.frames import Frame, by_block, localise, track_ball
from taskhier.perception.localiser import (
    FEATURE_NOISE,
    POST_NOISE,
    LazyPoseEstimate,
    Localiser,
    LocaliserBlock,
    LocaliserSummary,
    Observation,
    PoseEstimate,
    SensorNoise,
)

__all__ = [
    "FEATURE_NOISE",
    "POST_NOISE",
    "BallBlock",
    "BallEstimate",
    "BallTracker",
    "DistanceMap",
    "FieldMap",
    "FieldShape",
    "Frame",
    "LazyPoseEstimate",
    "Localiser",
    "LocaliserBlock",
    "LocaliserSummary",
    "Observation",
    "PoseEstimate",
    "SensorNoise",
    "by_block",
    "field_map",
    "localise",
    "track_ball",
]
