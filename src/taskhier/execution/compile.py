"""Code generation for the hot path: a sensing function specialised to each instance.

The generated function reads sensors and child blocks straight into local variables, calls
the observation and partition functions once, and finds the exit that holds; it is built
once per instance, so the per-tick cost has no loops over inputs and no lists. `Source` and
the bytecode cache here serve every generated function (`codegen` inlines the same sensing
lines into each instance's `run()`).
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

#: How the file name of every generated function starts (`failures` looks for it).
GENERATED = "<taskhier "
#: The global of a generated function mapping its line numbers to the user's stage there.
STAGES = "__stages__"
#: The global holding a generated function's source text: `generated_source(function)`.
SOURCE = "__source__"


class Source:
    """Lines of one generated function, with the stage of the user's code on each line."""

    def __init__(self, header: str) -> None:
        self.lines = [header]
        self.stages: dict[int, str] = {}
        self.depth = 1

    def add(self, text: str, stage: str | None = None) -> None:
        self.lines.append("    " * self.depth + text)
        if stage is not None:
            self.stages[len(self.lines)] = stage

    def block(self, text: str) -> None:
        """A line that opens an indented block (``if …:``); `end()` closes it."""
        self.add(text)
        self.depth += 1

    def end(self) -> None:
        self.depth -= 1

    def build(self, name: str, filename: str, env: dict[str, Any]) -> Callable[[], Any]:
        text = "\n".join(self.lines) + "\n"
        env[STAGES] = self.stages
        env[SOURCE] = text
        exec(_compiled(text, filename), env)
        function: Callable[[], Any] = env[name]
        return function


@functools.lru_cache(maxsize=8192)
def _compiled(text: str, filename: str) -> CodeType:
    """Compiled source, shared by every instance that generates the same text (one robot's
    hierarchy in 600 engines): one copy of the bytecode, and one compilation."""
    return compile(text, filename, "exec")


def compile_sense(inst: Instance) -> Callable[[], None]:
    """Build `inst.sense()`: state, block and exit of this tick, memoised by the caller."""
    env: dict[str, Any] = {"inst": inst, "engine": inst.engine}
    src = Source("def sense():")
    src.add("tick = engine.tick_no")
    sense_lines(src, env, inst, may_exit=True)
    return src.build("sense", f"{GENERATED}sense {inst.path}>", env)


def sense_lines(src: Source, env: dict[str, Any], inst: Instance, *, may_exit: bool) -> None:
    """The lines that sense `inst` in tick ``tick``: read its inputs into locals, call observe
    and partition once, store state and block, and find the exit that holds (only when
    `may_exit`: otherwise none can)."""
    sensors = [
        inst.prefix + s for s in inst.sources if isinstance(s, str) and not s.startswith(ARGUMENT)
    ]
    if sensors:
        env["missing"] = missing_sensor
        src.block("try:")
    src.add("inst.sensed = tick")
    if sensors:
        src.add("sensors = engine.sensors")
    values = []
    for index, source in enumerate(inst.sources):
        name = f"v{index}"
        values.append(name)
        if isinstance(source, str) and source.startswith(ARGUMENT):
            env["argument"] = read_argument
            src.add(f"{name} = argument(inst, {source[1:]!r})")
        elif isinstance(source, str):
            src.add(f"{name} = sensors[{inst.prefix + source!r}]", "sensors")
        else:
            env[f"src{index}"] = source
            src.add(f"if src{index}.sensed != tick: src{index}.sense()")
            src.add(f"{name} = src{index}.block")
    if inst.observe is None:
        if not values:
            src.add("state = None")
        elif len(values) == 1:
            src.add(f"state = {values[0]}")
        else:
            src.add(f"state = ({', '.join(values)},)")
    else:
        env["observe"] = inst.observe
        args = ", ".join(["inst.memory", *values] if inst.uses_memory else values)
        src.add(f"state = observe({args})", "observe")
    src.add("inst.state = state")
    if inst.partition is None:
        src.add("inst.block = state")
    else:
        env["partition"] = inst.partition
        src.add("inst.block = partition(state)", "partition")
    if may_exit:
        src.block("for ex in inst.exits:")
        src.add("if ex.test(state):", "exit")
        src.depth += 1
        src.add("inst.exit_found = ex")
        src.add("break")
        src.end()
        src.end()
        src.block("else:")
        src.add("inst.exit_found = None")
        src.end()
    if sensors:
        src.end()
        src.block("except KeyError as error:")
        src.add(f"missing(inst, {tuple(sensors)!r}, error)")
        src.add("raise")
        src.end()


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
