"""The learning domains' names and variants as the command line offers them, written out
here so that parsing and `--help` need not import the domains (numpy, Gymnasium);
tests/cli/test_domains.py keeps them equal to `taskhier.domains.learning_domains`."""

from __future__ import annotations

#: Each domain `taskhier learn` and `taskhier solve` know, with its variants (first: default).
VARIANTS: dict[str, tuple[str, ...]] = {
    "taxi": ("dry", "rainy", "fickle", "rainy-fickle", "dietterich", "dietterich-fickle"),
    "fourroom": ("concurrent-all", "concurrent-any", "concurrent-continue", "sequential"),
    "twotaxi": ("dry", "dietterich"),
    "twoagent": ("default",),
    "soccer-striker": ("kick",),
}
