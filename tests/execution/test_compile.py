"""Generated sensing functions give the same states as the definitions say."""

from taskhier import NULL, Engine, Hierarchy, Invoke, Module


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
