"""The execution engine: one `tick()` senses bottom-up, decides top-down, returns one command."""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Mapping
from enum import Enum
from numbers import Integral, Real
from typing import Any, NoReturn

from taskhier.core.actions import Action, Concurrent, Invoke, Primitive
from taskhier.core.errors import ExecutionError
from taskhier.core.hierarchy import ARGUMENT, Hierarchy
from taskhier.execution.clock import Clock, StepClock
from taskhier.execution.codegen import Facts, Variants, compile_engine
from taskhier.execution.failures import explain
from taskhier.execution.instance import ACTIVE, EXITED, INTERRUPTED, STARTED, Instance
from taskhier.execution.plans import Plan
from taskhier.execution.trace import NodeRecord, TickRecord

RawNode = tuple[Instance, Any, Any, Action | None, str | int]
#: Sensor value types that are never NaN or infinite (checked first, for speed).
_NEVER_NONFINITE = frozenset({int, bool, str, bytes, tuple, list, dict, type(None)})
#: The module name of the records of primitives issued as parts of a ⊗ (e.g. joint motors).
PRIMITIVE = "primitive"


class Mode(Enum):
    """How the hierarchy is executed (paper §II-F)."""

    POLLING = "polling"
    HIERARCHICAL = "hierarchical"


class Engine:
    """Runs a `Hierarchy`: build once, then call `tick(sensors)` once per primitive time step.

    `mode` is polling (every active level re-decides every tick) or hierarchical (a running
    child keeps control until its exit). With `trace=True` each tick's execution tree is kept
    for `record()`. The clock is read once per tick; the default StepClock is deterministic.
    With `compiled=True` (the default) every instance runs a function generated for it when
    the engine is built; `compiled=False` interprets the same rules step by step, for
    debugging (the same commands, traces, states and errors, only slower). A monitor can
    `add_listener` to be called after every tick and `set_tracing` while the engine runs.
    """

    #: What `compiled=None` means; tests switch it to run every rule on both paths.
    compiled_by_default = True
    #: The class of the records `record()` gives (set below; generated ticks make them).
    _record_type: type[TickRecord]

    def __init__(
        self,
        hierarchy: Hierarchy,
        *,
        mode: Mode | str = Mode.POLLING,
        clock: Clock | None = None,
        trace: bool = False,
        max_redecisions: int = 16,
        check_sensors: bool = False,
        compiled: bool | None = None,
    ) -> None:
        self.hierarchy = hierarchy
        self.mode = _mode(mode)
        if isinstance(max_redecisions, bool) or not isinstance(max_redecisions, int):
            raise TypeError(f"Engine max_redecisions must be an int, got {max_redecisions!r}")
        if max_redecisions < 1:
            raise ValueError(f"Engine max_redecisions must be at least 1, got {max_redecisions}")
        self.polling = self.mode is Mode.POLLING
        self.clock: Clock = clock if clock is not None else StepClock()
        self.tracing = trace
        self.max_redecisions = max_redecisions
        self.sensors: Mapping[str, Any] = {}
        self.command: dict[str, Any] = {}
        self.raw: list[RawNode | None] | None = None
        self._record: TickRecord | None = None
        """The record of the last traced tick, made as the tick starts; `record()` copies
        the command into it."""
        self.interrupt_listeners: list[Callable[[Instance], None]] = []
        self.perception: dict[tuple[str, str], Instance] = {}
        """The perception instances by (scope prefix, module name): one per scope."""
        self.root = Instance(self, hierarchy, hierarchy.root, hierarchy.root.name, None)
        self._root_call = Invoke(hierarchy.root)
        self._by_path = {inst.path: inst for inst in self.root.walk()}
        self.tick_no = 0
        self.time = 0.0
        self.interruptions = 0
        self.done = False
        keys, strict = _sensor_readers(self.root)
        self.sensor_keys: frozenset[str] = keys
        """Every sensor key some instance reads, with scopes applied (``P2.ball_distance``)."""
        self._known = keys | hierarchy.sensors
        self._finite = strict
        self.check_sensors = bool(check_sensors)
        self._listeners: tuple[tuple[object, Callable[[Engine], None]], ...] = ()
        self._fast_tick: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
        """`tick` generated for this engine (compiled only): the same steps as the method."""
        self.compiled = Engine.compiled_by_default if compiled is None else bool(compiled)
        facts = Facts(self.root)
        for inst in self.root.walk():
            inst.steady = facts.steady(inst, self.polling)
        self._variants: Variants | None = compile_engine(self, facts) if self.compiled else None
        self._bind_tick()

    # ----------------------------------------------------------------- running
    def tick(self, sensors: Mapping[str, Any]) -> dict[str, Any]:
        """Run one primitive time step and return the joint command, keyed by effector."""
        if self.done:
            self._halted()
        self.tick_no += 1
        self.time = self.clock.tick()
        self.sensors = sensors
        command: dict[str, Any] = {}
        self.command = command
        if self.tracing:
            self.raw = []
            self._record = record = _new_record(_Recorded)  # no __init__ frame
            record._tick = self.tick_no
            record._time = self.time
            record._nodes = self.raw
            record._command = None
        root = self.root
        try:
            if not root.active:
                root.start(self._root_call)
            if root.run():  # not RUNNING: the root has finished
                self.done = True
        except Exception as error:
            failure = explain(error, self.tick_no)
            if failure is None:
                raise
            raise failure from error
        return command

    def _halted(self) -> NoReturn:
        """Raise the error for a tick after the root has exited."""
        raise ExecutionError(
            f"the root module {self.root.path!r} has exited; call reset() to run again"
        )

    def _plain_tick(self, sensors: Mapping[str, Any]) -> dict[str, Any]:
        fast = self._fast_tick
        return Engine.tick(self, sensors) if fast is None else fast(sensors)

    def _checked_tick(self, sensors: Mapping[str, Any]) -> dict[str, Any]:
        self.validate_sensors(sensors)
        return self._plain_tick(sensors)

    def _listened_tick(self, sensors: Mapping[str, Any]) -> dict[str, Any]:
        if self.check_sensors:
            self.validate_sensors(sensors)
        command = self._plain_tick(sensors)
        for _, listener in self._listeners:
            try:
                listener(self)
            except Exception as error:
                raise ExecutionError(
                    f"tick {self.tick_no}: listener {_named(listener)} raised "
                    f"{type(error).__name__}: {error} (the tick's command stands: "
                    "engine.command)"
                ) from error
        return command

    def _bind_tick(self) -> None:
        """Put the variant of `tick` this engine needs in front of the method (an instance
        attribute): checking sensors and notifying listeners cost nothing when off, and a
        compiled engine ticks with the function generated for it."""
        if self._listeners:
            self.tick = self._listened_tick  # type: ignore[method-assign]
        elif self.check_sensors:
            self.tick = self._checked_tick  # type: ignore[method-assign]
        elif self._fast_tick is not None:
            self.tick = self._fast_tick  # type: ignore[method-assign, assignment]
        elif "tick" in self.__dict__:
            del self.tick

    def add_listener(self, listener: Callable[[Engine], None]) -> Callable[[], None]:
        """Call `listener(engine)` after every tick from now on, once the tick's command is
        final (not after a tick that raised); listeners run in the order they were added.

        A listener that raises makes `tick()` raise an ExecutionError naming it (the tick
        itself is complete: its command is `engine.command`, its tree `record()`). Returns a
        function that detaches the listener (calling it again does nothing)."""
        if not callable(listener):
            raise TypeError(f"Engine.add_listener needs a callable, got {listener!r}")
        token = object()  # the same function attached twice is two attachments
        self._listeners = (*self._listeners, (token, listener))
        self._bind_tick()

        def detach() -> None:
            kept = tuple(entry for entry in self._listeners if entry[0] is not token)
            if len(kept) < len(self._listeners):
                self._listeners = kept
                self._bind_tick()

        return detach

    def set_tracing(self, on: bool) -> None:
        """Switch tracing on or off between ticks: with it on, `record()` gives the tree of
        every tick from the next one on (a compiled engine swaps in its traced functions)."""
        on = bool(on)
        if on == self.tracing:
            return
        if self._variants is not None:
            self._variants.use(on)
        self.raw = self._record = None
        self.tracing = on

    def validate_sensors(self, sensors: Mapping[str, Any]) -> None:
        """Raise ExecutionError unless `sensors` has every key in `sensor_keys`, no key the
        hierarchy neither reads nor declares, and only finite numbers where they are read by a
        module that does not accept NaN or inf (`Module(accepts_nonfinite=True)`)."""
        keys = sensors.keys()
        if not (keys >= self.sensor_keys and keys <= self._known):
            self._mismatch(sensors)
        for key, paths in self._finite.items():
            value = sensors[key]
            if _nonfinite(value):
                raise ExecutionError(
                    f"tick {self.tick_no + 1}: sensor {key!r} is {value!r}, read by "
                    f"{', '.join(paths)}; give the reading module accepts_nonfinite=True to "
                    "let NaN and inf in"
                )

    def _mismatch(self, sensors: Mapping[str, Any]) -> None:
        missing = sorted(key for key in self.sensor_keys if key not in sensors)
        unknown = sorted(str(key) for key in sensors if key not in self._known)
        parts = []
        if missing:
            parts.append("missing " + ", ".join(map(repr, missing)))
        if unknown:
            parts.append("unknown " + ", ".join(_with_guess(k, missing) for k in unknown))
        raise ExecutionError(
            f"tick {self.tick_no + 1}: the sensors do not match those the hierarchy reads: "
            + "; ".join(parts)
        )

    def reset(self) -> None:
        """Start over: every instance forgets its runtime state; the clock restarts."""
        self.root.reset()
        self.clock.reset()
        self.tick_no = 0
        self.time = 0.0
        self.interruptions = 0
        self.done = False
        self.raw = self._record = None
        self.command = {}

    def conflict(self, effector: str, second: Plan) -> None:
        """Raise the error for two active leaves commanding one effector in one tick.

        Found by search, not bookkeeping, so that the hot path stores no owners.
        """
        first = "an earlier leaf"
        for inst in self._by_path.values():
            plan = inst.running
            if (
                inst is not second.owner
                and inst.sensed == self.tick_no
                and plan is not None
                and plan.commands(effector)
            ):
                first = inst.path
                break
        raise ExecutionError(
            f"effector {effector!r} commanded twice in tick {self.tick_no}: by {first} "
            f"and by {second.owner.path}"
        )

    def on_interrupt(self, listener: Callable[[Instance], None]) -> None:
        """Call `listener(instance)` for every instance interrupted from now on."""
        self.interrupt_listeners.append(listener)

    # ----------------------------------------------------------------- inspection
    def instance(self, path: str) -> Instance:
        """The instance at a path such as ``"House/X"``."""
        try:
            return self._by_path[path]
        except KeyError:
            raise KeyError(
                f"no instance at {path!r}; known paths: {', '.join(sorted(self._by_path))}"
            ) from None

    @property
    def instances(self) -> list[Instance]:
        """All instances, depth first from the root."""
        return list(self._by_path.values())

    def record(self) -> TickRecord:
        """The execution tree of the last tick (requires `trace=True`), with the command as
        it is when first asked for (the same record until the next tick)."""
        record = self._record
        if record is None:
            if self.tracing:
                raise ExecutionError("no tick has run since tracing was switched on")
            raise ExecutionError(
                "tracing is off: build the Engine with trace=True or call set_tracing(True)"
            )
        if record._command is None:
            record._command = self.command.copy()
        return record


