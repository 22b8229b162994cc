"""`nudge play --explain` and `nudge distill` on the run of a tiny training."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.reports.episode import episode
from nudge_dsl.training import session as sessions

ROOT = Path(__file__).resolve().parent.parent


def test_episode_frames_follow_the_options(trained_run: Path) -> None:
    run = sessions.open_run(trained_run, "latest")
    frames = list(episode(run, seed=2, explain_decisions=True))
    assert frames[0].decided and 1 <= len(frames) <= 100
    assert [f.step for f in frames] == list(range(len(frames)))
    for before, frame in itertools.pairwise(frames):
        if not frame.decided:  # an option runs on until its terminator stops it
            assert frame.choice == before.choice
    for frame in (f for f in frames if f.decided):
        assert abs(sum(p for _, p in frame.probabilities) - 1) < 1e-5
        assert {e.atom for e in frame.explanations} == {
            "to_target(agent)",
            "to_elevator(agent)",
            "switch_floor(agent)",
        }
    assert all(f.picture.startswith("MeetingRoom") for f in frames)


def test_same_seed_same_episode(trained_run: Path) -> None:
    run = sessions.open_run(trained_run, "latest")
    import torch

    torch.manual_seed(0)
    first = [(f.choice, f.action) for f in episode(run, seed=5)]
    torch.manual_seed(0)
    assert first == [(f.choice, f.action) for f in episode(run, seed=5)]


def test_nudge_play_explain(trained_run: Path) -> None:
    result = CliRunner().invoke(app, ["play", str(trained_run), "--seed", "1", "--explain"])
    assert result.exit_code == 0, result.output
    assert "meta decision: to_target" in result.output
    assert "to_elevator(agent) " in result.output and " ← " in result.output
    assert "step 0: option " in result.output and "episode over after" in result.output
    assert " ended after " in result.output


def test_nudge_distill_reports_agreement(trained_run: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(
        app,
        ["distill", str(trained_run), "--min-weight", "0", "--episodes", "6", "--format", "json"],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    # every rule kept and crisp valuations: the crisp program picks what the rules pick
    assert data["kept_rules"] == data["total_rules"] == 4 and data["decisions"] > 0
    assert 0.0 <= data["agreement"] <= 1.0 and 0.0 <= data["distilled_success_rate"] <= 1.0
    text = runner.invoke(app, ["distill", str(trained_run), "--min-weight", "1", "--episodes", "4"])
    assert text.exit_code == 0 and "pruned program: 0 of 4 rules" in text.output
    assert "100.0% with no kept rule firing" in text.output


def test_play_keeps_an_envs_ansi_colours_on_a_terminal(tmp_path: Path) -> None:
    import os
    import pty
    import subprocess
    import sys

    from nudge_dsl.training.config import load

    config = load(None, None, total_steps=512, num_envs=8)
    run = sessions.create(ROOT / "examples" / "custom_env" / "corridor.pl", config, tmp_path)
    sessions.train(run)
    command = [sys.executable, "-m", "nudge_dsl.cli", "play", str(run.directory)]
    piped = subprocess.run(command, capture_output=True, text=True, check=True)
    assert "\x1b[" not in piped.stdout and "A" in piped.stdout  # stripped when piped
    leader, follower = pty.openpty()
    with subprocess.Popen(command, stdout=follower, stderr=subprocess.DEVNULL) as process:
        os.close(follower)
        seen = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal closes with the process
                break
            if not chunk:
                break
            seen += chunk
        process.wait()
    os.close(leader)
    assert process.returncode == 0
    assert b"\x1b[1;32mA\x1b[0m" in seen  # kept on a terminal
    forced = CliRunner().invoke(app, ["play", str(run.directory), "--color"], color=True)
    assert "\x1b[1;32mA" in forced.output
