"""The match record: written by a real match, read back typed, every fault named."""

import contextlib
import io
import itertools
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import play_match, standing_team
from taskhier.domains.soccer.record import (
    FIELDS,
    FORMAT,
    STATUSES,
    EventRow,
    GameRow,
    Pose,
    RecordError,
    StateRow,
    read_record,
)
from taskhier.domains.soccer.runswift.team import RunswiftTeam
from taskhier.domains.soccer.sim.world import World

#: The tmp_path and record fixtures are shared by the examples on purpose (read-only input).
FIXTURE = [HealthCheck.function_scoped_fixture]
RULES = MatchRules(halves=1, half_seconds=2.0, ready_seconds=1.0, set_seconds=0.5)


@pytest.fixture(scope="module")
def lines() -> list[str]:
    out = io.StringIO()
    play_match(standing_team, standing_team, rules=RULES, seed=3, record=out)
    return out.getvalue().splitlines()


def _write(tmp_path: Path, lines: list[str]) -> Path:
    path = tmp_path / "match.jsonl"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_the_header_describes_the_rows_that_follow(tmp_path: Path, lines: list[str]) -> None:
    header = json.loads(lines[0])
    assert header["format"] == FORMAT and header["version"] == 2
    assert header["fields"] == FIELDS and header["fields"]["state"]["robots.NAME.theta"] == "rad"
    assert header["rate"] == 1.0, "one state row a simulated second by default"
    record = read_record(_write(tmp_path, lines))
    assert [r.name for r in record.header.robots] == ["A1", "A2", "A3", "B1", "B2", "B3"]
    assert record.header.rules["half_seconds"] == 2.0
    assert len(record.rows) == len(lines) - 1
    states = record.states()
    assert len(states) >= 3 and all(isinstance(s, StateRow) for s in states)
    assert states[0].robots["A1"].x < 0 < states[0].robots["B1"].x, "teams on their halves"
    assert all(b.t > a.t for a, b in itertools.pairwise(states))
    games = [r.text for r in record.rows if isinstance(r, GameRow)]
    assert games[-1] == "FINISHED: final whistle"
    assert any(isinstance(r, EventRow) and r.text.startswith("READY") for r in record.rows)


@pytest.mark.parametrize(
    ("line", "replace", "message"),
    [
        (0, '{"format": "other"}', r":1: format: expected 'taskhier-match-record'"),
        (0, None, r":1: version: version 7, this taskhier reads 1 and 2"),
        (1, "{not json", r":2: line: not JSON"),
        (1, '{"kind": "state", "t": 1.0}', r":2: ball: missing"),
        (1, '{"kind": "goal", "t": 1.0}', r":2: kind: expected state, event or game"),
        (1, '{"kind": "event", "t": -1, "text": "x"}', r":2: t: expected a time of at least"),
        (1, '{"kind": "game", "t": 1, "text": 5}', r":2: text: expected a string"),
    ],
)
def test_a_bad_line_names_the_file_the_line_and_the_field(
    tmp_path: Path, lines: list[str], line: int, replace: str | None, message: str
) -> None:
    changed = list(lines)
    changed[line] = replace or lines[0].replace('"version":2', '"version":7')
    with pytest.raises(RecordError, match=message) as error:
        read_record(_write(tmp_path, changed))
    assert str(tmp_path / "match.jsonl") in str(error.value)
    assert error.value.line == line + 1


