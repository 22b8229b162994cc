"""`nudge eval` on a run of a tiny training: text table, JSON, checkpoints, bad input."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.reports.evaluation import evaluation_text
from nudge_dsl.training.evaluate import Evaluation, OptionUsage


def test_evaluation_text_is_a_fixed_table() -> None:
    result = Evaluation(
        200,
        0.95,
        0.8123,
        21.25,
        False,
        0.0312,
        0.4,
        (
            OptionUsage("to_target", 0.5, 4.5, 0.222, 0.9, 0.075, 0.0),
            OptionUsage("switch_floor", 0.0, float("nan"), float("nan")),
        ),
    )
    assert evaluation_text(result, "best") == (
        "200 episodes (sampled, checkpoint best)\n"
        "  success       95.0%\n"
        "  return        0.812 ± 0.031 (95% interval of the mean)\n"
        "  length        21.2 steps\n"
        "  meta entropy  0.400 nats per decision\n"
        "  option         share  length  ends/step    goal  timeout  learned\n"
        "  to_target      50.0%    4.50      0.222   90.0%     7.5%     0.0%\n"
        "  switch_floor    0.0%     n/a        n/a     n/a      n/a      n/a"
    )


def test_nudge_eval_reports_options_in_json(trained_run: Path) -> None:
    result = CliRunner().invoke(
        app, ["eval", str(trained_run), "--episodes", "8", "--format", "json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)  # strict JSON: undefined figures are null, not NaN
    assert data["episodes"] == 8 and 0.0 <= data["success_rate"] <= 1.0
    assert [o["name"] for o in data["options"]] == ["to_target", "to_elevator", "switch_floor"]
    assert abs(sum(o["share"] for o in data["options"]) - 1.0) < 1e-9
    for option in data["options"]:
        if option["share"]:
            assert option["mean_length"] >= 1.0 and 0 < option["termination_rate"] <= 1.0
            assert option["learned_rate"] is None  # every option has a goal: β never ends it
            ended = option["goal_rate"] + option["timeout_rate"]
            assert 0.0 <= ended <= 1.0


def test_nudge_eval_text_and_deterministic(trained_run: Path) -> None:
    runner = CliRunner()
    text = runner.invoke(
        app, ["eval", str(trained_run), "--episodes", "4", "--checkpoint", "latest"]
    )
    assert text.exit_code == 0 and "4 episodes (sampled, checkpoint latest)" in text.output
    greedy = runner.invoke(app, ["eval", str(trained_run), "--episodes", "4", "--deterministic"])
    assert greedy.exit_code == 0 and "(deterministic, checkpoint best)" in greedy.output


def test_nudge_eval_missing_checkpoint_says_which(trained_run: Path, tmp_path: Path) -> None:
    import shutil

    copy = tmp_path / "run"
    shutil.copytree(trained_run, copy)
    (copy / "checkpoints" / "best.pt").unlink()
    result = CliRunner().invoke(app, ["eval", str(copy)])
    assert result.exit_code == 1
    assert "no `best` checkpoint" in result.output and "--checkpoint latest" in result.output
