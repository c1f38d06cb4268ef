"""The four-room house of paper Fig. 3/4: environment, House → X ⊗ Y hierarchy, runner.

Importing this package registers the environment with Gymnasium as ``taskhier/FourRoom-v0``.
"""

import gymnasium

from taskhier.domains.fourroom.env import FourRoomEnv
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.domains.fourroom.run import EpisodeResult, run_episode

ENV_ID = "taskhier/FourRoom-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(ENV_ID, entry_point="taskhier.domains.fourroom.env:FourRoomEnv")

__all__ = ["ENV_ID", "EpisodeResult", "FourRoomEnv", "build_house", "run_episode"]