def _named(listener: Callable[[Engine], None]) -> str:
    name = getattr(listener, "__qualname__", None)
    return repr(listener) if name is None else repr(name)


def _nodes(raw: list[RawNode | None], command: dict[str, Any], tick: int) -> tuple[NodeRecord, ...]:
    """The NodeRecords of tick `tick`'s raw execution tree: one per instance, and one per
    primitive part of a running ⊗ (with the value it wrote)."""
    nodes: list[NodeRecord] = []
    for inst, state, block, action, given in (n for n in raw if n is not None):
        # a generated run records the tick its instance started in place of its status
        status = given if isinstance(given, str) else STARTED if given == tick else ACTIVE
        nodes.append(
            NodeRecord(
                path=inst.path,
                module=inst.module.name,
                state=state,
                block=block,
                action=None if action is None else action.name,
                status=status,
            )
        )
        if isinstance(action, Concurrent) and status not in (EXITED, INTERRUPTED):
            for part in action.parts:
                if isinstance(part, Primitive):
                    effector = inst.prefix + part.effector
                    nodes.append(
                        NodeRecord(
                            path=f"{inst.path}/{part.name}",
                            module=PRIMITIVE,
                            state=command.get(effector),
                            block=None,
                            action=effector,
                            status=status,
                        )
                    )
    return tuple(nodes)


