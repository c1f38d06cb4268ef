"""Engine-level behaviour: sensors, termination of the root, clocks, determinism."""

import json
import math
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import pytest

from taskhier import (
    NULL,
    Engine,
    ExecutionError,
    Exit,
    Hierarchy,
    Invoke,
    ManualClock,
    Mode,
    Module,
    Primitive,
    StepClock,
    TraceWriter,
)
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.domains.fourroom.run import run_episode
from tests.execution.test_codegen import noisy, zoo


def test_a_missing_sensor_names_the_reader() -> None:
    root = Module("Root", inputs=("sonar",), actions=(Primitive("a", 1),))
    engine = Engine(Hierarchy(root, sensors=["sonar"]))
    with pytest.raises(ExecutionError, match="Root: reads sensor 'sonar'.*got: \\['lidar'\\]"):
        engine.tick({"lidar": 1})


def test_the_engine_stops_when_the_root_exits() -> None:
    root = Module("Root", inputs=("done",), actions=(Primitive("a", 1),), exits=(Exit(True),))
    engine = Engine(Hierarchy(root, sensors=["done"]))
    assert engine.tick({"done": False}) == {"a": 1}
    assert engine.tick({"done": True}) == {}
    assert engine.done
    with pytest.raises(ExecutionError, match="has exited; call reset"):
        engine.tick({"done": False})
    engine.reset()
    assert engine.tick({"done": False}) == {"a": 1}


def test_step_clock_times_ticks_deterministically() -> None:
    engine = Engine(Hierarchy(Module("Root", actions=(NULL,))), clock=StepClock(0.5), trace=True)
    engine.tick({})
    engine.tick({})
    assert engine.time == 1.0 and engine.record().time == 1.0
    with pytest.raises(ValueError, match="positive"):
        StepClock(0)


def test_manual_clock_is_read_once_per_tick() -> None:
    clock = ManualClock(start=10.0)
    engine = Engine(Hierarchy(Module("Root", actions=(NULL,))), clock=clock)
    engine.tick({})
    clock.advance(0.25)
    engine.tick({})
    assert engine.time == 10.25


def test_the_clock_is_the_engines_clock_of_the_moment() -> None:
    class Doubled(StepClock):
        def tick(self) -> float:
            return 2 * super().tick()

    shared = StepClock(0.5)
    engine = Engine(Hierarchy(Module("Root", actions=(NULL,))), clock=shared)
    other = Engine(Hierarchy(Module("Root", actions=(NULL,))), clock=shared)
    engine.tick({})
    other.tick({})
    engine.tick({})
    assert (engine.time, other.time, shared.count, engine.tick_no) == (1.5, 1.0, 3, 2)
    engine.clock = Doubled(0.25)
    engine.tick({})
    assert engine.time == 0.5
    engine.clock = ManualClock(start=7.0)
    engine.tick({})
    assert engine.time == 7.0


def test_a_record_keeps_the_command_as_it_was_first_asked_for() -> None:
    engine = Engine(Hierarchy(Module("Root", actions=(Primitive("a", 1),))), trace=True)
    command = engine.tick({})
    command["b"] = 2  # as a caller adds to it before recording
    record = engine.record()
    command["c"] = 3
    assert record.command == {"a": 1, "b": 2} and record is engine.record()
    engine.tick({})
    assert engine.record() is not record and record.tick == 1


def test_record_needs_tracing() -> None:
    engine = Engine(Hierarchy(Module("Root", actions=(NULL,))))
    engine.tick({})
    with pytest.raises(ExecutionError, match="trace=True"):
        engine.record()


def trace_of(seed: int, path: Path) -> str:
    with TraceWriter(path) as writer:
        run_episode(
            (9, 0),
            perturb=0.2,
            seed=seed,
            max_steps=80,
            on_tick=lambda record, env: writer.write(record),
        )
    return path.read_text()


def test_same_seed_gives_an_identical_json_lines_trace(tmp_path: Path) -> None:
    first = trace_of(7, tmp_path / "a.jsonl")
    second = trace_of(7, tmp_path / "b.jsonl")
    other = trace_of(8, tmp_path / "c.jsonl")
    assert first == second
    assert first != other
    lines = first.splitlines()
    assert json.loads(lines[0])["nodes"][0]["path"] == "House"


