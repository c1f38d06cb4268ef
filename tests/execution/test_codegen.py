"""The compiled path (generated functions) and the interpreted one agree tick by tick on
commands, execution trees, instance states and errors, over hierarchies that use every rule."""

import random
import re
from collections.abc import Callable
from typing import Any

import pytest

from taskhier import (
    NULL,
    Concurrent,
    Engine,
    ExecutionError,
    Exit,
    Hierarchy,
    Invoke,
    Module,
    Primitive,
    Scheme,
    Sequential,
)
from taskhier.domains.fourroom.hierarchy import build_house
from taskhier.execution.codegen import generated_source
from tests.execution.helpers import elapsed_counter

Sensors = dict[str, Any]


def snapshot(engine: Engine) -> list[tuple[Any, ...]]:
    """What a user can see of every instance after a tick."""
    return [
        (
            inst.path,
            inst.state,
            inst.block,
            repr(inst.memory),
            inst.active,
            None if inst.call is None else inst.call.name,
            None if inst.action is None else inst.action.name,
            repr(inst.exit_found),
        )
        for inst in engine.instances
    ]


def outcome(engine: Engine, sensors: Sensors) -> tuple[Any, ...]:
    """The command, record and instance states of one tick, or the error it raised."""
    try:
        command = engine.tick(sensors)
    except Exception as error:
        where = (getattr(error, "path", None), getattr(error, "stage", None))
        return ("error", type(error).__mro__[1:3], str(error), where, snapshot(engine))
    record = engine.record().to_json() if engine.tracing else None
    return (command, record, snapshot(engine), engine.interruptions, engine.done)


def agree(build: Callable[[], Hierarchy], ticks: list[Sensors], **options: Any) -> list[Any]:
    """Tick both paths (traced and not) through `ticks`; every tick must agree. Returns
    the stage (or message) of each tick that raised, so a test can check which it met."""
    errors = []
    for trace in (True, False):
        compiled = Engine(build(), compiled=True, trace=trace, **options)
        interpreted = Engine(build(), compiled=False, trace=trace, **options)
        for number, sensors in enumerate(ticks, 1):
            got = outcome(compiled, dict(sensors))
            want = outcome(interpreted, dict(sensors))
            assert got == want, f"tick {number} with {sensors} (trace={trace})"
            if got[0] == "error":
                if trace:
                    errors.append(got[3][1] or got[2])
                compiled.reset()
                interpreted.reset()
    return errors


def noisy(seed: int, count: int, **choices: list[Any]) -> list[Sensors]:
    """`count` ticks of sensors drawn from `choices`, with `t` the tick number."""
    rng = random.Random(seed)
    return [
        {"t": t, **{key: rng.choice(values) for key, values in choices.items()}}
        for t in range(1, count + 1)
    ]


def zoo() -> Hierarchy:
    """One hierarchy with every kind of action, scheme, exit, argument and hook."""
    notes: list[str] = []
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    c = elapsed_counter("C", "c")
    walk = Module(
        "Walk",
        inputs=("@speed", "t"),
        observe=lambda speed, t: round(speed * t, 3),
        actions=(Primitive("w", lambda s: s, name="w=s"),),
        exits=(Exit(lambda s: s > 40),),
        on_interrupt=lambda inst: notes.append(inst.path),
    )
    motors = Concurrent(Primitive("m1", 1), Primitive("m2", lambda s: s, name="m2=s"), NULL)
    legs = Module("Legs", inputs=("mode",), actions=(motors,))
    any_pair = Concurrent(
        a, b, Primitive("flag", "any"), scheme=Scheme.ANY, exit=((lambda s: s >= 2, None),) * 2
    )
    all_pair = Concurrent(
        a,
        b,
        scheme=Scheme.ALL,
        exit=((lambda s: s >= 1, Primitive("a", "fin")), (lambda s: s >= 3, NULL)),
    )
    cont_pair = Concurrent(
        a, c, scheme=Scheme.CONTINUE, exit=((lambda s: s >= 2, None), (lambda s: s >= 4, None))
    )
    both_socks = Sequential(
        a,
        c,
        choose=lambda s, remaining: remaining[-1] if s % 2 else remaining[0],
        exit=(lambda s: s >= 1, lambda s: s >= 2, Primitive("done", 1)),
    )
    go_walk = Invoke(walk, speed=lambda s: s / 10, instance="Walk")
    go_legs = Invoke(legs, Exit(3, Primitive("m1", "stop")))
    actions = (any_pair, all_pair, cont_pair, both_socks, go_walk, go_legs, NULL)

    def policy(mode: int, call: Invoke) -> Any:
        return actions[mode % len(actions)]

    root = Module(
        "Root",
        inputs=("mode",),
        actions=actions,
        policy=policy,
        exits=(Exit(99),),
    )
    return Hierarchy(root, sensors=["t", "mode"])


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
@pytest.mark.parametrize("seed", range(4))
def test_the_zoo_agrees_under_noisy_sensors(mode: str, seed: int) -> None:
    ticks = noisy(seed, 120, mode=[0, 0, 1, 1, 2, 2, 3, 3, 4, 5, 6, 99])
    agree(zoo, ticks, mode=mode)