class _Recorded(TickRecord):
    """A tick's record as `record()` makes it: the raw tree kept, its NodeRecords made when
    `nodes` is first read (most ticks of a traced run are never looked at)."""

    __slots__ = ()
    _convert = staticmethod(_nodes)


_new_record = object.__new__
Engine._record_type = _Recorded


def _mode(mode: Mode | str) -> Mode:
    if isinstance(mode, Mode):
        return mode
    valid = ", ".join(repr(m.value) for m in Mode)
    if isinstance(mode, str):
        try:
            return Mode(mode)
        except ValueError:
            guess = difflib.get_close_matches(mode, [m.value for m in Mode], n=1)
            hint = f" (did you mean {guess[0]!r}?)" if guess else ""
            raise ValueError(f"Engine mode must be one of {valid}, got {mode!r}{hint}") from None
    raise TypeError(f"Engine mode must be a Mode or one of {valid}, got {mode!r}")


def _sensor_readers(root: Instance) -> tuple[frozenset[str], dict[str, list[str]]]:
    """The sensor keys read below `root`, and for each key the paths of the readers that do
    not accept NaN or inf."""
    keys: set[str] = set()
    strict: dict[str, list[str]] = {}
    for inst in root.walk():
        for source in inst.sources:
            if isinstance(source, str) and not source.startswith(ARGUMENT):
                key = inst.prefix + source
                keys.add(key)
                if not inst.module.accepts_nonfinite:
                    strict.setdefault(key, []).append(inst.path)
    return frozenset(keys), strict


def _nonfinite(value: Any) -> bool:
    """Whether a sensor value is a NaN or infinite real number (floats first, for speed)."""
    kind = type(value)
    if kind is float:
        return not math.isfinite(value)
    if kind in _NEVER_NONFINITE or not isinstance(value, Real) or isinstance(value, Integral):
        return False
    return not math.isfinite(value)


def _with_guess(key: str, missing: list[str]) -> str:
    guess = difflib.get_close_matches(key, missing, n=1)
    return f"{key!r} (did you mean {guess[0]!r}?)" if guess else repr(key)