def test_a_key_error_inside_observe_is_not_mistaken_for_a_missing_sensor() -> None:
    table = {1: "one"}
    root = Module("Root", inputs=("n",), observe=lambda n: table[n], actions=(NULL,))
    engine = Engine(Hierarchy(root, sensors=["n"]))
    with pytest.raises(KeyError, match="2"):
        engine.tick({"n": 2})


def test_the_running_action_is_visible_on_the_instance() -> None:
    root = Module("Root", actions=(Primitive("a", 1, name="push"),))
    engine = Engine(Hierarchy(root))
    assert engine.instance("Root").action is None
    engine.tick({})
    action = engine.instance("Root").action
    assert action is not None and action.name == "push"


def test_lazy_sensing_matches_bottom_up_evaluation_once_per_tick() -> None:
    calls: list[str] = []

    def counted(name: str, fn: Any) -> Any:
        def wrapper(*args: Any) -> Any:
            calls.append(name)
            return fn(*args)

        return wrapper

    low = Module(
        "Low",
        inputs=("v",),
        observe=counted("Low", lambda v: v + 1),
        partition=lambda s: s // 10,
        actions=(NULL,),
    )
    mid = Module(
        "Mid", inputs=("Low",), observe=counted("Mid", lambda b: b * 100), actions=(Invoke(low),)
    )
    top = Module(
        "Top",
        inputs=("Mid", "v"),
        observe=counted("Top", lambda m, v: (m, v)),
        actions=(Invoke(mid),),
    )
    engine = Engine(Hierarchy(top, sensors=["v"]))
    for v in (5, 19, 42):
        calls.clear()
        engine.tick({"v": v})
        low_state = v + 1
        mid_state = (low_state // 10) * 100
        assert engine.instance("Top/Mid/Low").state == low_state
        assert engine.instance("Top/Mid").state == mid_state
        assert engine.root.state == (mid_state, v)
        assert sorted(calls) == ["Low", "Mid", "Top"], "each instance sensed once per tick"


def test_a_misspelt_mode_names_the_valid_ones() -> None:
    h = Hierarchy(Module("Root", actions=(NULL,)))
    with pytest.raises(ValueError, match=r"'polling', 'hierarchical'.*'poling' \(did you mean"):
        Engine(h, mode="poling")
    with pytest.raises(TypeError, match="Engine mode must be a Mode"):
        Engine(h, mode=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="max_redecisions must be at least 1"):
        Engine(h, max_redecisions=0)
    assert Engine(h, mode="hierarchical").mode is Mode.HIERARCHICAL


def sonar_robot() -> Hierarchy:
    """Avoid reads `sonar` and, scoped as `left.`, a Wheel reads `left.speed`."""
    wheel = Module("Wheel", inputs=("speed",), actions=(Primitive("motor", lambda s: s),))
    root = Module(
        "Avoid",
        inputs=("sonar",),
        actions=(Invoke(wheel, instance="Left", scope="left"),),
    )
    return Hierarchy(root, sensors=["sonar", "speed", "battery"])


def test_sensor_keys_are_those_the_instances_read_with_their_scopes() -> None:
    assert Engine(sonar_robot()).sensor_keys == {"sonar", "left.speed"}


def test_checking_sensors_names_missing_and_unknown_keys() -> None:
    engine = Engine(sonar_robot(), check_sensors=True)
    assert engine.tick({"sonar": 1.0, "left.speed": 0.5}) == {"left.motor": 0.5}
    # declared but unread sensors are not misspellings
    engine.tick({"sonar": 1.0, "left.speed": 0.5, "battery": 7})
    expected = r"tick 3: .*missing 'left.speed'; unknown 'left.sped' \(did you mean 'left.speed'"
    with pytest.raises(ExecutionError, match=expected):
        engine.tick({"sonar": 1.0, "left.sped": 0.5})
    assert engine.tick_no == 2  # the tick was refused before it ran


def test_without_checking_a_misspelt_extra_key_goes_unnoticed() -> None:
    engine = Engine(sonar_robot())
    assert engine.tick({"sonar": 1.0, "left.speed": 0.5, "sonra": 2}) == {"left.motor": 0.5}


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, np.float32("nan")])
def test_checking_sensors_rejects_nan_and_inf_by_name(bad: Any) -> None:
    engine = Engine(sonar_robot(), check_sensors=True)
    with pytest.raises(ExecutionError, match=r"sensor 'left.speed' is .*read by Avoid/Left"):
        engine.tick({"sonar": 1.0, "left.speed": bad})
    assert Engine(sonar_robot()).tick({"sonar": 1.0, "left.speed": bad})["left.motor"] is bad


