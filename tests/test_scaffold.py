"""`nudge new`: the scaffolded files check, lint, format and train as they are."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

runner = CliRunner()


def run(*args) -> str:
    result = runner.invoke(app, [str(a) for a in args])
    assert result.exit_code == 0, result.output
    return result.output


def test_new_gives_files_that_check_lint_and_train(tmp_path: Path) -> None:
    out = run("new", "demo", "--env", "CartPole-v1", "--dir", tmp_path)
    assert "wrote" in out and "next: nudge check-env" in out
    rules, flat = tmp_path / "demo.pl", tmp_path / "demo_flat.pl"
    assert (tmp_path / "demo_valuations.py").is_file()
    assert run("check", rules, flat) == "2 files checked: no problems\n"
    assert run("lint", rules) == "1 file checked: no problems\n"
    assert run("lint", "--meta", "neural", flat) == "1 file checked: no problems\n"
    assert run("fmt", "--check", rules, flat) == "2 files already formatted\n"
    assert "the contract holds" in run("check-env", rules)
    for path, meta in ((rules, "logic"), (flat, "neural")):
        config = load(None, None, total_steps=1024, num_envs=8, meta=meta)
        rows = sessions.train(sessions.create(path, config, tmp_path / "runs"))
        assert rows[-1]["steps"] == 1024


def test_new_refuses_to_overwrite_and_names_a_bad_id(tmp_path: Path) -> None:
    run("new", "demo", "--env", "CartPole-v1", "--dir", tmp_path)
    again = runner.invoke(app, ["new", "demo", "--env", "CartPole-v1", "--dir", str(tmp_path)])
    assert again.exit_code == 1 and "already exist" in again.output
    bad = runner.invoke(app, ["new", "x", "--env", "CartPol-v1", "--dir", str(tmp_path)])
    assert bad.exit_code == 1 and "did you mean `CartPole-v1`" in bad.output


def test_new_on_a_minigrid_id_uses_the_object_view(tmp_path: Path) -> None:
    pytest.importorskip("minigrid")
    run("new", "grid", "--env", "MiniGrid-DoorKey-6x6-v0", "--dir", tmp_path)
    text = (tmp_path / "grid.pl").read_text(encoding="utf-8")
    assert 'features = "nudge_dsl.envs.minigrid:ObjectView"' in text
    assert "toggle(X) :-" in text  # MiniGrid's own action names
    assert run("lint", tmp_path / "grid.pl") == "1 file checked: no problems\n"
