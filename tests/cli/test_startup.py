"""`taskhier --help` and `--version` start quickly (the package and the CLI import their parts
only when used), and every command's help explains."""

import argparse
import statistics
import subprocess
import sys
import time

import pytest

from taskhier import __version__
from taskhier.cli import build_parser
from tests.cli.helpers import taskhier

HEAVY = (
    "numpy",
    "gymnasium",
    "matplotlib",
    "sklearn",
    "zmq",
    "ray",
    "taskhier.domains",
    "taskhier.learning",
    "rich.progress",
)
#: How long `taskhier --version` may take (0.2 s on an idle 2-core machine); on a loaded
#: machine, half what importing numpy and Gymnasium takes there.
STARTUP_SECONDS = 0.5
COMMANDS = ("fourroom", "graph", "show", "learn", "solve", "soccer", "tree")


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["--version"], ["soccer", "--help"], ["learn", "--help"], ["solve", "--help"]],
)
def test_help_and_version_import_no_heavy_library(argv: list[str]) -> None:
    probe = (
        "import sys\n"
        "from taskhier.cli import main\n"
        f"try:\n    main({argv!r})\nexcept SystemExit:\n    pass\n"
        f"print([m for m in {HEAVY!r} if m in sys.modules])\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1] == "[]"


def test_importing_the_package_loads_none_of_its_parts_until_used() -> None:
    probe = (
        "import sys, taskhier\n"
        f"print([m for m in {HEAVY!r} if m in sys.modules])\n"
        "missing = [n for n in taskhier.__all__ if getattr(taskhier, n, None) is None]\n"
        "print(missing, 'numpy' in sys.modules, sorted(dir(taskhier)) == dir(taskhier))\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["[]", "[] True True"]


def _median_seconds(*argv: str) -> float:
    """The median wall time of three runs of `python ARGV` to their end."""

    def once() -> float:
        started = time.perf_counter()
        done = subprocess.run([sys.executable, *argv], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return time.perf_counter() - started

    return statistics.median(once() for _ in range(3))


def test_version_starts_faster_than_numpy_and_gymnasium_import() -> None:
    assert taskhier("--version").stdout == f"taskhier {__version__}\n"
    version = _median_seconds("-m", "taskhier", "--version")
    heavy = _median_seconds("-c", "import numpy, gymnasium")
    assert version < heavy, (version, heavy)
    assert version < STARTUP_SECONDS or version < heavy / 2, (version, heavy)


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_and_option_explains_itself(command: str) -> None:
    done = taskhier(command, "--help")
    assert done.returncode == 0 and f"usage: taskhier {command}" in done.stdout
    parser = next(
        action.choices[command]
        for action in build_parser()._actions
        if isinstance(action, argparse._SubParsersAction)
    )
    assert parser.description and len(parser.description) > 60
    for action in parser._actions:
        assert action.help and len(action.help) > 10, f"{command} {action.dest} has no help"
