"""Running `taskhier` as a user does: a real subprocess, its exit status and its output."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

#: Exit statuses: a refused command line, and Ctrl-C.
USAGE, INTERRUPTED = 2, 130


def taskhier(
    *args: str, cwd: Path | None = None, timeout: float = 120
) -> subprocess.CompletedProcess[str]:
    """Run `python -m taskhier ARGS` to its end; whatever happens, no traceback."""
    done = subprocess.run(
        [sys.executable, "-m", "taskhier", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=timeout,
        env={**os.environ, "COLUMNS": "120"},
    )
    assert "Traceback" not in done.stderr + done.stdout, done.stderr
    return done


def refused(*args: str, says: str, cwd: Path | None = None) -> str:
    """Run a command line that must be refused (status 2) with `says` on standard error."""
    done = taskhier(*args, cwd=cwd)
    assert done.returncode == USAGE, (done.returncode, done.stderr)
    assert says in done.stderr, done.stderr
    return done.stderr


def _children(pid: int) -> set[int]:
    """Every process descended from `pid` (read from /proc)."""
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(stat.rpartition(")")[2].split()[1])
    found: set[int] = set()
    frontier = {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
    except OSError:
        return False
    return state != "Z"


def interrupt(
    *args: str, when: Callable[[str], bool], cwd: Path | None = None, timeout: float = 90
) -> tuple[subprocess.CompletedProcess[str], set[int]]:
    """Start `taskhier ARGS`, send it SIGINT (as Ctrl-C does) once `when(its output so far)`
    holds, and wait for it to end. Returns its outcome and the descendants it had when
    interrupted, after checking that none of them survives it."""
    with tempfile.TemporaryDirectory() as folder:
        out_path, err_path = Path(folder) / "out", Path(folder) / "err"
        with out_path.open("w") as out, err_path.open("w") as err:
            process = subprocess.Popen(
                [sys.executable, "-m", "taskhier", *args],
                stdout=out,
                stderr=err,
                cwd=cwd,
                env={**os.environ, "COLUMNS": "120", "PYTHONUNBUFFERED": "1"},
            )
        try:
            deadline = time.monotonic() + timeout
            while not when(out_path.read_text(encoding="utf-8")):
                assert process.poll() is None, err_path.read_text(encoding="utf-8")
                assert time.monotonic() < deadline, "the moment to interrupt never came"
                time.sleep(0.05)
            children = _children(process.pid)
            process.send_signal(signal.SIGINT)
            process.wait(timeout=timeout)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
        done = subprocess.CompletedProcess(
            process.args,
            process.returncode,
            out_path.read_text(encoding="utf-8"),
            err_path.read_text(encoding="utf-8"),
        )
    assert "Traceback" not in done.stdout + done.stderr, done.stderr
    until = time.monotonic() + 5
    while any(_alive(p) for p in children) and time.monotonic() < until:
        time.sleep(0.1)
    assert not [p for p in children if _alive(p)], "a child process outlived the command"
    return done, children
