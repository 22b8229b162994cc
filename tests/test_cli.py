from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from nudge_dsl.cli.app import app

ROOT = Path(__file__).resolve().parent.parent
FOUR = ROOT / "tests" / "golden" / "four_mistakes.pl"
runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, [str(a) for a in args])


def test_help_lists_every_command_and_each_has_an_example() -> None:
    result = run("--help")
    assert result.exit_code == 0
    commands = ["check", "lint", "fmt", "import-nudge"]
    for command in commands:
        assert command in result.output
        assert "Example: nudge " in run(command, "--help").output


def test_check_shipped_rules_prints_only_a_summary() -> None:
    result = run("check", ROOT / "rules" / "meetingroom.pl")
    assert (result.exit_code, result.output) == (0, "1 file checked: no problems\n")
    result = run("lint", ROOT / "rules" / "meetingroom_flat.pl")
    assert (result.exit_code, result.output) == (0, "1 file checked: no problems\n")


def test_four_mistakes_text_and_json_agree() -> None:
    text = run("check", FOUR)
    assert text.exit_code == 1
    headlines = [line for line in text.output.splitlines() if ": error[" in line]
    assert len(headlines) == 4
    assert text.output.count("^") >= 4 and "Traceback" not in text.output
    assert text.output.splitlines()[-1] == "1 file checked: 4 errors"
    as_json = run("check", FOUR, "--format", "json")
    assert as_json.exit_code == 1
    payload = json.loads(as_json.output)
    assert payload["errors"] == 4
    rebuilt = [
        f"{d['path']}:{d['line']}:{d['column']}: {d['severity']}[{d['code']}]: {d['message']}"
        for d in payload["diagnostics"]
    ]
    assert rebuilt == headlines


def test_caret_rendering_is_exact() -> None:
    output = run("check", FOUR).output
    assert (
        f"{FOUR}:14:17: error[E101]: undefined predicate `on_targt_floor/1`\n"
        "14 | to_target(X) :- on_targt_floor(X).\n"
        "   |                 ^^^^^^^^^^^^^^\n"
        "   = hint: did you mean `on_target_floor`?\n"
    ) in output


def test_check_hides_warnings_that_lint_shows() -> None:
    unused = ROOT / "tests" / "golden" / "unused.pl"
    assert run("check", unused).exit_code == 0
    assert run("lint", unused).exit_code == 1


def test_usage_errors_exit_2() -> None:
    assert run("check", "does-not-exist.pl").exit_code == 2
    assert run("check", "--format", "xml", FOUR).exit_code == 2
    assert run("frobnicate").exit_code == 2


def test_fmt_check_and_write(tmp_path: Path) -> None:
    messy = tmp_path / "messy.pl"
    messy.write_text("a(X):-b(X).\n")
    assert run("fmt", "--check", messy).exit_code == 1
    assert run("fmt", messy).output == "a(X) :- b(X).\n"
    assert run("fmt", "--write", messy).exit_code == 0
    assert messy.read_text() == "a(X) :- b(X).\n"
    assert run("fmt", "--check", messy).exit_code == 0
    broken = tmp_path / "broken.pl"
    broken.write_text("a(X) :- b(X)")
    result = run("fmt", broken)
    assert result.exit_code == 1 and "E004" in result.output


def test_fmt_check_passes_on_shipped_rules() -> None:
    result = run("fmt", "--check", *sorted((ROOT / "rules").glob("*.pl")))
    assert result.exit_code == 0, result.output


def test_import_nudge_then_lint(tmp_path: Path) -> None:
    out = tmp_path / "flat.pl"
    ruleset = ROOT / "examples" / "nudge_rulesets" / "meetingroom_flat"
    assert run("import-nudge", ruleset, "--env", "meetingroom", "-o", out).exit_code == 0
    lint = run("lint", out)
    assert lint.exit_code == 1 and lint.output.count("error[E103]") == 12
    assert run("import-nudge", ruleset, "--env", "nowhere").exit_code == 2


@pytest.mark.parametrize("text", ["\x00\xff", "a :- b(", ":- env", "/*", '"', "a. b. c :- "])
def test_bad_input_never_shows_a_traceback(tmp_path: Path, text: str) -> None:
    path = tmp_path / "bad.pl"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    for command in ("check", "lint", "fmt"):
        result = run(command, path)
        assert result.exit_code == 1, result.output
        assert result.exception is None or isinstance(result.exception, SystemExit)


def test_console_script_is_installed() -> None:
    completed = subprocess.run(
        [sys.executable, "-m", "nudge_dsl.cli", "check", str(FOUR)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert completed.returncode == 1 and "Traceback" not in completed.stderr
    assert "4 errors" in completed.stdout


def test_compile_prints_the_cost_report_then_compiles() -> None:
    result = run("compile", ROOT / "rules" / "meetingroom.pl", "--stats")
    assert result.exit_code == 0
    assert result.output.startswith("cost of ")
    assert "activations:" in result.output
    assert result.output.splitlines()[-1].startswith("compiled ")


def test_compile_estimates_nsfr_mode_with_its_own_tensors(tmp_path: Path) -> None:
    names = ", ".join(f"e{i}" for i in range(300))
    (tmp_path / "vals.py").write_text(
        "def close(obs, p, e):\n    return obs[:, e]\ndef alive(obs, e):\n    return obs[:, e]\n"
    )
    path = tmp_path / "enemies.pl"
    path.write_text(
        f":- type player = [p1].\n:- type enemy = [{names}].\n"
        ':- valuation close(player, enemy) = "vals.py".\n:- valuation alive(enemy) = "vals.py".\n'
        "danger(P) :- close(P, E), alive(E).\nflee(P) :- danger(P).\n"
    )

    def estimated(semantics: str) -> str:
        result = run("compile", path, "--stats", "--semantics", semantics)
        assert result.exit_code == 0, result.output
        assert f"({semantics} semantics)" in result.output
        return next(line for line in result.output.splitlines() if line.startswith("activations"))

    assert estimated("nsfr") != estimated("default")
    budget = run("compile", path, "--semantics", "nsfr", "--max-memory", "20MiB")
    assert budget.exit_code == 1 and "over the budget of 20.0 MiB" in budget.output


def test_compile_refuses_a_program_over_budget() -> None:
    result = run("compile", ROOT / "rules" / "meetingroom.pl", "--max-memory", "1KiB")
    assert result.exit_code == 1
    assert "over the budget of 1.0 KiB" in result.output
    assert "meetingroom.pl:33:1: to_target(X) :- on_target_floor(X)." in result.output
    assert run("compile", ROOT / "rules" / "meetingroom.pl", "--max-memory", "lots").exit_code == 2


def test_compile_reports_diagnostics_for_a_bad_file() -> None:
    result = run("compile", FOUR)
    assert result.exit_code == 1 and "4 errors" in result.output
