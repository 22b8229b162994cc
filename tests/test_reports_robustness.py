"""Reading run directories robustly: the right rule file, companion files, and one-line
errors for bad input (found by review; each case once printed a traceback or was wrong)."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.reports import plots
from nudge_dsl.training import losses
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


def copy_of(run: Path, tmp_path: Path) -> Path:
    copy = tmp_path / run.name
    shutil.copytree(run, copy)
    return copy


def fails_cleanly(args: list[str], *phrases: str) -> str:
    result = runner.invoke(app, args)
    assert result.exit_code in (1, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    for phrase in phrases:
        assert phrase in result.output, result.output
    return result.output


def test_an_extra_rule_file_in_the_run_does_not_change_the_program(
    trained_run: Path, tmp_path: Path
) -> None:
    run = copy_of(trained_run, tmp_path)
    before = runner.invoke(app, ["rules", str(run)]).output
    (run / "a_learned.pl").write_text(before)  # sorts before meetingroom.pl
    assert runner.invoke(app, ["rules", str(run)]).output == before


def test_files_a_rule_file_binds_travel_with_the_run(tmp_path: Path) -> None:
    source = tmp_path / "custom"
    shutil.copytree(ROOT / "examples" / "custom_env", source)
    config = load(None, None, total_steps=512, num_envs=4)
    run = sessions.create(source / "corridor.pl", config, tmp_path / "runs")
    sessions.train(run)
    assert {"corridor.py", "valuations.py"} <= {p.name for p in run.directory.iterdir()}
    shutil.rmtree(source)  # the run must not need the original folder
    result = runner.invoke(app, ["rules", str(run.directory)])
    assert result.exit_code == 0 and "step_left(X) :- goal_left(X)." in result.output
    tree = runner.invoke(app, ["graph", str(run.directory), "--format", "tree"])
    assert "valuations.py:goal_left" in tree.output


def test_bad_input_to_the_reading_commands_is_one_line(trained_run: Path, tmp_path: Path) -> None:
    fails_cleanly(["eval", str(trained_run), "--seed", "-1"], "--seed")
    fails_cleanly(
        ["graph", str(trained_run), "-o", str(tmp_path / "missing" / "g.dot")], "cannot write"
    )
    blocker = tmp_path / "file"
    blocker.write_text("")
    fails_cleanly(["plot", str(trained_run), "-o", str(blocker)], "cannot write plots into")
    broken = copy_of(trained_run, tmp_path / "broken")
    (broken / "config.toml").write_text("epochs = [")
    fails_cleanly(["eval", str(broken)], "config.toml: not valid TOML")
    unknown = copy_of(trained_run, tmp_path / "unknown")
    (unknown / "config.toml").write_text('epochz = 6\n[run]\nrule_file = "meetingroom.pl"\n')
    fails_cleanly(["rules", str(unknown)], "epochz")
    edited = copy_of(trained_run, tmp_path / "edited")
    rule_file = edited / "meetingroom.pl"
    rule_file.write_text(rule_file.read_text() + "to_target(X) :- in_elevator(X).\n")
    fails_cleanly(["rules", str(edited)], "size mismatch", "was the rule file edited")
    floors = copy_of(trained_run, tmp_path / "floors")
    config = floors / "config.toml"
    config.write_text(config.read_text().replace("n_floors = 4", "n_floors = 0"))
    fails_cleanly(["eval", str(floors)], "refused", "n_floors")


def test_a_half_written_metrics_row_is_skipped(trained_run: Path, tmp_path: Path) -> None:
    run = copy_of(trained_run, tmp_path)
    with (run / "metrics.csv").open("a") as handle:
        handle.write("5,2560,100")  # a kill in the middle of a row
    metrics = plots.read_metrics(run, "x")
    assert len(metrics.columns["steps"]) == 4


def test_bands_stop_where_the_shortest_run_stops() -> None:
    long = plots.RunMetrics("a", "x", {"steps": np.arange(1, 9) * 256.0, "success": np.ones(8)})
    short = plots.RunMetrics("b", "x", {"steps": np.arange(1, 5) * 512.0, "success": np.ones(4)})
    (band,) = plots.curve_bands([long, short], window=1)
    assert band.steps[-1] == 2048.0


def test_entropy_ignores_impossible_choices_with_finite_gradients() -> None:
    log_probs = torch.tensor([[0.0, -torch.inf]], requires_grad=True)
    value = losses.entropy(log_probs)
    value.sum().backward()
    assert value.item() == 0.0 and torch.isfinite(log_probs.grad).all()


def test_tensorboard_has_no_duplicates_after_resume(tmp_path: Path) -> None:
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    config = load(None, None, total_steps=2048, num_envs=16, checkpoint_every=2)
    run = sessions.create(ROOT / "rules" / "meetingroom.pl", config, tmp_path)

    class Killed(Exception):
        pass

    def kill_after_three(row: dict) -> None:
        if row["update"] == 3:  # latest.pt holds update 2: update 3 is logged, then lost
            raise Killed

    with pytest.raises(Killed):
        sessions.train(run, kill_after_three)
    time.sleep(1.1)  # event files are named by the second they open and read in name order
    sessions.train(sessions.resume(run.directory))
    events = EventAccumulator(str(run.directory / "tensorboard"))
    events.Reload()
    steps = [e.step for e in events.Scalars("meta_entropy")]
    assert steps == [512, 1024, 1536, 2048]
