"""Execution-tree records: JSON round trip and JSON Lines files."""

from pathlib import Path

import numpy as np
import pytest

from taskhier import (
    Concurrent,
    Engine,
    Hierarchy,
    Module,
    NodeRecord,
    Primitive,
    TickRecord,
    TraceWriter,
    read_trace,
)
from taskhier.execution.engine import PRIMITIVE
from taskhier.execution.trace import jsonable


def sample() -> TickRecord:
    nodes = (
        NodeRecord("House", "House", "upper-left", "upper-left", "⊗(X, Y)", "running"),
        NodeRecord("House/X", "X", 2, 0, "null", "waiting"),
    )
    return TickRecord(tick=3, time=0.03, nodes=nodes, command={"y": 1})


def test_records_know_their_tree_shape() -> None:
    record = sample()
    assert record.node("House/X") is not None
    assert record.nodes[1].depth == 1 and record.nodes[1].parent_path == "House"
    assert record.nodes[0].parent_path is None
    assert record.statuses() == {"House": "running", "House/X": "waiting"}


def test_json_lines_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    with TraceWriter(path) as writer:
        writer.write(sample())
        writer.write(sample())
    back = list(read_trace(path))
    assert back == [sample(), sample()]


def test_a_corrupt_trace_line_is_reported_with_its_number(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text('{"tick": 1}\n')
    with pytest.raises(ValueError, match="bad.jsonl:1: not a taskhier trace record"):
        list(read_trace(path))


def test_states_become_plain_json() -> None:
    assert jsonable((1, (2, 3))) == [1, [2, 3]]
    assert jsonable(np.int64(4)) == 4
    assert jsonable(np.array([1.5, 2.5])) == [1.5, 2.5]
    assert jsonable({1: "a"}) == {"1": "a"}
    assert jsonable(object).startswith("<class")


def test_the_primitives_of_a_running_concurrent_action_are_leaves_of_the_execution_tree() -> None:
    legs = Concurrent(Primitive("hip", 0.1), Primitive("knee", lambda s: 2 * s), name="legs")
    leg = Module("Leg", inputs=("x",), actions=(legs,))
    engine = Engine(Hierarchy(leg, sensors=["x"]), trace=True)
    engine.tick({"x": 0.3})
    motors = [n for n in engine.record().nodes if n.module == PRIMITIVE]
    assert [(n.path, n.action, n.state) for n in motors] == [
        ("Leg/hip=0.1", "hip", 0.1),
        ("Leg/knee=<lambda>", "knee", 0.6),
    ]


def test_named_tuple_states_keep_their_field_names_in_json() -> None:
    from typing import NamedTuple

    class Spot(NamedTuple):
        x: float
        tag: str

    assert jsonable(Spot(1.5, "a")) == {"x": 1.5, "tag": "a"}
