"""`taskhier solve`: the exact optimum of a learning domain."""

from __future__ import annotations

import argparse
import json
from typing import Any

from taskhier.cli.domains import VARIANTS


def add(commands: Any) -> None:
    """Register the command."""
    solve = commands.add_parser(
        "solve",
        help="exact optimum of a domain by value iteration",
        description="Solve a domain exactly (value iteration, undiscounted) and print the "
        "optimal mean return over its start states.",
    )
    solve.add_argument("domain", choices=sorted(VARIANTS), help="which domain")
    solve.add_argument(
        "--variant",
        action="append",
        metavar="NAME",
        help="variant to solve (repeatable; default: all; see `taskhier learn --help`)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Solve each variant asked for and print the optima."""
    from rich.console import Console
    from rich.table import Table

    from taskhier.domains.learning_domains import DOMAINS

    domain = DOMAINS[args.domain]
    names = args.variant or list(domain.variants)
    for name in names:
        domain.check(args.domain, name)
    results: dict[str, dict[str, Any]] = {
        name: {"optimal_mean_return": domain.optimum(name), "note": domain.notes(name)}
        for name in names
    }
    if args.json:
        print(json.dumps({"domain": args.domain, "variants": results}))
        return 0
    table = Table(title=f"exact optima: {args.domain}")
    table.add_column("variant")
    table.add_column("optimal mean return", justify="right")
    table.add_column("note")
    for name, result in results.items():
        table.add_row(name, f"{result['optimal_mean_return']:.4f}", result["note"])
    Console().print(table)
    return 0
