"""Where a user's function failed during a tick, worked out only after it has raised.

The engine calls observe, policies, exits and hooks without wrappers: one try block around
the tick costs nothing until something raises. The failure's traceback then tells which
engine function called the user code that raised, which instance it was running for (from
its local variables) and so the stage (from the function and how far it had got).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from types import CodeType, FrameType, FunctionType, TracebackType
from typing import Any

from taskhier.core.errors import ExecutionError, ModuleError, module_error
from taskhier.execution.compile import GENERATED, STAGES, read_argument
from taskhier.execution.instance import Instance
from taskhier.execution.plans import PrimitivePlan, SequentialPlan

Where = tuple[Instance, str]
_Reader = Callable[[dict[str, Any]], Where]
_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def explain(error: Exception, tick: int) -> ModuleError | None:
    """The `ModuleError` for an exception a module's function raised in `tick`, or None when
    the exception is the engine's own (an `ExecutionError` already names its instance) or
    did not come from a module's function."""
    if isinstance(error, ExecutionError):
        return None
    where = locate(error.__traceback__)
    if where is None:
        return None
    inst, stage = where
    return module_error(error, path=inst.path, module=inst.module.name, tick=tick, stage=stage)


def locate(tb: TracebackType | None) -> Where | None:
    """The instance and stage of the innermost engine frame that called the failing user code
    (an engine frame whose callee is itself engine code did not call user code)."""
    found = None
    while tb is not None:
        here = _stage(tb.tb_frame, tb.tb_lineno)
        following = tb.tb_next
        if here is not None and (following is None or not _in_engine(following.tb_frame)):
            found = here
        tb = following
    return found


def _stage(frame: FrameType, line: int) -> Where | None:
    code = frame.f_code
    reader = _READERS.get(code)
    if reader is not None:
        return reader(frame.f_locals)
    if code.co_filename.startswith(GENERATED):
        found = frame.f_globals[STAGES].get(line)
        if found is None:
            return None
        name, stage = found  # the instance is a closure variable of the generated function
        return frame.f_locals[name], stage
    return None


def _in_engine(frame: FrameType) -> bool:
    name = frame.f_code.co_filename
    return name.startswith(GENERATED) or os.path.dirname(os.path.abspath(name)) == _PACKAGE


def _closures(outer: Callable[..., Any], reader: _Reader, *names: str) -> dict[CodeType, _Reader]:
    """The code of the functions `outer` defines inside itself, by name, each with `reader`."""
    assert isinstance(outer, FunctionType)
    consts = outer.__code__.co_consts
    found = {c: reader for c in consts if isinstance(c, CodeType) and c.co_name in names}
    assert len(found) == len(names), f"{outer.__qualname__} no longer defines all of {names}"
    return found


def _policy(values: dict[str, Any]) -> Where:
    return values["self"], "policy"


def _checked(values: dict[str, Any]) -> Where:
    return values["self"], "available" if "plan" in values else "policy"


_READERS: dict[CodeType, _Reader] = {
    Instance.start.__code__: lambda v: (v["self"], "exit" if "ex" in v else "on_start"),
    Instance.interrupt.__code__: lambda v: (
        v["self"],
        "listener" if "listener" in v else "on_interrupt",
    ),
    PrimitivePlan.step.__code__: lambda v: (v["self"].owner, "value"),
    SequentialPlan._pick.__code__: lambda v: (v["self"].owner, "choose"),
    read_argument.__code__: lambda v: (v["inst"], "argument"),
    **_closures(Instance._make_decide, _policy, "from_instance", "from_table", "from_state"),
    **_closures(Instance._make_decide, _policy, "from_state_and_call"),
    **_closures(Instance._make_decide, _checked, "checked"),
}
