import argparse
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from taskhier.domains.soccer.learned.cli import learn
from tests.domains.soccer.learned.test_distil import learner_kicking_right_of_centre

COMMAND = [sys.executable, "-m", "taskhier.domains.soccer.learned"]


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*COMMAND, *args], capture_output=True, text=True, timeout=300)


def test_train_writes_a_checkpoint_and_will_not_overwrite_it(tmp_path: Path) -> None:
    path = tmp_path / "kick.json"
    done = run("train", "--steps", "600", "--checkpoint", str(path), "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["ticks"] >= 600 and out["episodes"] >= 1 and out["checkpoint"] == str(path)
    assert json.loads(path.read_text())["ticks"] == out["ticks"]
    again = run("train", "--steps", "600", "--checkpoint", str(path))
    assert again.returncode == 2 and "--checkpoint" in again.stderr and "--resume" in again.stderr


def test_distil_prints_and_writes_the_tree_in_the_text_form(tmp_path: Path) -> None:
    path, tree = tmp_path / "kick.json", tmp_path / "tree.txt"
    learner_kicking_right_of_centre().save(path)
    done = run("distil", str(path), "--out", str(tree), "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["agreement"] > 0.9 and "kick(R)" in out["tree"]
    assert tree.read_text().strip() == out["tree"].strip()


def test_learn_takes_the_options_of_taskhier_learn(tmp_path: Path) -> None:
    """What `taskhier learn soccer-striker` hands over: its own Namespace, alpha and epsilon
    unset, no --save-every or --kick-prior; --method maxq is refused by name."""
    options = {
        "steps": 300,
        "seed": 0,
        "alpha": None,
        "epsilon": None,
        "checkpoint": tmp_path / "k.json",
        "resume": None,
        "force": None,
        "json": True,
    }
    with pytest.raises(ValueError, match="--method maxq"):
        learn(argparse.Namespace(method="maxq", **options))
    with pytest.raises(ValueError, match="--seeds"):
        learn(argparse.Namespace(method="smdp", seeds=3, **options))
    assert learn(argparse.Namespace(method="smdp", **options)) == 0
    saved = json.loads((tmp_path / "k.json").read_text())
    assert saved["alpha"] == 0.05 and saved["epsilon"] == 0.005 and saved["ticks"] >= 300


def test_ctrl_c_saves_the_checkpoint(tmp_path: Path) -> None:
    path = tmp_path / "kick.json"
    process = subprocess.Popen(
        [*COMMAND, "train", "--steps", "10000000", "--checkpoint", str(path), "--save-every", "1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while not path.exists() and time.monotonic() < deadline:  # saved after the 1st episode
        time.sleep(0.2)
        assert process.poll() is None
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert "saved to" in err
    saved = json.loads(path.read_text())
    assert len(saved["episodes"]) >= 1
