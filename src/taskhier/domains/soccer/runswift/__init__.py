"""The rUNSWift 2010 team (paper §III) as one nine-level task-hierarchy: the game controller,
players, roles, striker / supporter / goalie, localise ⊕ approach, head ⊗ body, the walk,
the legs and the joint motors."""

from taskhier.domains.soccer.runswift.behaviour import BEHAVIOUR_PERIOD, build_hierarchy
from taskhier.domains.soccer.runswift.team import RunswiftTeam

__all__ = ["BEHAVIOUR_PERIOD", "RunswiftTeam", "build_hierarchy"]
