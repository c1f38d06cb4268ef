"""Code generation for the hot path: a sensing function specialised to each instance.

The generated function reads sensors and child blocks straight into local variables, calls
the observation and partition functions once, and finds the exit that holds; it is built
once per instance, so the per-tick cost has no loops over inputs and no lists. `Source` and
the bytecode cache here serve every generated function (`codegen` inlines the same sensing
lines into each instance's `run()`).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from taskhier.core.errors import ExecutionError
from taskhier.core.hierarchy import ARGUMENT

if TYPE_CHECKING:
    from taskhier.core.actions import Invoke
    from taskhier.core.exits import Exit
    from taskhier.execution.instance import Instance

#: How the file name of every generated function starts (`failures` looks for it).
GENERATED = "<taskhier "
#: The global of a generated function mapping its line numbers to the user's stage there.
STAGES = "__stages__"
#: The global holding a generated function's factory text: `generated_source(function)`.
SOURCE = "__source__"


#: Where a generated line calls user code: the local (or closure) name of the instance it
#: runs for, and the stage (`failures.locate` reads both from the failing frame).
Stage = tuple[str, str]
#: The names every generated function may read at its top, once: the values are the same
#: for every instance within one tick, so inlined code shares them with its host.
PROLOGUE = {
    "tick": "engine.tick_no",
    "sensors": "engine.sensors",
    "command": "engine.command",
    "append": "engine.raw.append",
}
#: Names shared by inlined code and its host (the prologue's, and the engine).
SHARED = frozenset({*PROLOGUE, "engine"})


class Source:
    """Lines of one generated function, with the stage of the user's code on each line.

    The function is built as a closure: every name in its environment becomes a free
    variable of a function made by a factory compiled once per distinct text, so the
    engines of 600 robots share one code object without sharing (and so thrashing) the
    interpreter's caches for global names. A `Source` can also be inlined into another
    (`inline`): its names are prefixed, its prologue merged into the host's, and its one
    ``return result`` becomes the host's variable.
    """

    def __init__(self, header: str) -> None:
        self.header = header
        self.lines: list[tuple[int, str, Stage | None]] = []
        self.depth = 1
        self.locals: frozenset[str] = frozenset()
        self.inlined = 0
        self.needs: set[str] = set()

    def need(self, *names: str) -> None:
        """Read these `PROLOGUE` names at the top of the function."""
        self.needs.update(names)

    def add(self, text: str, stage: str | None = None) -> None:
        self.lines.append((self.depth, text, None if stage is None else ("inst", stage)))

    def block(self, text: str) -> None:
        """A line that opens an indented block (``if …:``); `end()` closes it."""
        self.add(text)
        self.depth += 1

    def end(self) -> None:
        self.depth -= 1

    def _prologue(self) -> list[str]:
        return [f"{name} = {value}" for name, value in PROLOGUE.items() if name in self.needs]

    def build(self, name: str, filename: str, env: dict[str, Any]) -> Callable[[], Any]:
        names = sorted(env)
        head = [f"def _make_({', '.join(names)}):", "    " + self.header]
        head.extend("        " + t for t in self._prologue())
        body = ["    " * (d + 1) + t for d, t, _ in self.lines]
        stages = {n + len(head) + 1: st for n, st in enumerate(s for _, _, s in self.lines) if st}
        text = "\n".join([*head, *body, f"    return {name}"]) + "\n"
        make = _factory(text, filename, tuple(sorted(stages.items())))
        function: Callable[[], Any] = make(*(env[n] for n in names))
        self.locals = frozenset(function.__code__.co_varnames)
        return function

    def constant(self) -> int | None:
        """The function's result when it is always one number: its only assignment to
        ``result`` is the top-level line before the final ``return result``."""
        lines = self.lines
        if len(lines) < 2 or lines[-1][:2] != (1, "return result"):
            return None
        depth, text, _ = lines[-2]
        found = _CONSTANT.fullmatch(text)
        if depth != 1 or found is None:
            return None
        if sum(1 for _, t, _ in lines if _ASSIGNS.search(t)) != 1:
            return None
        return int(found.group(1))

    def inline(
        self,
        host: Source,
        env: dict[str, Any],
        mine: dict[str, Any],
        out: str,
        *,
        constant: bool = False,
    ) -> None:
        """Add this function's body to `host` at its current depth, with its environment
        `mine` merged into the host's `env` under fresh names, and its result in `out`
        (with `constant`, the result is `constant()` and the line setting it is left out).

        The body's only ``return`` must be a last ``return result`` (the generators here
        write them so), or it has none; names in `SHARED` are shared with the host."""
        prefix = f"i{host.inlined}_"
        host.inlined += 1
        host.needs |= self.needs
        names = mine.keys() | self.locals
        renames = {k: prefix + k for k in names if k not in SHARED}
        renames["result"] = out
        for key, value in mine.items():
            if key in SHARED and key in env:
                assert env[key] is value, f"inlined {key} differs"
            else:
                env[renames.get(key, key)] = value
        table = tuple(sorted(renames.items()))
        lines = tuple(self.lines)
        if constant:
            assert self.constant() is not None
            lines = lines[:-2] + lines[-1:]
        host.lines.extend(_inlined(lines, table, host.depth))


@functools.lru_cache(maxsize=4096)
def _inlined(
    lines: tuple[tuple[int, str, Stage | None], ...],
    renames: tuple[tuple[str, str], ...],
    depth: int,
) -> tuple[tuple[int, str, Stage | None], ...]:
    """The lines of a body inlined at `depth`, its final ``return result`` dropped (cached:
    the engines of 600 robots inline the same bodies)."""
    table = dict(renames)
    body = list(lines)
    if body and body[-1][:2] == (1, "return result"):
        body.pop()
    base = depth - 1
    found = []
    for indent, text, stage in body:
        assert not text.startswith("return") and ": return" not in text
        found.append((indent + base, _renamed(text, table), _moved(stage, table)))
    return tuple(found)


def _moved(stage: Stage | None, renames: dict[str, str]) -> Stage | None:
    return None if stage is None else (renames.get(stage[0], stage[0]), stage[1])


#: A line giving a generated function a constant result, and any line that sets it.
_CONSTANT = re.compile(r"result = (\d+)")
_ASSIGNS = re.compile(r"\bresult = ")
#: A string literal (as `repr` writes them), or a name that is not an attribute.
_TOKEN = re.compile(r"""('(?:[^'\\]|\\.)*'|"(?:[^"\\]|\\.)*")|(?<![\w.])([A-Za-z_]\w*)""")


