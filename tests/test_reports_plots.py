"""Plots: the numbers behind them, the MeetingRoom grid probe, and the PNGs of a tiny run."""

from __future__ import annotations

import builtins
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from nudge_dsl.cli.app import app
from nudge_dsl.envs.meetingroom import ENVIRONMENT
from nudge_dsl.reports import plots
from nudge_dsl.training import session as sessions

PNG = b"\x89PNG\r\n\x1a\n"
KEYWORDS = {"n_buildings": 1, "n_floors": 4, "max_steps": 100}


def metrics(label: str, success: list[float]) -> plots.RunMetrics:
    steps = np.arange(1, len(success) + 1) * 512.0
    return plots.RunMetrics(label, label, {"steps": steps, "success": np.array(success)})


def test_curve_bands_are_mean_and_95_interval_over_seeds() -> None:
    runs = [
        metrics("a", [0.0, 0.5, 1.0]),
        metrics("a", [0.2, 0.7, 1.0]),
        metrics("b", [0.1, 0.1, 0.1]),
    ]
    a, b = plots.curve_bands(runs, window=1)
    np.testing.assert_allclose(a.mean, [0.1, 0.6, 1.0])
    half = (
        1.96 * np.array([np.std([0.0, 0.2], ddof=1), np.std([0.5, 0.7], ddof=1), 0.0]) / np.sqrt(2)
    )
    np.testing.assert_allclose(a.high - a.mean, half)
    assert a.seeds == 2 and b.seeds == 1 and np.array_equal(b.low, b.high)


def test_smoothing_ignores_updates_without_episodes() -> None:
    np.testing.assert_allclose(plots.smooth(np.array([1.0, np.nan, 3.0]), 2), [1.0, 1.0, 3.0])
    # a stretch with no finished episode keeps the last mean; before any, there is none
    values = np.array([np.nan, 0.0, np.nan, np.nan, np.nan, 1.0])
    np.testing.assert_allclose(plots.smooth(values, 2), [np.nan, 0.0, 0.0, 0.0, 0.0, 1.0])


def test_meetingroom_probe_puts_the_agent_on_every_free_cell() -> None:
    probe = ENVIRONMENT.probe(KEYWORDS, 0)
    assert probe.walls.shape == (4, 11, 11) and len(probe.titles) == 4
    assert len(probe.cells) == int((~probe.walls).sum())
    panel, y, x = probe.cells.T
    assert not probe.walls[panel, y, x].any()
    np.testing.assert_array_equal(probe.observations[:, 8], panel)  # the floor field
    target = probe.observations[:, 0:4] + np.stack([np.zeros_like(x), panel, x, y], axis=1)
    assert len(np.unique(target, axis=0)) == 1  # target − position: one target for all cells
    assert {letter for *_, letter in probe.landmarks} == {"E", "T", "D"}


def test_policy_on_grid_gives_distributions_and_betas(trained_run: Path) -> None:
    run = sessions.open_run(trained_run, "latest")
    probe = ENVIRONMENT.probe(KEYWORDS, 1)
    choices, betas = plots.policy_on_grid(run, probe)
    assert choices.shape == (len(probe.cells), 3) and betas.shape == (len(probe.cells), 3)
    np.testing.assert_allclose(choices.sum(axis=1), 1.0, atol=1e-5)
    assert ((betas > 0) & (betas < 1)).all()


def test_nudge_plot_writes_every_figure(trained_run: Path, tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["plot", str(trained_run), "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    names = sorted(p.name.replace(trained_run.name, "RUN") for p in tmp_path.glob("*.png"))
    assert names == [
        "RUN-choices.png",
        "RUN-goals.png",
        "RUN-lengths.png",
        "RUN-shares.png",
        "learning-curves.png",
    ]
    assert all(p.read_bytes().startswith(PNG) for p in tmp_path.glob("*.png"))


def test_nudge_plot_without_matplotlib_says_what_to_install(
    trained_run: Path, tmp_path: Path, monkeypatch
) -> None:
    real_import = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name.startswith("matplotlib"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    result = CliRunner().invoke(app, ["plot", str(trained_run), "-o", str(tmp_path)])
    assert result.exit_code == 1
    assert "pip install 'nudge-dsl[plot]'" in result.output and not list(tmp_path.glob("*.png"))


def test_plot_of_a_missing_metrics_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(plots.PlotError, match=r"no metrics\.csv"):
        plots.read_metrics(tmp_path, "x")
