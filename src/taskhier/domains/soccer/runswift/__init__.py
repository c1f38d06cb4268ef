"""The rUNSWift 2010 team (paper §III) as a nine-level task-hierarchy: the game controller,
players, roles, striker / supporter / goalie, localise ⊕ approach, head ⊗ body, the walk,
the legs and the joint motors, one file per module family (:mod:`.hierarchy` puts them
together). Each robot runs its own copy (:class:`RunswiftRobot`), and :class:`RunswiftTeam`
makes and keeps one side's robots."""

from taskhier.domains.soccer.runswift.hierarchy import build_hierarchy
from taskhier.domains.soccer.runswift.team import RunswiftRobot, RunswiftTeam
from taskhier.domains.soccer.runswift.timing import BEHAVIOUR_PERIOD

__all__ = ["BEHAVIOUR_PERIOD", "RunswiftRobot", "RunswiftTeam", "build_hierarchy"]
