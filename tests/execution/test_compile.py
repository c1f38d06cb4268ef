"""Generated sensing functions give the same states as the definitions say; generated code
is shared between engines and can be inlined into its caller."""

from typing import Any

from taskhier import NULL, Engine, Hierarchy, Invoke, Module, Primitive
from taskhier.execution.compile import Source


def test_generated_sensing_matches_every_input_form() -> None:
    child = Module("Child", inputs=("a",), partition=lambda a: a % 2, actions=(NULL,))
    perception = Module("Doubler", inputs=("a",), observe=lambda a: 2 * a)
    pair = Module("Pair", inputs=("Child", "b", perception), actions=(Invoke(child),))
    summed = Module("Summed", inputs=("a", "b"), observe=lambda a, b: a + b, actions=(NULL,))
    counter = Module(
        "Counter",
        inputs=("a",),
        observe=lambda memory, a: memory.append(a) or len(memory),
        memory=list,
        actions=(NULL,),
    )
    blind = Module("Blind", actions=(NULL,))
    for module, expected in [
        (pair, (1, 20, 6)),
        (summed, 23),
        (counter, 1),
        (blind, None),
    ]:
        engine = Engine(Hierarchy(module, sensors=["a", "b"]))
        engine.tick({"a": 3, "b": 20})
        assert engine.root.state == expected, module.name
    engine = Engine(Hierarchy(counter, sensors=["a"]))
    for _ in range(3):
        engine.tick({"a": 0})
    assert engine.root.state == 3 and engine.root.memory == [0, 0, 0]


def test_inlining_renames_names_but_not_strings_or_attributes() -> None:
    src = Source("def run():")
    src.need("tick", "command")
    src.add("state = sensors['state']", "sensors")
    src.add("inst.state = state")
    src.add('command["it\'s state"] = value(state)', "value")
    src.add("result = 0")
    src.add("return result")
    src.build("run", "<taskhier run Child>", {"inst": None, "value": abs})
    host = Source("def run():")
    env: dict[str, Any] = {}
    src.inline(host, env, {"inst": None, "value": abs}, "outcome")
    assert [text for _, text, _ in host.lines] == [
        "i0_state = sensors['state']",
        "i0_inst.state = i0_state",
        'command["it\'s state"] = i0_value(i0_state)',
        "outcome = 0",
    ]
    assert [stage for _, _, stage in host.lines][::2] == [
        ("i0_inst", "sensors"),
        ("i0_inst", "value"),
    ]
    assert host.needs == {"tick", "command"} and set(env) == {"i0_inst", "i0_value"}


def test_a_factory_is_shared_by_engines_of_one_hierarchy() -> None:
    def build() -> Engine:
        leaf = Module("Leaf", inputs=("a",), actions=(Primitive("m", lambda s: s),))
        return Engine(Hierarchy(Module("Root", actions=(Invoke(leaf),)), sensors=["a"]))

    first, second = build(), build()
    assert first.root.run.__code__ is second.root.run.__code__
    assert first.root.run.__globals__ is second.root.run.__globals__, "one scope per text"
    assert first.tick({"a": 2}) == {"m": 2} and second.tick({"a": 5}) == {"m": 5}
