"""Soccer teams: controllers that turn each robot's sensor frames into joint commands."""

from taskhier.domains.soccer.teams.simple import SimpleRobot, SimpleTeam, simple_team

__all__ = ["SimpleRobot", "SimpleTeam", "simple_team"]
