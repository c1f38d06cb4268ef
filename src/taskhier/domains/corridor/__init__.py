"""A corridor of rooms: the smallest domain whose optimal values are known in closed form."""

from taskhier.domains.corridor.env import CorridorEnv
from taskhier.domains.corridor.problem import corridor_problem, optimal_return

__all__ = ["CorridorEnv", "corridor_problem", "optimal_return"]
