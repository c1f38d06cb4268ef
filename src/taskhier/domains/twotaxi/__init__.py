"""Two taxis, each on its own Taxi-v4 grid with its own passenger and reward: the exact
joint solution of a concurrent domain, to check that independent values add up."""

from taskhier.domains.twotaxi.model import JointSolution, solve_two_taxis

__all__ = ["JointSolution", "solve_two_taxis"]
