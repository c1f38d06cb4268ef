"""taskhier: task-hierarchies of modules with concurrent abstract actions.

Build `Module`s with `Primitive`, `Invoke`, `Sequential` (⊕) and `Concurrent` (⊗) actions,
validate them as a `Hierarchy`, and run them with an `Engine` in polling or hierarchical mode.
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

__version__ = "0.1.0"

__all__ = [
    "NULL",
    "Action",
    "Clock",
    "Concurrent",
    "Engine",
    "ExecutionError",
    "Exit",
    "Hierarchy",
    "HierarchyError",
    "Instance",
    "Invoke",
    "ManualClock",
    "Mode",
    "Module",
    "NodeRecord",
    "Null",
    "Primitive",
    "Scheme",
    "Sequential",
    "StepClock",
    "TickRecord",
    "TraceWriter",
    "WallClock",
    "__version__",
    "read_trace",
]
