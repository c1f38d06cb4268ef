"""The page writer: one self-contained HTML file with the player, the scripts and the data."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from taskhier.viewer.page import DATA_ID, asset, page, write_page

#: Any reference to another resource over the network.
REMOTE = re.compile(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", re.IGNORECASE)


def test_page_inlines_player_scripts_and_data_in_order() -> None:
    text = page("A & B", ["window.first = 1;", "window.second = 2;"], {"n": 3})
    assert "<title>A &amp; B</title>" in text
    assert asset("player.js").splitlines()[0] in text
    player = text.index("const Player")
    assert player < text.index("window.first") < text.index("window.second")
    blob = re.search(rf'id="{DATA_ID}">(.*?)</script>', text, re.S)
    assert blob is not None and json.loads(blob.group(1)) == {"n": 3}
    assert not REMOTE.search(text)


def test_script_and_data_text_cannot_close_their_element() -> None:
    text = page("t", ["var s = '</script><b>';"], {"s": "</script><i>"})
    assert text.count("</script>") == 3  # data, player.js, the one script
    blob = re.search(rf'id="{DATA_ID}">(.*?)</script>', text, re.S)
    assert blob is not None and json.loads(blob.group(1)) == {"s": "</script><i>"}


def test_data_that_a_browser_could_not_parse_is_refused() -> None:
    with pytest.raises(ValueError):
        page("t", [], {"x": float("nan")})


def test_write_page_writes_utf8(tmp_path: Path) -> None:
    out = write_page(tmp_path / "v.html", "ü", [], {"name": "Ä"})
    assert out.read_text(encoding="utf-8").count("ü") == 1
