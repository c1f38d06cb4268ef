"""Run independent jobs (one per seed, say) in this process, in local worker processes or on
a Ray cluster, and get their results back in job order: a parallel run returns exactly
what a serial run of the same jobs returns.

`work` must be a module-level function and each job picklable; Ray is optional
(`pip install 'taskhier[ray]'`) and imported only when `ray=` is given.
"""

from __future__ import annotations

import multiprocessing
import signal
import socket
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

Job = TypeVar("Job")
Out = TypeVar("Out")

#: What `ray=` accepts besides a cluster's address (see `run_seeds`): start a Ray instance
#: here, or join the one `ray start` runs here.
RAY_LOCAL, RAY_AUTO = "local", "auto"
ADDRESSES = "local, auto, HOST:PORT or ray://HOST:PORT"
#: How long a cluster's head may take to accept a connection.
PROBE_SECONDS = 5.0
#: The longest a job is shown in an error message.
SHOWN = 80

__all__ = ["JobError", "ParallelError", "run_seeds"]


class ParallelError(Exception):
    """The jobs could not be run where asked: Ray missing, or its address unusable."""


class JobError(Exception):
    """A job raised: which one (index and job) and the worker's traceback as text."""

    def __init__(self, index: int, job: Any, details: str) -> None:
        shown = repr(job)
        if len(shown) > SHOWN:
            shown = shown[: SHOWN - 1] + "…"
        super().__init__(f"job {index} ({shown}) failed:\n{details.rstrip()}")
        self.index = index
        self.job = job
        self.details = details


@dataclass(frozen=True)
class _Failure:
    """What a worker sends back instead of a result when its job raised."""

    details: str


@dataclass(frozen=True)
class _Call(Generic[Job, Out]):
    """`work(job)` with any exception turned into a `_Failure` carrying its traceback text,
    so a failure crosses processes and Ray alike (exceptions may not pickle)."""

    work: Callable[[Job], Out]

    def __call__(self, job: Job) -> Out | _Failure:
        try:
            return self.work(job)
        except Exception:
            return _Failure(traceback.format_exc())


def run_seeds(
    work: Callable[[Job], Out],
    jobs: Sequence[Job],
    *,
    workers: int | None = None,
    ray: str | None = None,
    progress: str | None = None,
    on_done: Callable[[int, Out], None] | None = None,
) -> list[Out]:
    """`[work(job) for job in jobs]`, run `workers` at a time.

    Without `ray`: `workers` None or 1 runs in this process, N > 1 in N local processes
    (started by forkserver or spawn, which ignore Ctrl-C: the caller gets the
    KeyboardInterrupt and the workers are ended). With `ray`: the jobs are Ray tasks on
    the cluster at `ray` — `"local"` starts a private Ray instance on this machine (ended
    afterwards), `"auto"` joins the one `ray start` runs here, `"HOST:PORT"` a cluster's
    head and `"ray://HOST:PORT"` goes through Ray Client; `workers` caps the tasks in
    flight (default: all, the cluster schedules them). An already initialised Ray is used
    as it is.

    `progress` is the label of a bar of jobs done on standard error (None: no bar);
    `on_done(index, result)` is called here as each job finishes, in the order they finish.
    A job that raises stops the run with a `JobError` naming it; results are returned in
    job order.
    """
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    jobs = list(jobs)
    call = _Call(work)
    results: dict[int, Out] = {}
    with _bar(progress, len(jobs)) as advance:

        def finish(index: int, outcome: Out | _Failure) -> None:
            if isinstance(outcome, _Failure):
                raise JobError(index, jobs[index], outcome.details)
            results[index] = outcome
            if on_done is not None:
                on_done(index, outcome)
            advance()

        if ray is not None:
            _run_ray(call, jobs, workers, ray, finish)
        elif workers is None or workers == 1 or len(jobs) <= 1:
            for index, job in enumerate(jobs):
                finish(index, call(job))
        else:
            _run_processes(call, jobs, workers, finish)
    return [results[i] for i in range(len(jobs))]


Finish = Callable[[int, Any], None]


def _ignore_interrupt() -> None:
    """Worker initialiser: Ctrl-C is the parent's to handle."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _indexed(call: Callable[[Any], Any], item: tuple[int, Any]) -> tuple[int, Any]:
    index, job = item
    return index, call(job)


def _run_processes(call: _Call[Any, Any], jobs: list[Any], workers: int, finish: Finish) -> None:
    """The jobs in a pool of `workers` local processes, each result handled as it comes."""
    import functools

    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    pool = context.Pool(min(workers, len(jobs)), initializer=_ignore_interrupt)
    try:
        items = pool.imap_unordered(functools.partial(_indexed, call), enumerate(jobs))
        for index, outcome in items:
            finish(index, outcome)
        pool.close()
    finally:
        pool.terminate()
        pool.join()


def _run_ray(
    call: _Call[Any, Any], jobs: list[Any], workers: int | None, address: str, finish: Finish
) -> None:
    """The jobs as Ray tasks, at most `workers` in flight, each result handled as it comes."""
    with _ray_session(address) as ray:
        task = ray.remote(num_cpus=1, max_retries=0)(_indexed)
        limit = len(jobs) if workers is None else workers
        waiting = list(enumerate(jobs))
        running: list[Any] = []
        try:
            while waiting or running:
                while waiting and len(running) < limit:
                    running.append(task.remote(call, waiting.pop(0)))
                ready, running = ray.wait(running, num_returns=1)
                try:
                    index, outcome = ray.get(ready[0])
                except ray.exceptions.RayError as error:  # a worker that died, not one that raised
                    raise ParallelError(f"a Ray task was lost: {error}") from None
                finish(index, outcome)
        finally:
            for ref in running:
                ray.cancel(ref, force=True)


@contextmanager
def _ray_session(address: str) -> Iterator[Any]:
    """Ray, initialised for `address` (and shut down after) unless it already is."""
    try:
        import ray
    except ImportError:
        raise ParallelError(
            f"Ray address {address!r}: Ray is not installed; pip install 'taskhier[ray]'"
        ) from None
    if ray.is_initialized():
        yield ray
        return
    options: dict[str, Any] = {"log_to_driver": False, "configure_logging": False}
    if address == RAY_LOCAL:
        options["include_dashboard"] = False
    elif address != RAY_AUTO:
        _probe(address)
    try:
        ray.init(address=address, **options)
    except Exception as error:  # Ray raises ConnectionError, ValueError or RuntimeError
        if address == RAY_LOCAL:
            raise ParallelError(f"Ray address 'local': Ray did not start here: {error}") from None
        raise ParallelError(
            f"Ray address {address!r}: cannot use it (expected {ADDRESSES}): {error}"
        ) from None
    try:
        yield ray
    finally:
        ray.shutdown()


def _probe(address: str) -> None:
    """Fail at once, naming `address`, when it is not HOST:PORT or nothing answers there
    (Ray itself retries an unreachable head for minutes)."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise ParallelError(f"Ray address {address!r}: expected {ADDRESSES}")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=PROBE_SECONDS).close()
    except OSError as error:
        raise ParallelError(
            f"Ray address {address!r}: nothing answers at {host}:{port} ({error.strerror or error})"
        ) from None


@contextmanager
def _bar(label: str | None, total: int) -> Iterator[Callable[[], None]]:
    """A bar of jobs done on standard error (nothing without a label); yields `advance`."""
    if label is None:
        yield lambda: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    columns = ("{task.description}", BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True)) as bar:
        task = bar.add_task(label, total=total)
        yield lambda: bar.advance(task)