def test_a_module_may_accept_nan_and_inf() -> None:
    root = Module("Avoid", inputs=("sonar",), actions=(NULL,), accepts_nonfinite=True)
    engine = Engine(Hierarchy(root, sensors=["sonar"]), check_sensors=True)
    engine.tick({"sonar": math.inf})
    engine.tick({"sonar": 10**400})  # a huge int is finite, not an overflow
    # a second reader that does not accept them still has its sensor checked
    strict = Module("Strict", inputs=("sonar",), actions=(NULL,))
    both = Module("Both", inputs=("sonar",), actions=(Invoke(strict),), accepts_nonfinite=True)
    with pytest.raises(ExecutionError, match="read by Both/Strict;"):
        Engine(Hierarchy(both, sensors=["sonar"]), check_sensors=True).tick({"sonar": math.nan})


def test_checking_sensors_works_for_any_mapping() -> None:
    engine = Engine(sonar_robot(), check_sensors=True)
    assert engine.tick(MappingProxyType({"sonar": 1.0, "left.speed": 0.5})) == {"left.motor": 0.5}
    with pytest.raises(ExecutionError, match="missing 'sonar'"):
        engine.tick(MappingProxyType({"left.speed": 0.5}))


# --------------------------------------------------------------------------- listeners
def test_listeners_run_after_each_tick_in_the_order_attached() -> None:
    engine = Engine(sonar_robot())
    heard: list[tuple[str, int, dict[str, Any]]] = []
    engine.add_listener(lambda e: heard.append(("first", e.tick_no, dict(e.command))))
    engine.add_listener(lambda e: heard.append(("second", e.tick_no, dict(e.command))))
    engine.tick({"sonar": 1.0, "left.speed": 0.5})
    engine.tick({"sonar": 1.0, "left.speed": 0.7})
    assert heard == [
        ("first", 1, {"left.motor": 0.5}),
        ("second", 1, {"left.motor": 0.5}),
        ("first", 2, {"left.motor": 0.7}),
        ("second", 2, {"left.motor": 0.7}),
    ]


def test_a_detached_listener_is_not_called_and_detaching_twice_is_harmless() -> None:
    engine = Engine(sonar_robot(), check_sensors=True)
    heard: list[str] = []

    def note(name: str) -> Any:
        return lambda e: heard.append(name)

    detach_a = engine.add_listener(note("a"))
    detach_b = engine.add_listener(note("b"))
    engine.add_listener(note("a2"))
    sensors = {"sonar": 1.0, "left.speed": 0.5}
    engine.tick(sensors)
    detach_a()
    detach_a()
    engine.tick(sensors)
    assert heard == ["a", "b", "a2", "b", "a2"]
    detach_b()
    engine.add_listener(note("c"))
    engine.tick(sensors)
    assert heard[-2:] == ["a2", "c"]


def test_without_listeners_the_tick_is_the_plain_method_again() -> None:
    engine = Engine(sonar_robot())
    detach = engine.add_listener(lambda e: None)
    assert vars(engine)["tick"] == engine._listened_tick
    detach()
    # no listener: no wrapper in front of the tick (the generated one when compiled)
    assert vars(engine).get("tick") is engine._fast_tick
    assert (engine._fast_tick is None) is (not engine.compiled)
    checked = Engine(sonar_robot(), check_sensors=True)
    checked.add_listener(lambda e: None)()
    with pytest.raises(ExecutionError, match="missing 'sonar'"):
        checked.tick({"left.speed": 0.5})


