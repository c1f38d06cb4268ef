"""`taskhier replay` as a subprocess: a record becomes one page; bad input is named."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.cli.helpers import refused, taskhier
from tests.viewer.conftest import play_tiny_match
from tests.viewer.test_page import REMOTE


@pytest.fixture(scope="module")
def tiny_match(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return play_tiny_match(tmp_path_factory.mktemp("match"))


def test_a_match_record_becomes_one_self_contained_page(
    tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    record, trace = tiny_match
    out = tmp_path / "match.html"
    done = taskhier("replay", str(record), "--trace", str(trace), "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert f"wrote {out}" in done.stdout
    text = out.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and "GameController/Player2" in text
    assert not REMOTE.search(text)


def test_help_explains_the_viewer() -> None:
    done = taskhier("replay", "--help")
    assert done.returncode == 0
    for words in ("self-contained", "--trace", "--checkpoint", "Home/End", "belief"):
        assert words in done.stdout


def test_bad_input_names_the_file_and_what_was_expected(
    tmp_path: Path, tiny_match: tuple[Path, Path]
) -> None:
    record, _ = tiny_match
    out = str(tmp_path / "m.html")
    refused("replay", str(tmp_path / "absent.jsonl"), "-o", out, says="absent.jsonl")
    other = tmp_path / "other.jsonl"
    other.write_text(json.dumps({"format": "someone-else"}) + "\n")
    refused(
        "replay",
        str(other),
        "-o",
        out,
        says="format 'someone-else' is not one replay knows (taskhier-match-record, "
        "taskhier-episode-record)",
    )
    noise = tmp_path / "noise.jsonl"
    noise.write_text("not json\n")
    refused("replay", str(noise), "-o", out, says="noise.jsonl: line 1 is not a JSON header")
    refused("replay", str(record), "-o", str(tmp_path / "m.png"), says="--output")
    refused(
        "replay", str(record), "--trace", str(tmp_path / "no.jsonl"), "-o", out, says="no.jsonl"
    )
    broken = tmp_path / "broken.jsonl"
    lines = record.read_text().splitlines()
    broken.write_text("\n".join([lines[0], '{"kind": "state", "t": 1}']) + "\n")
    refused("replay", str(broken), "-o", out, says="broken.jsonl:2: ball: missing")
    refused("replay", str(record), "--checkpoint", str(record), "-o", out, says="--checkpoint")
