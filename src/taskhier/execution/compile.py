"""Code generation for the hot path: a sensing function specialised to each instance.

The generated function reads sensors and child blocks straight into local variables, calls
the observation and partition functions once, and finds the exit that holds; it is built
once per instance, so the per-tick cost has no loops over inputs and no lists.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from types import CodeType
from typing import TYPE_CHECKING, Any

from taskhier.core.errors import ExecutionError
from taskhier.core.hierarchy import ARGUMENT

if TYPE_CHECKING:
    from taskhier.execution.instance import Instance

#: How the file name of every generated `sense()` starts (the instance path follows); every
#: generated function's file name starts with ``"<taskhier "``.
SENSE_FILE = "<taskhier sense "


def compile_sense(inst: Instance) -> Callable[[], None]:
    """Build `inst.sense()`: state, block and exit of this tick, memoised by the caller."""
    env: dict[str, Any] = {
        "inst": inst,
        "engine": inst.engine,
        "observe": inst.observe,
        "partition": inst.partition,
        "missing": missing_sensor,
        "argument": read_argument,
    }
    body = ["tick = engine.tick_no", "inst.sensed = tick"]
    values = []
    sensors = [
        inst.prefix + s for s in inst.sources if isinstance(s, str) and not s.startswith(ARGUMENT)
    ]
    if sensors:
        body.append("sensors = engine.sensors")
    for index, source in enumerate(inst.sources):
        name = f"v{index}"
        values.append(name)
        if isinstance(source, str) and source.startswith(ARGUMENT):
            body.append(f"{name} = argument(inst, {source[1:]!r})")
        elif isinstance(source, str):
            body.append(f"{name} = sensors[{inst.prefix + source!r}]")
        else:
            env[f"src{index}"] = source
            body.append(f"if src{index}.sensed != tick: src{index}.sense()")
            body.append(f"{name} = src{index}.block")
    if inst.observe is None:
        if not values:
            body.append("state = None")
        elif len(values) == 1:
            body.append(f"state = {values[0]}")
        else:
            body.append(f"state = ({', '.join(values)},)")
    elif inst.uses_memory:
        body.append(f"state = observe({', '.join(['inst.memory', *values])})")
    else:
        body.append(f"state = observe({', '.join(values)})")
    body.append("inst.state = state")
    body.append("inst.block = state" if inst.partition is None else "inst.block = partition(state)")
    body += [
        "for ex in inst.exits:",
        "    if ex.test(state):",
        "        inst.exit_found = ex",
        "        break",
        "else:",
        "    inst.exit_found = None",
    ]
    if sensors:
        body = [
            "try:",
            *("    " + line for line in body),
            "except KeyError as error:",
            f"    missing(inst, {tuple(sensors)!r}, error)",
            "    raise",
        ]
    source = "def sense():\n" + "\n".join("    " + line for line in body) + "\n"
    exec(_compiled(source, f"{SENSE_FILE}{inst.path}>"), env)
    function: Callable[[], None] = env["sense"]
    return function


@functools.lru_cache(maxsize=8192)
def _compiled(source: str, filename: str) -> CodeType:
    """Compiled source, shared by the instances of every engine that generate the same text."""
    return compile(source, filename, "exec")


def read_argument(inst: Instance, name: str) -> Any:
    """An argument of the instance's invocation; a callable one is evaluated on the invoking
    instance's state of this tick (so walk parameters can follow the caller's state)."""
    call = inst.call
    if call is None or name not in call.params:
        raise ExecutionError(
            f"{inst.path}: input '@{name}' reads an invocation argument, but the instance is "
            f"{'not invoked' if call is None else f'invoked as {call.name} without it'}"
        )
    value = call.params[name]
    if callable(value):
        parent = inst.parent
        if parent is not None:
            if parent.sensed != inst.engine.tick_no:
                parent.sense()
            return value(parent.state)
    return value


def missing_sensor(inst: Instance, names: tuple[str, ...], error: KeyError) -> None:
    """Turn a KeyError for an absent sensor into an error naming the reader."""
    provided = inst.engine.sensors
    for name in names:
        if name not in provided:
            raise ExecutionError(
                f"{inst.path}: reads sensor {name!r}, which the environment did not provide "
                f"in tick {inst.engine.tick_no} (got: {sorted(provided)})"
            ) from error
