"""`taskhier learn` as a subprocess: nothing lost, nothing ignored, summaries that agree."""

import importlib.util
import json
import os
import re
from collections.abc import Callable
from pathlib import Path

import pytest

from taskhier.learning.experiment import RunConfig, load_progress
from tests.cli.helpers import INTERRUPTED, interrupt, refused, taskhier

QUICK = ["--steps", "1000", "--eval-every", "500", "--alpha", "0.5"]


def test_an_existing_checkpoint_is_never_overwritten_by_accident(tmp_path: Path) -> None:
    saved = tmp_path / "run.json"
    saved.write_text("precious")
    refused("learn", "fourroom", *QUICK, "--checkpoint", str(saved), says="the file exists; give")
    assert saved.read_text() == "precious"
    refused("learn", "taxi", "--resume", says="--resume: needs --checkpoint")
    refused("learn", "taxi", "--checkpoint", str(saved), "--resume", "--force", says="give one")
    done = taskhier("learn", "fourroom", *QUICK, "--json", "--checkpoint", str(saved), "--force")
    assert done.returncode == 0 and json.loads(saved.read_text())["config"]["seeds"] == [0]
    refused(
        "learn",
        "fourroom",
        *QUICK,
        "--seed",
        "3",
        "--checkpoint",
        str(saved),
        "--resume",
        says="another run (differs in: seeds)",
    )


def test_a_damaged_checkpoint_names_the_file_and_the_field(tmp_path: Path) -> None:
    saved = tmp_path / "run.json"
    base = ["learn", "fourroom", *QUICK, "--json", "--checkpoint", str(saved)]
    assert taskhier(*base).returncode == 0
    good = json.loads(saved.read_text())
    for change, says in (
        (lambda d: d["finished"][0].pop("curve"), "field finished[0].curve is missing"),
        (lambda d: d["finished"][0].update(steps=-5), "finished[0].steps: expected an integer"),
        (lambda d: d["finished"][0]["curve"][1].__setitem__(1, None), "curve[1][1]: expected a"),
        (lambda d: d.update(finished={}), "field finished: expected a list"),
    ):
        data = json.loads(json.dumps(good))
        change(data)
        saved.write_text(json.dumps(data))
        stderr = refused(*base, "--resume", says=says)
        assert str(saved) in stderr
    saved.write_text(json.dumps(good).replace('"train_seconds": ', '"train_seconds": NaN, "x": '))
    refused(*base, "--resume", says="train_seconds: expected a finite number")


def test_ctrl_c_saves_the_run_in_a_checkpoint_that_reads_back(tmp_path: Path) -> None:
    saved = tmp_path / "run.json"
    args = ["learn", "taxi", "--steps", "500000", "--eval-every", "500", "--checkpoint"]
    done, _ = interrupt(*args, str(saved), when=lambda _: saved.exists())
    assert done.returncode == INTERRUPTED
    assert "interrupted during seed 0 in " in done.stderr
    assert f"; progress saved to {saved}" in done.stderr
    config = RunConfig(domain="taxi", variant="dry", method="maxq", steps=500_000, eval_every=500)
    assert load_progress(saved, config, [0]).current is not None