def periodic() -> Hierarchy:
    a = elapsed_counter("A", "a")
    b = elapsed_counter("B", "b")
    go_a, go_b = Invoke(a), Invoke(b, Exit(lambda s: s >= 2))
    steer_l, steer_r = Primitive("s", -1, name="l"), Primitive("s", 1, name="r")
    steer = Module(
        "Steer",
        inputs=("side",),
        actions=(steer_l, steer_r),
        policy={0: steer_l, 1: steer_r},
        period=2,
    )
    both = Concurrent(Invoke(steer), go_a, scheme=Scheme.CONTINUE)
    root = Module(
        "Root",
        inputs=("room",),
        actions=(go_a, go_b, both),
        policy=lambda room: (go_a, go_b, both)[room],
        available=lambda room: (go_a, both) if room == 1 else (go_a, go_b, both),
        period=3,
    )
    return Hierarchy(root, sensors=["t", "room", "side"])


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_decision_periods_and_available_actions_agree(mode: str) -> None:
    ticks = noisy(7, 150, room=[0, 1, 2, 2], side=[0, 1])
    errors = agree(periodic, ticks, mode=mode)
    assert errors or mode == "hierarchical"  # polling meets an unavailable choice


def test_the_four_room_house_agrees_in_every_cell() -> None:
    cells = [{"x": x, "y": y} for x in range(10) for y in range(10)]
    random.Random(3).shuffle(cells)
    agree(build_house, cells)


def test_errors_of_every_stage_agree() -> None:
    def fragile(stage: str) -> Callable[[Any], Any]:
        def function(value: Any) -> Any:
            if value == 13:
                raise ZeroDivisionError(stage)
            return value

        return function

    def build() -> Hierarchy:
        leaf = Module(
            "Leaf",
            inputs=("t",),
            observe=fragile("observe"),
            partition=lambda s: fragile("partition")(s - 1),
            exits=(Exit(lambda s: fragile("exit")(s - 2) == 1000),),
            actions=(Primitive("m", lambda s: fragile("value")(s - 3)),),
        )
        go = Invoke(leaf)
        return Hierarchy(
            Module(
                "Root",
                inputs=("t",),
                actions=(go,),
                policy=lambda t: fragile("policy")(t - 4) and go,
            ),
            sensors=["t"],
        )

    ticks = [{"t": t} for t in (1, 13, 14, 15, 16, 17, 2)]
    stages = ["observe", "partition", "exit", "value", "policy"]
    assert agree(build, ticks) == stages
    (missing,) = agree(build, [{"t": 1}, {"u": 2}])
    assert "Root: reads sensor 't'" in missing


def test_a_shared_effector_is_still_caught_with_both_paths_named() -> None:
    def build() -> Hierarchy:
        left = Module("Left", actions=(Primitive("motor", 1),))
        right = Module("Right", actions=(Primitive("motor", 2),))
        root = Module("Root", actions=(Concurrent(left, right, scheme=Scheme.ANY),))
        return Hierarchy(root, allow_shared_effectors=True)

    assert len(agree(build, [{}])) == 1
    with pytest.raises(ExecutionError, match="by Root/Left and by Root/Right"):
        Engine(build()).tick({})


def test_writes_the_hierarchy_proves_disjoint_are_not_checked() -> None:
    left = Module("Left", actions=(Primitive("l", 1),))
    right = Module("Right", actions=(Primitive("r", 2),))
    engine = Engine(Hierarchy(Module("Root", actions=(Concurrent(left, right),))), compiled=True)
    source = generated_source(engine.instance("Root/Left").run)
    assert "command['l'] = " in source and "conflict" not in source