def test_listeners_check_sensors_too_and_are_not_called_after_a_failed_tick() -> None:
    engine = Engine(sonar_robot(), check_sensors=True)
    heard: list[int] = []
    engine.add_listener(lambda e: heard.append(e.tick_no))
    with pytest.raises(ExecutionError, match="missing 'sonar'"):
        engine.tick({"left.speed": 0.5})
    root = Module("Root", inputs=("n",), observe=lambda n: 1 / n, actions=(NULL,))
    failing = Engine(Hierarchy(root, sensors=["n"]))
    failing.add_listener(lambda e: heard.append(e.tick_no))
    failing.tick({"n": 1})
    with pytest.raises(ZeroDivisionError):
        failing.tick({"n": 0})
    assert heard == [1]


def test_a_listener_does_not_change_the_commands_of_a_run() -> None:
    cells = [{"x": x, "y": y} for x in range(10) for y in range(10)]
    plain = Engine(build_house())
    listened = Engine(build_house(), check_sensors=True)
    seen: list[dict[str, Any]] = []
    listened.add_listener(lambda e: seen.append(dict(e.command)))
    for cell in cells * 2:
        assert listened.tick(cell) == plain.tick(cell)
        assert listened.done == plain.done
        if plain.done:  # the house's goal cell
            plain.reset()
            listened.reset()
    assert len(seen) == 200 and seen[-1] == plain.command


def test_a_failing_listener_is_named_and_the_tick_stands() -> None:
    engine = Engine(sonar_robot(), trace=True)
    later: list[int] = []

    def broken(e: Engine) -> None:
        raise ValueError("monitor gone")

    engine.add_listener(broken)
    engine.add_listener(lambda e: later.append(e.tick_no))
    with pytest.raises(ExecutionError, match=r"tick 1: listener '.*broken' raised ValueError: mon"):
        engine.tick({"sonar": 1.0, "left.speed": 0.5})
    try:
        engine.tick({"sonar": 1.0, "left.speed": 0.25})
    except ExecutionError as error:
        assert isinstance(error.__cause__, ValueError)
    assert engine.command == {"left.motor": 0.25} and engine.record().tick == 2
    assert engine.instance("Avoid/Left").state == 0.25
    assert later == [], "a listener after the failing one is not called"


def test_add_listener_needs_a_callable() -> None:
    with pytest.raises(TypeError, match="add_listener needs a callable, got 3"):
        Engine(sonar_robot()).add_listener(3)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- tracing on and off
def outcome(engine: Engine, sensors: dict[str, Any]) -> Any:
    """A tick's command, or its error's message (the engine then starts over)."""
    try:
        return engine.tick(dict(sensors))
    except ExecutionError as error:
        engine.reset()
        return str(error)


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_tracing_switched_on_mid_run_records_what_tracing_from_the_start_does(mode: str) -> None:
    ticks = noisy(5, 150, mode=[0, 0, 1, 1, 2, 2, 3, 3, 4, 5, 6, 99])
    always = Engine(zoo(), trace=True, mode=mode)
    switched = Engine(zoo(), mode=mode)
    records: list[dict[str, Any]] = []
    switched.add_listener(lambda e: records.append(e.record().to_json()) if e.tracing else None)
    compared = 0
    for number, sensors in enumerate(ticks, 1):
        if number in (40, 100):
            switched.set_tracing(True)
        if number == 80:
            switched.set_tracing(False)
            with pytest.raises(ExecutionError, match="set_tracing"):
                switched.record()
        got = outcome(switched, sensors)
        assert got == outcome(always, sensors), f"tick {number}"
        if records:
            assert records.pop() == always.record().to_json(), f"tick {number}"
            compared += 1
    assert compared > 60, "most ticks with tracing on were compared"


def test_record_right_after_switching_tracing_on_says_no_tick_has_run() -> None:
    engine = Engine(sonar_robot())
    engine.tick({"sonar": 1.0, "left.speed": 0.5})
    engine.set_tracing(True)
    with pytest.raises(ExecutionError, match="no tick has run since tracing was switched on"):
        engine.record()
    engine.tick({"sonar": 1.0, "left.speed": 0.5})
    assert [n.path for n in engine.record().nodes] == ["Avoid", "Avoid/Left"]
