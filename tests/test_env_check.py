"""`nudge check-env`: every shipped rule file keeps the contract; broken valuations get
located errors (a golden file)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import with_extras
from nudge_dsl.cli.app import app
from nudge_dsl.compiler import lower_file
from nudge_dsl.reports.env_check import check_environment

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden" / "check_env"
SHIPPED = sorted((ROOT / "rules").glob("*.pl")) + sorted(
    (ROOT / "examples" / "custom_env").glob("*.pl")
)
SHIPPED_PARAMS = with_extras(SHIPPED)
runner = CliRunner()


@pytest.mark.parametrize("path", SHIPPED_PARAMS)
def test_every_shipped_rule_file_keeps_the_contract(path: Path) -> None:
    report = check_environment(lower_file(str(path)), steps=64)
    assert report.ok, [r.problem for r in report.valuations if r.problem] + list(report.problems)
    assert all(row.low >= 0 and row.high <= 1 for row in report.valuations)


def test_broken_valuations_get_located_errors(monkeypatch) -> None:
    monkeypatch.chdir(GOLDEN)
    result = runner.invoke(app, ["check-env", "broken_valuations.pl"])
    assert result.exit_code == 1
    assert result.output == (GOLDEN / "broken_valuations.out").read_text(encoding="utf-8")


def test_a_rule_file_with_errors_is_reported_before_any_env_is_built(tmp_path: Path) -> None:
    path = tmp_path / "bad.pl"
    path.write_text(":- env meetingroom.\nnorth(X) :- nowhere(X).\n", encoding="utf-8")
    result = runner.invoke(app, ["check-env", str(path)])
    assert result.exit_code == 1 and "error[E101]" in result.output
    assert "Traceback" not in result.output


def test_an_env_that_cannot_reset_is_reported_not_raised(tmp_path: Path) -> None:
    corridor = ROOT / "examples" / "custom_env"
    path = tmp_path / "short.pl"
    path.write_text(
        f':- env "{corridor / "corridor.py"}:Corridor" with length = 2.\n'
        ":- type agent = [agent].\n"
        ":- action step_left(agent) = left.\n",
        encoding="utf-8",
    )
    result = runner.invoke(app, ["check-env", str(path)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "reset or step raised ValueError" in result.output