def test_untraced_functions_do_not_trace_and_traced_ones_do() -> None:
    plain = Engine(build_house(), compiled=True)
    traced = Engine(build_house(), trace=True, compiled=True)
    assert "trace" not in generated_source(plain.instance("House/X").run)
    assert "append((inst" in generated_source(traced.instance("House/X").run)
    assert "append((inst" in generated_source(traced.instance("House").run)


def test_a_tick_in_which_an_exit_holds_is_interpreted() -> None:
    engine = Engine(build_house(), compiled=True)
    source = generated_source(engine.instance("House/X").run)
    assert "interpret()" in source and "exiting" not in source, "X only issues primitives"
    assert "inst.exiting = False" in generated_source(engine.instance("House").run)


def test_an_all_scheme_senses_and_tests_each_child_once() -> None:
    source = generated_source(Engine(build_house(), compiled=True).instance("House").run)
    rooms = 4  # one ALL ⊗ a room, inlined
    assert source.count("_k0.sensed != tick") == rooms, "not again before running X"
    assert source.count("_i0_inst.sensed != tick") == 0, "X's run is entered sensed"
    assert source.count("_i0_inst.exit_found") == 0, "with no exit holding"


def test_a_concurrent_action_of_primitives_stays_running_like_a_primitive() -> None:
    motors = Concurrent(Primitive("m1", 1), Primitive("m2", 2))
    engine = Engine(Hierarchy(Module("Legs", actions=(motors,))), trace=True)
    for status in ("started", "running", "running"):
        assert engine.tick({}) == {"m1": 1, "m2": 2}
        assert engine.root.action is motors
        statuses = engine.record().statuses()
        assert statuses == {"Legs": status, "Legs/m1=1": status, "Legs/m2=2": status}


def chains(scheme: Scheme, period: int) -> Hierarchy:
    """Two chains under one ⊗: each runs through levels with arguments, exits and a
    period down to a leg of primitives, so that inlining flattens whole chains."""

    def chain(side: str) -> Module:
        leg = Module(
            f"{side}Leg",
            inputs=("@gait", "t"),
            observe=lambda gait, t: (gait, t % 5),
            actions=(
                Concurrent(
                    Primitive(f"{side}.hip", lambda s: s[0] + s[1], name="hip"),
                    Primitive(f"{side}.knee", 0.5),
                ),
            ),
        )
        walk = Module(
            f"{side}Walk",
            inputs=("@speed", "phase"),
            observe=lambda speed, phase: round(speed * phase, 3),
            actions=(Invoke(leg, gait=lambda s: s / 2),),
        )
        stand = Module(f"{side}Stand", actions=(Primitive(f"{side}.hip", 0, name="still"),))
        go_walk = Invoke(walk, Exit(lambda s: s > 6), speed=lambda s: 1 + s % 3)
        go_stand = Invoke(stand)
        body = Module(
            f"{side}Body",
            inputs=("mode",),
            actions=(go_walk, go_stand),
            policy=lambda mode: go_stand if mode == 3 else go_walk,
            period=period,
        )
        kick = Module(f"{side}Kick", inputs=("@power",), actions=(Invoke(body),))
        return Module(
            f"{side}Role", inputs=("ball",), actions=(Invoke(kick, power=lambda b: b * 2),)
        )

    both = Concurrent(chain("L"), chain("R"), scheme=scheme)
    root = Module(
        "Player",
        inputs=("mode",),
        actions=(both, NULL),
        policy=lambda mode: NULL if mode == 4 else both,
        exits=(Exit(5),),
    )
    return Hierarchy(root, sensors=["t", "mode", "phase", "ball"])


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
@pytest.mark.parametrize("scheme", [Scheme.ALL, Scheme.ANY, Scheme.CONTINUE])
@pytest.mark.parametrize("period", [1, 3])
def test_concurrent_chains_with_arguments_exits_and_periods_agree(
    mode: str, scheme: Scheme, period: int
) -> None:
    ticks = noisy(11, 120, mode=[0, 0, 0, 1, 2, 3, 3, 4, 5], phase=[0, 1, 2, 3, 4], ball=[1, 2])
    agree(lambda: chains(scheme, period), ticks, mode=mode)