def _renamed(text: str, renames: dict[str, str]) -> str:
    """`text` (one generated line) with every name in `renames` replaced, leaving string
    literals and attribute names (after a dot) alone."""

    def swap(match: re.Match[str]) -> str:
        name = match.group(2)
        if name is None:
            return match.group(0)
        return renames.get(name, name)

    return _TOKEN.sub(swap, text)


@functools.lru_cache(maxsize=8192)
def _factory(
    text: str, filename: str, stages: tuple[tuple[int, Stage], ...]
) -> Callable[..., Callable[[], Any]]:
    """The factory of a generated function, compiled once per distinct source text and
    shared by every instance that generates it (one robot's hierarchy in 600 engines)."""
    scope: dict[str, Any] = {STAGES: dict(stages), SOURCE: text}
    exec(compile(text, filename, "exec"), scope)
    make: Callable[..., Callable[[], Any]] = scope["_make_"]
    return make


def compile_sense(inst: Instance) -> Callable[[], None]:
    """Build `inst.sense()`: state, block and exit of this tick, memoised by the caller."""
    env: dict[str, Any] = {"inst": inst, "engine": inst.engine}
    src = Source("def sense():")
    sense_lines(src, env, inst, may_exit=True)
    return src.build("sense", f"{GENERATED}sense {inst.path}>", env)


def sense_lines(
    src: Source,
    env: dict[str, Any],
    inst: Instance,
    *,
    may_exit: bool,
    call: Invoke | None = None,
    sense: Callable[[Source, dict[str, Any], Instance], None] | None = None,
    goals: bool = True,
    keep_state: bool = True,
) -> None:
    """The lines that sense `inst` in tick ``tick``: read its inputs into locals, call observe
    and partition once, store state and block, and find the exit that holds (only when
    `may_exit`: otherwise none can). `call`, when it is the only invocation that can start
    the instance, lets its arguments be read without `read_argument`; `sense(src, env,
    source)`, when given, writes the sensing of an input instance in place of its call;
    without `goals` (no invocation of the instance has a goal) its exits are the module's
    once it has started, and are tested one by one without a loop; without `keep_state`
    the caller does not read the local ``state``."""
    sensors = [
        inst.prefix + s for s in inst.sources if isinstance(s, str) and not s.startswith(ARGUMENT)
    ]
    src.need("tick")
    if sensors:
        env["missing"] = missing_sensor
        src.block("try:")
    src.add("inst.sensed = tick")
    if sensors:
        src.need("sensors")
    copy = inst.observe is None and inst.partition is None and len(inst.sources) == len(sensors)
    if copy and len(sensors) == 1 and not keep_state and not may_exit:
        src.add(f"inst.state = inst.block = sensors[{sensors[0]!r}]", "sensors")
        src.end()
        src.block("except KeyError as error:")
        src.add(f"missing(inst, {tuple(sensors)!r}, error)")
        src.add("raise")
        src.end()
        return
    values = []
    plain = [isinstance(s, str) and not s.startswith(ARGUMENT) for s in inst.sources]
    # sensors read after every other input are read in the line that uses them (reading
    # a sensor does nothing else, so no other input's error can come first)
    direct = len(plain) - next((i for i, p in enumerate(reversed(plain)) if not p), len(plain))
    for index, source in enumerate(inst.sources):
        name = f"v{index}"
        values.append(name)
        if index >= direct and (inst.observe is not None or len(inst.sources) > 1):
            values[-1] = f"sensors[{inst.prefix + str(source)!r}]"
        elif isinstance(source, str) and source.startswith(ARGUMENT):
            env["argument"] = read_argument
            _argument_lines(src, env, inst, name, source[1:], call)
        elif isinstance(source, str) and len(inst.sources) == 1 and inst.observe is None:
            src.add(f"state = sensors[{inst.prefix + source!r}]", "sensors")
            values[-1] = "state"
        elif isinstance(source, str):
            src.add(f"{name} = sensors[{inst.prefix + source!r}]", "sensors")
        else:
            env[f"src{index}"] = source
            if sense is None:
                src.add(f"if src{index}.sensed != tick: src{index}.sense()")
            else:
                src.block(f"if src{index}.sensed != tick:")
                sense(src, env, source)
                src.end()
            src.add(f"{name} = src{index}.block")
    if inst.observe is None and not values and inst.partition is None:
        src.add("state = None")  # as are inst.state and inst.block, always
    else:
        _state_lines(src, env, inst, values)
    if may_exit and not goals:
        _exit_lines(src, env, inst.module.exits)
    elif may_exit:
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


