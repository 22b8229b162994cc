"""Commands that only read rule files never import torch or gymnasium: they start at once."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import MINIGRID_SKIP

ROOT = Path(__file__).resolve().parent.parent
PROBE = """
import sys
from nudge_dsl.cli.app import app
try:
    app(sys.argv[1:], prog_name="nudge")
except SystemExit as stop:
    code = stop.code or 0
heavy = sorted(m for m in ("torch", "gymnasium", "matplotlib") if m in sys.modules)
print("HEAVY:", ",".join(heavy), "EXIT:", code)
"""


@pytest.mark.parametrize(
    "args",
    [
        ["--help"],
        ["--version"],
        ["check", "rules/meetingroom.pl", "rules/fourrooms.pl", "rules/meetingroom_two_levels.pl"],
        ["lint", "rules/meetingroom_flat.pl", "--format", "json"],
        ["fmt", "--check", "rules/meetingroom.pl"],
        ["import-nudge", "examples/nudge_rulesets/meetingroom_flat", "--env", "meetingroom"],
        ["graph", "rules/meetingroom.pl", "--format", "mermaid"],
        ["train", "--help"],
    ],
    ids=lambda args: " ".join(args[:2]),
)
def test_reading_commands_import_neither_torch_nor_gymnasium(args: list[str]) -> None:
    assert heavy_modules(args) == ""


def test_checking_the_example_imports_only_what_its_own_files_import() -> None:
    """Binding checks import the files a rule file names: here an env class on gymnasium."""
    assert heavy_modules(["check", "examples/custom_env/corridor.pl"]) == "gymnasium"


def heavy_modules(args: list[str]) -> str:
    completed = subprocess.run(
        [sys.executable, "-c", PROBE, *args], cwd=ROOT, capture_output=True, text=True, check=False
    )
    last = completed.stdout.strip().splitlines()[-1]
    assert last.startswith("HEAVY:") and " EXIT: " in last, (last, completed.stderr)
    assert last.split("EXIT: ")[1] in ("0", "1"), completed.stdout
    return last.removeprefix("HEAVY: ").split(" EXIT:")[0].strip()


@MINIGRID_SKIP
def test_checking_a_gym_id_imports_gymnasium_but_not_torch() -> None:
    """A `gym("...")` env is made once to learn its actions; that needs gymnasium only."""
    assert heavy_modules(["check", "rules/minigrid_doorkey.pl"]) == "gymnasium"