def cpu_seconds(marker: str) -> float:
    """The CPU time so far of the running process whose command line holds `marker`."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if marker.encode() not in (entry / "cmdline").read_bytes():
                continue
            fields = (entry / "stat").read_text().rpartition(")")[2].split()
        except OSError:
            continue
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return 0.0


def once_saved_then_busy(saved: Path, seconds: float) -> Callable[[str], bool]:
    """A moment: the checkpoint exists, and the process has worked `seconds` of CPU since."""
    since: list[float] = []

    def moment(_: str) -> bool:
        if not saved.exists():
            return False
        now = cpu_seconds(str(saved))
        since.append(since[0] if since else now)
        return now - since[0] >= seconds

    return moment


def busy_before_saving(saved: Path, seconds: float) -> Callable[[str], bool]:
    """A moment: the process has worked `seconds` of CPU and saved no checkpoint yet."""
    return lambda _: not saved.exists() and cpu_seconds(str(saved)) >= seconds


#: Each case: the run, the moment to press Ctrl-C, and what the message must say of it.
MOMENTS = {
    "mid-episode": (
        ["taxi", "--steps", "40000", "--eval-every", "20000"],
        lambda saved: once_saved_then_busy(saved, 0.6),
        "in an episode at step ",
    ),
    "mid-evaluation": (
        ["taxi", "--execution", "strict", "--steps", "700", "--eval-every", "100"],
        lambda saved: once_saved_then_busy(saved, 0.3),
        "in the evaluation at step ",
    ),
    "first evaluation": (
        ["taxi", "--variant", "rainy-fickle", "--execution", "strict", "--steps", "300"],
        lambda saved: busy_before_saving(saved, 2.5),
        "in the first evaluation at step 0",
    ),
}


@pytest.mark.parametrize("moment", list(MOMENTS))
def test_a_run_resumed_after_ctrl_c_at_any_moment_is_the_uninterrupted_run(
    moment: str, tmp_path: Path
) -> None:
    run, when, says = MOMENTS[moment]
    saved = tmp_path / "run.json"
    args = ["learn", *run, "--json", "--checkpoint", str(saved)]
    done, _ = interrupt(*args, when=when(saved), timeout=SLOW)
    assert done.returncode == INTERRUPTED, done.stderr
    assert says in done.stderr and f"progress saved to {saved}" in done.stderr, done.stderr
    resumed = taskhier(*args, "--resume", timeout=SLOW)
    assert resumed.returncode == 0, resumed.stderr
    whole = taskhier("learn", *run, "--json", timeout=SLOW)
    mine, theirs = _timeless(resumed.stdout), _timeless(whole.stdout)
    assert mine["curves"] == theirs["curves"], "the curve lost or doubled a point"
    assert mine["state_digests"] == theirs["state_digests"], "tables or generators differ"
    assert mine == theirs


def test_options_that_do_not_apply_are_refused(tmp_path: Path) -> None:
    refused("learn", "taxi", "--exploration", "boltzmann", "--epsilon", "0.2", says="--epsilon:")
    refused("learn", "taxi", "--temperature", "5", says="--temperature: applies to --exploration")
    refused("learn", "taxi", "--method", "smdp", "--no-all-states", says="--no-all-states:")
    refused("learn", "taxi", "--method", "flat", "--no-abstraction", says="--abstraction:")
    refused("learn", "taxi", "--alpha", "0", says="argument --alpha: expected a finite number")
    refused("learn", "taxi", "--schedule", "constant", "--decay-visits", "5", says="--decay-vis")
    refused("learn", "taxi", "--alpha", "0.1", "--alpha-min", "0.2", says="minimum rate must be")
    refused("learn", "taxi", "--plot", str(tmp_path / "c.bmp"), says="cannot write a '.bmp'")


def test_the_summary_agrees_with_itself_and_the_bar_ends_at_its_total() -> None:
    once = ["--steps", "600", "--eval-every", "600", "--seeds", "3"]
    done = taskhier("learn", "twoagent", *once)
    assert done.returncode == 0
    assert "1800/1800" in done.stderr, "episodes overshoot the step count: the bar does not"
    assert not [w for w in done.stderr.split() if w.endswith("/1800") and w != "1800/1800"]
    data = json.loads(taskhier("learn", "twoagent", *once, "--json").stdout)
    assert sum(data["stored_values_by_table"].values()) == data["stored_values"]
    assert data["stored_values_seed"] in data["seeds"]


def test_a_fourroom_summary_reports_the_hierarchy_best_beside_the_flat_optimum() -> None:
    done = taskhier("learn", "fourroom", *QUICK, "--json")
    data = json.loads(done.stdout)
    assert data["optimum"] == -6.14 and data["hierarchy_optimum"] == -6.82
    assert "steps_to_within_0.1_of_hierarchy" in data
    table = taskhier("learn", "fourroom", "--variant", "sequential", *QUICK).stdout
    assert "hierarchy optimum" in table and "-10.35" in table


def test_a_strict_taxi_summary_reports_the_best_strict_execution() -> None:
    args = ["learn", "taxi", "--variant", "rainy-fickle", "--steps", "1000", "--eval-every", "1000"]
    strict = json.loads(taskhier(*args, "--execution", "strict", "--json").stdout)
    assert strict["hierarchy_optimum"] == pytest.approx(1.3218, abs=1e-3)
    assert strict["optimum"] > 4.5, "the optimum by polling is far above what strict can do"
    polling = json.loads(taskhier(*args, "--json").stdout)
    assert polling["hierarchy_optimum"] is None


#: Seconds a few seeds may take on a shared, busy machine (they take one or two when idle).
SLOW = 600
#: Flat Q on the two-agent domain: cheap, and its curves differ from seed to seed.
VARIED = ["twoagent", "--method", "flat", "--steps", "400", "--eval-every", "100", "--seeds", "3"]


def _timeless(summary: str) -> dict[str, object]:
    """A --json summary without its one timing, the training speed."""
    data: dict[str, object] = json.loads(summary)
    del data["steps_per_second"]
    return data


def _need_ray() -> None:
    if importlib.util.find_spec("ray") is None and not os.environ.get("CI"):
        pytest.skip("Ray is not installed here (pip install 'taskhier[ray]')")


@pytest.fixture(scope="module")
def serial_summary() -> dict[str, object]:
    done = taskhier("learn", *VARIED, "--json", timeout=SLOW)
    assert done.returncode == 0, done.stderr
    return _timeless(done.stdout)


@pytest.mark.parametrize("where", [["--workers", "2"], ["--ray", "local", "--workers", "2"]])
def test_seeds_in_parallel_give_the_serial_summary(
    where: list[str], serial_summary: dict[str, object]
) -> None:
    if "--ray" in where:
        _need_ray()
    done = taskhier("learn", *VARIED, *where, "--json", timeout=SLOW)
    assert done.returncode == 0, done.stderr
    assert _timeless(done.stdout) == serial_summary
    curves = serial_summary["curves"]
    assert isinstance(curves, dict) and len({json.dumps(c) for c in curves.values()}) == 3


def test_the_parallel_bar_counts_seeds_done() -> None:
    done = taskhier("learn", *VARIED, "--workers", "2", timeout=SLOW)
    assert done.returncode == 0, done.stderr
    assert "flat on twoagent-default: seeds" in done.stderr and "3/3" in done.stderr
    assert "final return" in done.stdout


def test_ctrl_c_in_parallel_keeps_the_finished_seeds_and_resume_ends_as_serial(
    tmp_path: Path,
) -> None:
    saved = tmp_path / "run.json"
    args = ["learn", "twoagent", "--method", "flat", "--steps", "60000", "--eval-every", "30000"]
    args += ["--seeds", "3", "--checkpoint", str(saved)]
    done, children = interrupt(*args, "--workers", "2", when=lambda _: saved.exists(), timeout=SLOW)
    assert done.returncode == INTERRUPTED
    assert children, "the seeds were not trained in worker processes"
    said = re.search(r"interrupted with (\d) of 3 seeds finished, saved to (\S+)", done.stderr)
    assert said is not None, done.stderr
    assert said[2] == str(saved)
    config = RunConfig(
        domain="twoagent", variant="default", method="flat", steps=60_000, eval_every=30_000
    )
    kept = load_progress(saved, config, [0, 1, 2])
    assert len(kept.finished) == int(said[1]) in (1, 2)
    resumed = taskhier(*args, "--resume", "--workers", "2", "--json", timeout=SLOW)
    assert resumed.returncode == 0, resumed.stderr
    serial = taskhier(*args[:-2], "--json", timeout=SLOW)
    assert _timeless(resumed.stdout) == _timeless(serial.stdout)


def test_a_bad_ray_address_is_refused_naming_it() -> None:
    refused("learn", "twoagent", "--ray", "head-node", says="Ray address 'head-node':")
    refused("learn", "twoagent", "--workers", "0", says="argument --workers: expected an integer")


def test_the_soccer_striker_learns_by_smdp_q_through_taskhier_learn(tmp_path: Path) -> None:
    checkpoint = tmp_path / "kick.json"
    done = taskhier(
        "learn", "soccer-striker", "--steps", "200", "--seed", "1", "--json",
        "--checkpoint", str(checkpoint),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["episodes"] >= 1 and result["decisions"] > 0
    assert checkpoint.exists(), "the learned values are kept"
    refused("learn", "soccer-striker", "--method", "maxq", says="learns with SMDP-Q")
