"""Running hierarchies: the engine, instances, clocks and execution-tree records."""

from taskhier.execution.clock import Clock, ManualClock, StepClock, WallClock
from taskhier.execution.engine import Engine, Mode
from taskhier.execution.instance import Instance
from taskhier.execution.trace import NodeRecord, TickRecord, TraceWriter, read_trace

__all__ = [
    "Clock",
    "Engine",
    "Instance",
    "ManualClock",
    "Mode",
    "NodeRecord",
    "StepClock",
    "TickRecord",
    "TraceWriter",
    "WallClock",
    "read_trace",
]
