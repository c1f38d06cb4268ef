"""Decision-tree policies (paper §II-E): policies as data over named variables.

Write a tree in the indented if/elif/else text form (`DecisionTree.parse`), or learn one
from examples with scikit-learn's CART (`distil`, `from_sklearn`); print it as rules, draw
it as DOT, and `compile` it into a plain Python function for a module's `policy`.
"""

from taskhier.policies.expr import Expression
from taskhier.policies.features import Encoder, OneHot
from taskhier.policies.learn import Distillation, distil, from_sklearn
from taskhier.policies.nodes import Branch, Leaf, Node
from taskhier.policies.role import (
    ALGORITHM_1,
    ROLE_CONSTANTS,
    RoleState,
    hand_coded_role,
    random_role_states,
    role_tree,
)
from taskhier.policies.tree import DecisionTree

__all__ = [
    "ALGORITHM_1",
    "ROLE_CONSTANTS",
    "Branch",
    "DecisionTree",
    "Distillation",
    "Encoder",
    "Expression",
    "Leaf",
    "Node",
    "OneHot",
    "RoleState",
    "distil",
    "from_sklearn",
    "hand_coded_role",
    "random_role_states",
    "role_tree",
]
