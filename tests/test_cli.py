"""The command line, run in-process and as `python -m taskhier`."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from taskhier.cli import main


def test_fourroom_json_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fourroom", "--start", "9", "0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["escaped"] is True and data["steps"] == 11
    assert data["mode"] == "polling" and data["interruptions"] == 0


def test_fourroom_shows_lock_in(capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "fourroom",
        "--start",
        "0",
        "5",
        "--mode",
        "hierarchical",
        "--teleport",
        "2",
        "7",
        "3",
        "--max-steps",
        "30",
        "--every",
        "10",
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "locked in" in out and "tick 11" in out and "tick 12" not in out


def test_fourroom_trace_then_show(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "run.jsonl"
    assert main(["fourroom", "--start", "9", "9", "--quiet", "--trace", str(trace)]) == 0
    assert len(trace.read_text().splitlines()) == 8
    capsys.readouterr()
    assert main(["show", str(trace), "--tick", "3"]) == 0
    out = capsys.readouterr().out
    assert "tick 3" in out and "[waiting]" in out and "tick 4" not in out


def test_graph_writes_dot(tmp_path: Path) -> None:
    target = tmp_path / "house.dot"
    assert main(["graph", "fourroom", "-o", str(target)]) == 0
    assert target.read_text().startswith('digraph "House"')


def test_bad_arguments_are_explained(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["fourroom", "--start", "12", "0"])
    assert stop.value.code == 2
    assert "a coordinate must be 0..9" in capsys.readouterr().err
    assert main(["show", "/nonexistent/trace.jsonl"]) == 2
    assert "/nonexistent/trace.jsonl: no such file or directory" in capsys.readouterr().err


@pytest.mark.parametrize(
    "command", [[], ["fourroom"], ["graph"], ["show"], ["learn"], ["solve"], ["soccer"]]
)
def test_every_command_has_help(command: list[str]) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "taskhier", *command, "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "usage: taskhier" in out


def test_learn_prints_a_json_summary_and_a_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plot = tmp_path / "curve.png"
    args = [
        "learn",
        "taxi",
        "--steps",
        "3000",
        "--eval-every",
        "1500",
        "--seeds",
        "2",
        "--alpha",
        "0.5",
        "--json",
        "--plot",
        str(plot),
    ]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["optimum"] == pytest.approx(7.93)
    assert data["seeds"] == [0, 1] and len(data["curves"]) == 2
    assert data["stored_values"] > 0 and data["steps_per_second"] > 0
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_learn_resumes_from_its_checkpoint(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    saved = tmp_path / "run.json"
    base = [
        "learn",
        "taxi",
        "--steps",
        "2000",
        "--eval-every",
        "1000",
        "--json",
        "--checkpoint",
        str(saved),
    ]
    assert main(base) == 0
    first = json.loads(capsys.readouterr().out)
    assert main([*base, "--resume"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["curves"] == first["curves"], "a finished run is read back, not redone"
    assert main([*base[:-2], "--steps", "3000", "--checkpoint", str(saved), "--resume"]) == 2
    assert "differs in: steps" in capsys.readouterr().err


def test_solve_reports_the_exact_optima(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["solve", "taxi", "--variant", "dry", "--variant", "dietterich", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["variants"]
    assert data["dry"]["optimal_mean_return"] == pytest.approx(7.93)
    assert data["dietterich"]["optimal_mean_return"] == pytest.approx(6.93)
    assert main(["solve", "taxi", "--variant", "snowy"]) == 2
    assert "unknown taxi variant 'snowy'" in capsys.readouterr().err


def test_learn_knows_the_concurrent_domains(capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "learn",
        "twoagent",
        "--steps",
        "2000",
        "--eval-every",
        "1000",
        "--alpha",
        "0.5",
        "--json",
    ]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["optimum"] == pytest.approx(-6.5)
    assert data["config"]["variant"] == "default"
    assert main(["learn", "fourroom", "--variant", "diagonal"]) == 2
    assert "unknown fourroom variant 'diagonal'" in capsys.readouterr().err


def test_solve_only_domains_refuse_to_learn(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["learn", "twotaxi"]) == 2
    assert "exact solver only" in capsys.readouterr().err


def test_soccer_plays_a_short_match(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    picture, record = tmp_path / "end.png", tmp_path / "match.jsonl"
    args = [
        "soccer",
        "--team-a",
        "stand",
        "--team-b",
        "stand",
        "--half-seconds",
        "2",
        "--ready-seconds",
        "1",
        "--json",
        "--picture",
        str(picture),
        "--record",
        str(record),
    ]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["score"] == {"A": 0, "B": 0} and data["realtime_factor"] > 1
    assert picture.read_bytes()[:4] == b"\x89PNG"
    assert '"FINISHED: final whistle"' in record.read_text()


def test_soccer_with_one_process_per_robot(capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "soccer",
        "--processes",
        "--half-seconds",
        "1",
        "--ready-seconds",
        "0.5",
        "--set-seconds",
        "0.2",
        "--json",
    ]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["processes"] is True and data["failures"] == []
    assert data["simulated_seconds"] > 2.0
    with pytest.raises(SystemExit) as stop:
        main(["soccer", "--half-seconds", "-1"])
    assert stop.value.code == 2
    assert "argument --half-seconds: expected a finite number greater than 0" in (
        capsys.readouterr().err
    )


def test_runswift_plays_records_its_trees_and_tree_shows_one_robot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "team.jsonl"
    args = ["soccer", "--team-a", "runswift2010", "--team-b", "simple", "--halves", "1"]
    args += ["--half-seconds", "6", "--ready-seconds", "2", "--set-seconds", "1", "--json"]
    assert main([*args, "--trace", str(trace), "--trace-every", "20"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["team_a"] == "runswift2010" and result["simulated_seconds"] > 9
    assert main(["tree", str(trace), "--robot", "3", "--at", "8", "--json"]) == 0
    tree = json.loads(capsys.readouterr().out)
    paths = [n["path"] for n in tree["nodes"]]
    assert paths[0] == "GameController"
    root = ("GameController", "GameController/GameState")
    assert all(p in root or p.startswith("GameController/Player3") for p in paths)
    assert any(p.endswith("LKneePitch") for p in paths), "down to the leg motors"


def test_tree_live_and_its_errors(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", "--robot", "2", "--at", "5", "--seconds", "4"]) == 0
    assert "Player2" in capsys.readouterr().out
    for wrong, message in (
        (["--robot", "4", "--at", "5"], "argument --robot: expected an integer from 1 to 3"),
        (["--robot", "2"], "one of the arguments --at --every is required"),
    ):
        with pytest.raises(SystemExit) as stop:
            main(["tree", *wrong])
        assert stop.value.code == 2
        assert message in capsys.readouterr().err
    assert main(["soccer", "--team-a", "runswift2010", "--processes", "--trace", "t.jsonl"]) == 2
    assert "--trace: not with --processes (in-process only)" in capsys.readouterr().err


def test_graph_runswift2010_is_the_whole_task_graph(tmp_path: Path) -> None:
    out = tmp_path / "runswift.dot"
    assert main(["graph", "runswift2010", "--output", str(out)]) == 0
    text = out.read_text()
    for module in ("GameController", "Player", "Role", "Striker", "ApproachBall", "LeftLeg"):
        assert f'"{module}"' in text
