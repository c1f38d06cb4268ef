"""taskhier: task-hierarchies of modules with concurrent abstract actions.

Build `Module`s with `Primitive`, `Invoke`, `Sequential` (⊕) and `Concurrent` (⊗) actions,
validate them as a `Hierarchy`, and run them with an `Engine` in polling or hierarchical mode.
Give a module a `LearnedPolicy` and train it with a `HierarchicalLearner` (MAXQ-Q, SMDP-Q) or
a `FlatQLearner` on a `Problem`; `evaluate` runs the learned values in an engine.
A module's policy may be a `DecisionTree` (hand-written, or distilled from examples with
scikit-learn's CART by `distil`), compiled into plain Python with `as_policy()`.

Names are imported on first use (`taskhier.Engine` loads the execution package then), so
`import taskhier` and `taskhier --version` do not load numpy, Gymnasium or scikit-learn.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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
        ModuleError,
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
    from taskhier.parallel import JobError, ParallelError, run_seeds
    from taskhier.policies import Branch, DecisionTree, Leaf, distil, from_sklearn

#: Where each public name is defined: the package imports it only when it is first used.
_HOMES: dict[str, str] = {
    "NULL": "taskhier.core",
    "Action": "taskhier.core",
    "Concurrent": "taskhier.core",
    "ExecutionError": "taskhier.core",
    "Exit": "taskhier.core",
    "Hierarchy": "taskhier.core",
    "HierarchyError": "taskhier.core",
    "Invoke": "taskhier.core",
    "Module": "taskhier.core",
    "ModuleError": "taskhier.core",
    "Null": "taskhier.core",
    "Primitive": "taskhier.core",
    "Scheme": "taskhier.core",
    "Sequential": "taskhier.core",
    "Clock": "taskhier.execution",
    "Engine": "taskhier.execution",
    "Instance": "taskhier.execution",
    "ManualClock": "taskhier.execution",
    "Mode": "taskhier.execution",
    "NodeRecord": "taskhier.execution",
    "StepClock": "taskhier.execution",
    "TickRecord": "taskhier.execution",
    "TraceWriter": "taskhier.execution",
    "WallClock": "taskhier.execution",
    "read_trace": "taskhier.execution",
    "FlatQLearner": "taskhier.learning",
    "HierarchicalLearner": "taskhier.learning",
    "LearnedPolicy": "taskhier.learning",
    "Problem": "taskhier.learning",
    "evaluate": "taskhier.learning",
    "JobError": "taskhier.parallel",
    "ParallelError": "taskhier.parallel",
    "run_seeds": "taskhier.parallel",
    "Branch": "taskhier.policies",
    "DecisionTree": "taskhier.policies",
    "Leaf": "taskhier.policies",
    "distil": "taskhier.policies",
    "from_sklearn": "taskhier.policies",
}

__version__ = "0.1.0"

__all__ = [
    "NULL",
    "Action",
    "Branch",
    "Clock",
    "Concurrent",
    "DecisionTree",
    "Engine",
    "ExecutionError",
    "Exit",
    "FlatQLearner",
    "HierarchicalLearner",
    "Hierarchy",
    "HierarchyError",
    "Instance",
    "Invoke",
    "JobError",
    "Leaf",
    "LearnedPolicy",
    "ManualClock",
    "Mode",
    "Module",
    "ModuleError",
    "NodeRecord",
    "Null",
    "ParallelError",
    "Primitive",
    "Problem",
    "Scheme",
    "Sequential",
    "StepClock",
    "TickRecord",
    "TraceWriter",
    "WallClock",
    "__version__",
    "distil",
    "evaluate",
    "from_sklearn",
    "read_trace",
    "run_seeds",
]


def __getattr__(name: str) -> Any:
    """Import a public name from its home on first use, and keep it."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'taskhier' has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