def test_a_chain_is_one_generated_function() -> None:
    engine = Engine(chains(Scheme.ALL, 1), compiled=True)
    source = generated_source(engine.instance("Player/LRole").run)
    assert "command['L.hip']" in source, "the leg's motors are written four levels up"
    assert re.search(r"= f\d+\(\)", source) is None, "no child's function is called"


def read_before_started() -> Hierarchy:
    """A child with value and predicate exits that its parent reads as an input, so it is
    sensed (and its exits tested) before it first starts and after it has ended."""
    child = Module(
        "Child",
        inputs=("t",),
        observe=lambda t: t % 7,
        actions=(Primitive("c", lambda s: s, name="c=s"),),
        exits=(Exit(3), Exit(lambda s: s > 5, Primitive("c", -1, name="last"))),
    )
    go = Invoke(child)
    root = Module(
        "Root",
        inputs=(child, "mode"),
        actions=(go, NULL),
        policy=lambda s: NULL if s[1] == 0 else go,
    )
    return Hierarchy(root, sensors=["t", "mode"])


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_exits_tested_without_a_loop_agree_before_and_after_starts(mode: str) -> None:
    agree(read_before_started, noisy(3, 80, mode=[0, 1, 1, 2]), mode=mode)
    source = generated_source(Engine(read_before_started(), compiled=True).root.run)
    assert "for ex in" not in source and "_w0 == i0_state" in source


def test_a_leaf_that_always_runs_its_one_action_has_it_from_its_start() -> None:
    boom = Module("Boom", inputs=("t",), observe=lambda t: 1 / t, actions=(Primitive("b", 1),))
    left = Module("Left", actions=(Primitive("l", 1),))
    root = Module("Root", actions=(Concurrent(boom, left),))
    assert agree(lambda: Hierarchy(root, sensors=["t"]), [{"t": 0}, {"t": 1}]) == ["observe"]
    engine = Engine(Hierarchy(root, sensors=["t"]), compiled=True)
    assert "running" not in generated_source(engine.instance("Root/Left").run)
    with pytest.raises(ExecutionError):
        engine.tick({"t": 0})
    assert engine.instance("Root/Left").action is left.actions[0], "started, not yet run"


def test_a_leaf_that_copies_one_sensor_stores_it_without_a_local() -> None:
    leaf = Module("Leaf", inputs=("t",), actions=(Primitive("a", 1),))
    root = Module("Root", actions=(Invoke(leaf),))
    engine = Engine(Hierarchy(root, sensors=["t"]), compiled=True)
    assert "inst.state = inst.block = sensors['t']" in generated_source(
        engine.instance("Root/Leaf").run
    )
    assert engine.tick({"t": 4}) == {"a": 1} and engine.instance("Root/Leaf").block == 4
    with pytest.raises(ExecutionError, match="reads sensor 't'"):
        engine.tick({})


def test_outcomes_known_when_generating_are_not_tested() -> None:
    leg = Module("Leg", inputs=("t",), actions=(Primitive("knee", lambda s: s),))
    walk = Module("Walk", actions=(Invoke(leg),))
    body = Module("Body", actions=(Invoke(walk),))
    engine = Engine(Hierarchy(body, sensors=["t"]), compiled=True)
    source = generated_source(engine.tick)
    assert "command['knee']" in source and "outcome" not in source and "done" in source
    assert engine.tick({"t": 2}) == {"knee": 2} and engine.instance("Body/Walk/Leg").state == 2


def head_with_a_period() -> Hierarchy:
    track = Concurrent(Primitive("yaw", lambda s: s), Primitive("pitch", 1), name="track")
    sweep = Concurrent(Primitive("yaw", lambda s: -s), Primitive("pitch", 0), name="sweep")
    head = Module(
        "Head",
        inputs=("seen",),
        actions=(track, sweep),
        policy=lambda seen: track if seen > 0 else sweep,
        exits=(Exit(lambda s: s > 8, Primitive("yaw", 9, name="rest")),),
        period=3,
    )
    root = Module("Root", inputs=("seen",), actions=(Invoke(head),), exits=(Exit(99),))
    return Hierarchy(root, sensors=["t", "seen"])


@pytest.mark.parametrize("mode", ["polling", "hierarchical"])
def test_a_period_over_concurrent_primitives_agrees(mode: str) -> None:
    agree(head_with_a_period, noisy(5, 100, seen=[-2, -1, 0, 1, 2, 9, 99]), mode=mode)
