"""Errors raised by taskhier, each naming the module or instance path at fault."""

from __future__ import annotations

from pathlib import Path
from typing import Any

#: The parts of a module (and of an engine) whose failures a `ModuleError` reports.
STAGES = (
    "sensors",
    "observe",
    "partition",
    "exit",
    "policy",
    "available",
    "choose",
    "value",
    "argument",
    "on_start",
    "on_interrupt",
    "listener",
    "memory",
)


class HierarchyError(ValueError):
    """A hierarchy definition is inconsistent; raised when the hierarchy is built."""


class RecordError(ValueError):
    """A record file (a match, an episode) that cannot be read: names the file, the line and
    the field, so that a fault in a long log is found at once."""

    def __init__(self, path: Path, line: int, field: str, problem: str) -> None:
        super().__init__(f"{path}:{line}: {field}: {problem}")
        self.path = path
        self.line = line
        self.field = field


class ExecutionError(RuntimeError):
    """Something went wrong while ticking an engine; the message names the instance path."""


class ModuleError(ExecutionError):
    """A user's function raised while an engine ran it (its `observe`, `policy`, an exit, ...).

    `path`, `module`, `tick` and `stage` (one of `STAGES`) say where; the original exception
    is `__cause__`. The error is also an instance of the original's class when that class can
    be mixed in, so ``except ZeroDivisionError`` still catches it.
    """

    path: str
    module: str
    tick: int
    stage: str

    def __init__(self, message: str, *, path: str, module: str, tick: int, stage: str) -> None:
        BaseException.__init__(self, message)
        self.path = path
        self.module = module
        self.tick = tick
        self.stage = stage

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""

    def __reduce__(self) -> tuple[Any, ...]:
        original = next((k for k in type(self).__mro__[1:] if k not in _OWN), None)
        fields = (self.path, self.module, self.tick, self.stage)
        return (_restore, (original, str(self), *fields))


_OWN = frozenset(ModuleError.__mro__)


def module_error(
    cause: BaseException, *, path: str, module: str, tick: int, stage: str
) -> ModuleError:
    """The `ModuleError` reporting `cause`, of a class that also derives from the cause's."""
    message = f"{path}: {type(cause).__name__} in {stage} of module {module!r} at tick {tick}"
    detail = str(cause)
    if detail:
        message += f": {detail}"
    error = _build(type(cause), message, path=path, module=module, tick=tick, stage=stage)
    error.__cause__ = cause
    return error


def _build(kind: type[BaseException] | None, message: str, **fields: Any) -> ModuleError:
    if kind is not None and kind not in _OWN and not issubclass(kind, ModuleError):
        try:
            return _mixed(kind)(message, **fields)
        except Exception:  # a class that cannot be mixed in: the plain ModuleError
            pass
    return ModuleError(message, **fields)


_MIXED: dict[type[BaseException], type[ModuleError]] = {}


def _mixed(kind: type[BaseException]) -> type[ModuleError]:
    """ModuleError with `kind` as a second base (one class per original class)."""
    mixed = _MIXED.get(kind)
    if mixed is None:
        mixed = type("ModuleError", (ModuleError, kind), {})
        mixed.__module__ = ModuleError.__module__
        mixed.__doc__ = f"A ModuleError whose original exception is a {kind.__qualname__}."
        _MIXED[kind] = mixed
    return mixed


def _restore(
    kind: type[BaseException] | None, message: str, path: str, module: str, tick: int, stage: str
) -> ModuleError:
    """Unpickle a ModuleError (the mixed classes are made at run time, not importable)."""
    return _build(kind, message, path=path, module=module, tick=tick, stage=stage)
