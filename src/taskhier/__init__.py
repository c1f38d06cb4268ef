"""taskhier: task-hierarchies of modules with concurrent abstract actions.

Build `Module`s with `Primitive`, `Invoke`, `Sequential` (⊕) and `Concurrent` (⊗) actions,
validate them as a `Hierarchy`, and run them with an `Engine` in polling or hierarchical mode.
Give a module a `LearnedPolicy` and train it with a `HierarchicalLearner` (MAXQ-Q, SMDP-Q) or
a `FlatQLearner` on a `Problem`; `evaluate` runs the learned values in an engine.
"""

from taskhier.core import (
    NULL,
    Action,
    Concurrent,
    ExecutionError,
    Exit,
    Hierarchy,
    HierarchyError,
    Invoke,
    Module,
    Null,
    Primitive,
    Scheme,
    Sequential,
)
from taskhier.execution import (
    Clock,
    Engine,
    Instance,
    ManualClock,
    Mode,
    NodeRecord,
    StepClock,
    TickRecord,
    TraceWriter,
    WallClock,
    read_trace,
)
from taskhier.learning import (
    FlatQLearner,
    HierarchicalLearner,
    LearnedPolicy,
    Problem,
    evaluate,
)

__version__ = "0.1.0"

__all__ = [
    "NULL",
    "Action",
    "Clock",
    "Concurrent",
    "Engine",
    "ExecutionError",
    "Exit",
    "FlatQLearner",
    "HierarchicalLearner",
    "Hierarchy",
    "HierarchyError",
    "Instance",
    "Invoke",
    "LearnedPolicy",
    "ManualClock",
    "Mode",
    "Module",
    "NodeRecord",
    "Null",
    "Primitive",
    "Problem",
    "Scheme",
    "Sequential",
    "StepClock",
    "TickRecord",
    "TraceWriter",
    "WallClock",
    "__version__",
    "evaluate",
    "read_trace",
]
