"""Hierarchical reinforcement learning in task-hierarchies: MAXQ-Q, SMDP-Q and flat Q,
exploration schedules, state abstraction, exact dynamic programming and checkpoints."""

from taskhier.learning.dp import TabularMDP, policy_evaluation, value_iteration
from taskhier.learning.evaluate import Evaluation, evaluate
from taskhier.learning.experiment import RunConfig, RunResult, Summary, train
from taskhier.learning.exploration import Boltzmann, EpsilonGreedy
from taskhier.learning.flat import FlatQLearner
from taskhier.learning.hrl import HierarchicalLearner
from taskhier.learning.policy import LearnedPolicy
from taskhier.learning.problem import Abstraction, NoAbstraction, Problem
from taskhier.learning.tables import ValueTable

__all__ = [
    "Abstraction",
    "Boltzmann",
    "EpsilonGreedy",
    "Evaluation",
    "FlatQLearner",
    "HierarchicalLearner",
    "LearnedPolicy",
    "NoAbstraction",
    "Problem",
    "RunConfig",
    "RunResult",
    "Summary",
    "TabularMDP",
    "ValueTable",
    "evaluate",
    "policy_evaluation",
    "train",
    "value_iteration",
]
