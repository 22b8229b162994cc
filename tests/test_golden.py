"""Golden rule files: each opens with the diagnostics `nudge lint` must report for it.

The header is a block of `% expect: LINE:COL: severity[CODE]: message` lines, or
`% expect: no diagnostics`. To rewrite the headers after a deliberate change, run
`NUDGE_BLESS=1 pytest tests/test_golden.py` and review the diff.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from nudge_dsl.checks import check_source
from nudge_dsl.source import SourceFile

GOLDEN = Path(__file__).parent / "golden"
PREFIX = "% expect: "
CLEAN = "no diagnostics"


def split_header(text: str) -> tuple[list[str], str]:
    lines = text.splitlines(keepends=True)
    header = [line for line in lines if line.startswith(PREFIX)]
    return [line[len(PREFIX) :].rstrip("\n") for line in header], "".join(lines[len(header) :])


def actual_expectations(path: Path, text: str) -> list[str]:
    result = check_source(SourceFile(str(path), text))
    prefix = f"{path}:"
    return [d.headline.removeprefix(prefix) for d in result.diagnostics] or [CLEAN]


def bless(path: Path) -> None:
    _, body = split_header(path.read_text())
    count = 1
    while True:  # the header shifts line numbers, so settle on its length first
        expected = actual_expectations(path, f"{PREFIX}\n" * count + body)
        if len(expected) == count:
            break
        count = len(expected)
    header = "".join(f"{PREFIX}{line}\n" for line in expected)
    expected = actual_expectations(path, header + body)
    path.write_text("".join(f"{PREFIX}{line}\n" for line in expected) + body)


@pytest.mark.parametrize("path", sorted(GOLDEN.glob("*.pl")), ids=lambda p: p.name)
def test_golden_diagnostics(path: Path) -> None:
    if os.environ.get("NUDGE_BLESS"):
        bless(path)
    expected, _ = split_header(path.read_text())
    assert expected, f"{path.name} has no `% expect:` header"
    assert actual_expectations(path, path.read_text()) == expected


def test_golden_corpus_covers_every_code() -> None:
    from nudge_dsl.diagnostics import CODES

    seen = set()
    for path in GOLDEN.glob("*.pl"):
        expected, _ = split_header(path.read_text())
        seen |= {line.split("[", 1)[1].split("]", 1)[0] for line in expected if "[" in line}
    # E006 concerns NUDGE files (test_nudge_import.py); E007 bytes a golden text cannot hold
    untested = set(CODES) - seen - {"E006", "E007"}  # (test_source.py, test_cli_dependability.py)
    assert not untested, f"no golden file shows {sorted(untested)}"