def test_a_state_row_with_a_nan_or_a_missing_robot_is_refused(
    tmp_path: Path, lines: list[str]
) -> None:
    index = next(i for i, line in enumerate(lines) if '"kind":"state"' in line)
    state = json.loads(lines[index])
    state["robots"]["B2"]["theta"] = float("nan")
    changed = [*lines[:index], json.dumps(state), *lines[index + 1 :]]
    with pytest.raises(RecordError, match=r"robots\.B2\.theta: expected a finite number"):
        read_record(_write(tmp_path, changed))
    del state["robots"]["B2"]
    changed[index] = json.dumps(state)
    with pytest.raises(RecordError, match="robots: expected the header's robots"):
        read_record(_write(tmp_path, changed))
    with pytest.raises(RecordError, match="cannot be read"):
        read_record(tmp_path / "absent.jsonl")
    with pytest.raises(RecordError, match="header: the file is empty"):
        read_record(_write(tmp_path, []))


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner),
    max_leaves=12,
)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_mutated_records_raise_only_record_errors(
    tmp_path: Path, lines: list[str], data: st.DataObject
) -> None:
    changed = list(lines[:6])
    index = data.draw(st.integers(0, len(changed) - 1))
    parsed = json.loads(changed[index])
    keys = sorted(parsed)
    how = data.draw(st.sampled_from(["drop", "replace", "cut", "swap-in"]))
    if how == "drop":
        del parsed[data.draw(st.sampled_from(keys))]
        changed[index] = json.dumps(parsed)
    elif how == "replace":
        parsed[data.draw(st.sampled_from(keys))] = data.draw(JSON)
        changed[index] = json.dumps(parsed)
    elif how == "cut":
        changed[index] = changed[index][: data.draw(st.integers(0, len(changed[index])))]
    else:
        changed[index] = json.dumps(data.draw(JSON))
    with contextlib.suppress(RecordError):
        read_record(_write(tmp_path, changed))


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(content=st.binary(max_size=200) | st.text(max_size=200).map(str.encode))
def test_random_files_raise_only_record_errors(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "noise.jsonl"
    path.write_bytes(content)
    with pytest.raises(RecordError):
        read_record(path)


def test_a_version_1_record_is_still_read(tmp_path: Path) -> None:
    header = {
        "format": FORMAT,
        "version": 1,
        "tick": 0.01,
        "rules": {"halves": 1},
        "robots": [{"name": "A1", "team": "A", "team_number": 1, "player": 1}],
        "fields": {},
    }
    state = {
        "kind": "state",
        "t": 1.0,
        "ball": {"x": 0.5, "y": 0.0, "vx": 0.0, "vy": 0.0},
        "robots": {"A1": {"x": -1.0, "y": 0.25, "theta": 0.5}},
    }
    record = read_record(_write(tmp_path, [json.dumps(header), json.dumps(state)]))
    assert record.header.version == 1 and record.header.rate == 1.0
    (row,) = record.states()
    assert row.robots["A1"] == Pose(-1.0, 0.25, 0.5, "up")
    assert row.game is None and row.beliefs == {}


def test_the_rate_sets_the_state_rows_and_the_beliefs_come_from_the_perception() -> None:
    out = io.StringIO()
    team = RunswiftTeam()
    held: dict[float, dict[str, Any]] = {}

    def note(world: World) -> None:  # what each robot's localiser holds after every tick
        held[round(world.time, 2)] = {f"A{p}": r.pose() for p, r in team.robots.items()}

    play_match(team, standing_team, rules=RULES, seed=3, record=out, record_rate=20.0, on_tick=note)
    lines = out.getvalue().splitlines()
    assert json.loads(lines[0])["rate"] == 20.0
    states = [json.loads(line) for line in lines[1:] if '"kind":"state"' in line]
    times = [s["t"] for s in states]
    gaps = [round(b - a, 6) for a, b in itertools.pairwise(times)]
    assert set(gaps[:-1]) == {0.05} and 0 < gaps[-1] <= 0.05, "the last row is the final state"
    last = states[-1]
    assert sorted(last["beliefs"]) == ["A1", "A2", "A3"], "only the rUNSWift robots perceive"
    for name, belief in last["beliefs"].items():
        pose = held[last["t"]][name]
        assert belief["x"] == round(pose.x, 3) and belief["localiser"] == pose.block
    assert {s["robots"]["B1"]["status"] for s in states} <= set(STATUSES)
    assert last["game"]["state"] == "FINISHED" and last["game"]["score"] == {"A": 0, "B": 0}
    assert last["game"]["attack"] == {"A": 1, "B": -1}


def test_a_belief_with_a_bad_ball_or_an_unknown_robot_is_refused(
    tmp_path: Path, lines: list[str]
) -> None:
    index = next(i for i, line in enumerate(lines) if '"kind":"state"' in line)
    state = json.loads(lines[index])
    belief = {"x": 0.0, "y": 0.0, "theta": 0.0, "localiser": "lost", "ball": [1.0]}
    state["beliefs"] = {"A1": belief}
    changed = [*lines[:index], json.dumps(state), *lines[index + 1 :]]
    with pytest.raises(RecordError, match=r"beliefs\.A1\.ball: expected \[x, y\] or null"):
        read_record(_write(tmp_path, changed))
    state["beliefs"] = {"Z9": {**belief, "ball": None}}
    changed[index] = json.dumps(state)
    with pytest.raises(RecordError, match=r"beliefs\.Z9: not one of the header's robots"):
        read_record(_write(tmp_path, changed))
    state["beliefs"] = {}
    state["robots"]["A1"]["status"] = "asleep"
    changed[index] = json.dumps(state)
    with pytest.raises(RecordError, match=r"robots\.A1\.status: expected one of up, fallen"):
        read_record(_write(tmp_path, changed))


def test_a_rate_outside_the_tick_rate_is_refused() -> None:
    with pytest.raises(ValueError, match=r"record rate must be in \(0, 100\] Hz, got 200"):
        play_match(standing_team, standing_team, rules=RULES, record=io.StringIO(), record_rate=200)
