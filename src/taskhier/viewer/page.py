"""One self-contained HTML page: the player shell, a domain's scripts and its data, inline.

The contract every viewer (soccer, four-room, taxi, the live monitor) builds on:

* `page(title, scripts, data, styles="")` returns the HTML text. The page holds, in order:
  the player's CSS and ``styles``; ``data`` as JSON in
  ``<script type="application/json" id="taskhier-data">`` (read it in JS with
  ``Player.data()``); then ``player.js`` and each text of ``scripts``, in the order given.
  Nothing is fetched from the network: no ``src=`` or ``href=`` to any server, no CDN.
* ``data`` must be JSON-serialisable (finite floats only: NaN and infinities are refused,
  as a browser's ``JSON.parse`` would refuse them).
* `asset(name)` reads a file shipped in this package (``player.js``, ``field.js``, ...), so
  a domain passes ``[asset("field.js")]`` or its own script text.
* `write_page(out, title, scripts, data, styles="")` writes `page(...)` to ``out`` (UTF-8)
  and returns the path.

The JS side (``Player.create``, ``window.taskhierViewer``) is documented at the top of
``player.js``.
"""

from __future__ import annotations

import html
import json
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

#: The element id of the inline data.
DATA_ID = "taskhier-data"


def asset(name: str) -> str:
    """The text of a file shipped beside this module (e.g. ``"player.js"``)."""
    return resources.files("taskhier.viewer").joinpath(name).read_text(encoding="utf-8")


def _inline(text: str) -> str:
    """Script text that cannot close its ``<script>`` element early."""
    return text.replace("</", "<\\/")


def page(title: str, scripts: Sequence[str], data: Mapping[str, Any], styles: str = "") -> str:
    """The HTML text of a viewer: player shell, then `scripts` in order, with `data` inline
    (see the module docstring for the contract)."""
    blob = json.dumps(data, separators=(",", ":"), allow_nan=False)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{asset('player.css')}\n{styles}</style>",
        "</head><body>",
        f'<script type="application/json" id="{DATA_ID}">{_inline(blob)}</script>',
        f"<script>{_inline(asset('player.js'))}</script>",
        *(f"<script>{_inline(script)}</script>" for script in scripts),
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def write_page(
    out: str | Path,
    title: str,
    scripts: Sequence[str],
    data: Mapping[str, Any],
    styles: str = "",
) -> Path:
    """Write `page(...)` to `out` and return its path."""
    target = Path(out)
    target.write_text(page(title, scripts, data, styles), encoding="utf-8")
    return target