def _state_lines(src: Source, env: dict[str, Any], inst: Instance, values: list[str]) -> None:
    """State from the inputs' values (through `observe`), and the block from the state."""
    if inst.observe is None:
        if not values:
            src.add("state = None")
        elif values == ["state"]:
            pass
        elif len(values) == 1:
            src.add(f"state = {values[0]}")
        else:
            _call_lines(src, "state = (", values, ",)", None)
    else:
        env["observe"] = inst.observe
        _call_lines(
            src, "state = observe(", ["inst.memory", *values] if inst.uses_memory else values, ")"
        )
    if inst.partition is None:
        src.add("inst.state = inst.block = state")
    else:
        src.add("inst.state = state")
        env["partition"] = inst.partition
        src.add("inst.block = partition(state)", "partition")


def _exit_lines(src: Source, env: dict[str, Any], exits: tuple[Exit, ...]) -> None:
    """The test of fixed exits, as the loop over ``inst.exits`` makes it (which is empty
    until the instance first starts): a value's exit compares ``when == state``, as its
    `test` does, and a predicate's is called."""
    src.block("if inst.exits:")
    for index, ex in enumerate(exits):
        word = "elif" if index else "if"
        if callable(ex.when):
            env[f"x{index}"] = ex.test
            src.block(f"{word} x{index}(state):")
        else:
            env[f"w{index}"] = ex.when
            src.block(f"{word} w{index} == state:")
        src.lines[-1] = (*src.lines[-1][:2], ("inst", "exit"))
        env[f"e{index}"] = ex
        src.add(f"inst.exit_found = e{index}")
        src.end()
    src.add("else: inst.exit_found = None")
    src.end()
    src.add("else: inst.exit_found = None")


def _call_lines(
    src: Source, head: str, values: list[str], tail: str, stage: str | None = "observe"
) -> None:
    """``head`` the values ``tail``, one value a line when a value reads a sensor: a line
    number then tells a sensor mapping's failure from the call's (`failures.locate`)."""
    if not any(v.startswith("sensors[") for v in values):
        src.add(f"{head}{', '.join(values)}{tail}", stage)
        return
    src.add(head, stage)
    src.depth += 1
    for index, value in enumerate(values):
        end = tail if index == len(values) - 1 else ","
        src.add(value + end, "sensors" if value.startswith("sensors[") else None)
    src.depth -= 1


def _argument_lines(
    src: Source, env: dict[str, Any], inst: Instance, name: str, param: str, call: Invoke | None
) -> None:
    """``name = `` the argument `param` of the instance's invocation: straight from `call`
    while it is the invocation running (the same as `read_argument`, without the call)."""
    generic = f"argument(inst, {param!r})"
    if call is None or param not in call.params or inst.parent is None:
        src.add(f"{name} = {generic}", "argument")
        return
    value = call.params[param]
    env["call"] = call
    env[f"a_{name}"] = value
    if not callable(value):
        src.add(f"{name} = a_{name} if inst.call is call else {generic}", "argument")
        return
    env["parent"] = inst.parent
    src.block("if inst.call is call:")
    src.add("if parent.sensed != tick: parent.sense()")
    src.add(f"{name} = a_{name}(parent.state)", "argument")
    src.end()
    src.block("else:")
    src.add(f"{name} = {generic}", "argument")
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
