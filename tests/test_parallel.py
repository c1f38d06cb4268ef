"""run_seeds: the same results in job order whether serial, in processes or on Ray; a job
that raises is named with its traceback; Ray missing or misaddressed is said plainly."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from taskhier.parallel import JobError, ParallelError, run_seeds

JOBS = [3, 0, 2, 1]


def draw(seed: int) -> tuple[int, float]:
    """A seeded job."""
    import numpy as np

    return seed, float(np.random.default_rng(seed).normal())


def fail_on_two(seed: int) -> int:
    if seed == 2:
        raise ArithmeticError(f"seed {seed} is unlucky")
    return seed


def wait_for_the_next(job: tuple[int, str]) -> int:
    """Job 0 ends only after job 1 has (a file tells), so jobs finish out of order."""
    index, folder = job
    if index == 0:
        deadline = time.monotonic() + 30
        while not (Path(folder) / "1").exists() and time.monotonic() < deadline:
            time.sleep(0.01)
    (Path(folder) / str(index)).touch()
    return index * 10


def test_processes_return_what_a_serial_run_returns_in_job_order() -> None:
    assert run_seeds(draw, JOBS, workers=2) == run_seeds(draw, JOBS)
    assert [seed for seed, _ in run_seeds(draw, JOBS, workers=2)] == JOBS


def test_results_come_in_job_order_though_jobs_finish_out_of_order(tmp_path: Path) -> None:
    finished: list[int] = []
    jobs = [(i, str(tmp_path)) for i in range(3)]
    results = run_seeds(wait_for_the_next, jobs, workers=2, on_done=lambda i, _: finished.append(i))
    assert results == [0, 10, 20]
    assert finished[0] != 0 and sorted(finished) == [0, 1, 2]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_job_is_named_with_its_traceback(workers: int) -> None:
    with pytest.raises(JobError) as caught:
        run_seeds(fail_on_two, JOBS, workers=workers)
    error = caught.value
    assert (error.index, error.job) == (2, 2)
    assert str(error).startswith("job 2 (2) failed:")
    assert "ArithmeticError: seed 2 is unlucky" in str(error)
    assert "in fail_on_two" in error.details


def test_workers_below_one_are_refused() -> None:
    with pytest.raises(ValueError, match="workers must be at least 1, got 0"):
        run_seeds(draw, JOBS, workers=0)


def test_progress_bar_counts_jobs_on_standard_error() -> None:
    probe = (
        "from taskhier.parallel import run_seeds\n"
        "print(run_seeds(abs, [-1, -2, -3], progress='seeds'))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "100"},
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == "[1, 2, 3]\n"
    assert "seeds" in done.stderr and "3/3" in done.stderr


def test_without_ray_installed_the_error_says_how_to_install_it() -> None:
    probe = (
        "import sys\n"
        "sys.modules['ray'] = None\n"  # what Python does for a package that is not there
        "from taskhier.parallel import ParallelError, run_seeds\n"
        "try:\n"
        "    run_seeds(abs, [1], ray='local')\n"
        "except ParallelError as error:\n"
        "    print(error)\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "Ray address 'local'" in done.stdout
    assert "pip install 'taskhier[ray]'" in done.stdout


def _need_ray() -> None:
    """Ray is part of the dev extra, so CI always has it; elsewhere its tests may skip."""
    if importlib.util.find_spec("ray") is None and not os.environ.get("CI"):
        pytest.skip("Ray is not installed here (pip install 'taskhier[ray]')")


@pytest.mark.parametrize(
    ("address", "says"),
    [
        ("127.0.0.1:1", "Ray address '127.0.0.1:1': nothing answers at 127.0.0.1:1"),
        ("ray://127.0.0.1:1", "Ray address 'ray://127.0.0.1:1': nothing answers"),
        ("head-node", "Ray address 'head-node': expected local, auto, HOST:PORT"),
    ],
)
def test_a_bad_ray_address_is_named_at_once(address: str, says: str) -> None:
    _need_ray()
    started = time.monotonic()
    with pytest.raises(ParallelError) as caught:
        run_seeds(abs, [1], ray=address)
    assert says in str(caught.value)
    assert time.monotonic() - started < 30  # Ray alone retries for minutes


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    """One local Ray instance for the Ray tests of this module (starting one takes seconds)."""
    _need_ray()
    import ray

    ray.init(address="local", include_dashboard=False, log_to_driver=False, num_cpus=2)
    yield
    ray.shutdown()


def test_ray_returns_what_a_serial_run_returns(local_ray: None) -> None:
    jobs = [2, 1]
    assert run_seeds(draw, jobs, ray="local") == run_seeds(draw, jobs)
    assert run_seeds(draw, jobs, ray="local", workers=1) == run_seeds(draw, jobs)


def test_a_job_failing_on_ray_is_named_with_its_traceback(local_ray: None) -> None:
    with pytest.raises(JobError, match="job 1 \\(2\\) failed:") as caught:
        run_seeds(fail_on_two, [1, 2], ray="local")
    assert "ArithmeticError: seed 2 is unlucky" in caught.value.details
