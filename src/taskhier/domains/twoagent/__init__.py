"""Two agents on disjoint state variables with independent rewards, under one ⊗."""

from taskhier.domains.twoagent.env import TwoCorridorsEnv
from taskhier.domains.twoagent.problem import exact_value, joint_values, twoagent_problem

__all__ = ["TwoCorridorsEnv", "exact_value", "joint_values", "twoagent_problem"]
