"""Plots of runs (the `plot` extra, matplotlib): learning curves with confidence bands over
seeds (thesis Figure 4.5), option-selection and termination heatmaps per floor (4.6, A.1),
option activity shares (4.7) and execution lengths (4.8).

The numbers behind each figure come from functions here that need no matplotlib
(`read_metrics`, `curve_bands`, `policy_on_grid`), so they can be tested on their own.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from nudge_dsl.environments import GridProbe
from nudge_dsl.errors import UserError
from nudge_dsl.runtime.factories import env_constructor_keywords
from nudge_dsl.training.session import Session

Z_95 = 1.96


class PlotError(UserError, RuntimeError):
    """A plot cannot be drawn; the message says what to install or which run lacks data."""


def pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")  # files only: no display needed
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotError(
            "plots need matplotlib, which is not installed: pip install 'nudge-dsl[plot]'"
        ) from None
    return plt


# --- data -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class RunMetrics:
    name: str  # the run directory's name
    label: str  # what groups seeds of one agent: rule file and meta policy
    columns: dict[str, np.ndarray]

    def series(self, column: str) -> np.ndarray:
        return self.columns.get(column, np.full(len(self.columns["steps"]), np.nan))


def read_metrics(directory: Path, label: str) -> RunMetrics:
    path = directory / "metrics.csv"
    if not path.is_file():
        raise PlotError(f"{directory}: no metrics.csv (has the run done an update yet?)")
    with path.open(encoding="utf-8", newline="") as handle:
        rows = [row for row in csv.DictReader(handle) if None not in row.values()]
    if not rows:
        raise PlotError(f"{path}: no complete rows yet")
    try:
        columns = {
            key: np.array([float(row[key]) if row[key] != "" else math.nan for row in rows])
            for key in rows[0]
        }
    except ValueError as error:
        raise PlotError(f"{path}: not a metrics file of `nudge train` ({error})") from None
    return RunMetrics(directory.name, label, columns)


def smooth(values: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over `window` points, ignoring NaN (updates with no finished episode);
    a window with no finished episode keeps the last mean, so long episodes leave no gaps."""
    out = np.empty_like(values)
    for i in range(len(values)):
        chunk = values[max(0, i - window + 1) : i + 1]
        chunk = chunk[~np.isnan(chunk)]
        out[i] = chunk.mean() if len(chunk) else (out[i - 1] if i else np.nan)
    return out


@dataclass(frozen=True)
class Band:
    label: str
    steps: np.ndarray
    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    seeds: int


def curve_bands(runs: list[RunMetrics], column: str = "success", window: int = 10) -> list[Band]:
    """Per label: the mean over seeds with a 95% interval, on the shortest run's steps."""
    bands = []
    for label in dict.fromkeys(run.label for run in runs):
        group = [run for run in runs if run.label == label]
        steps = min((run.columns["steps"] for run in group), key=lambda s: s[-1])  # all have it
        curves = np.stack(
            [
                np.interp(steps, run.columns["steps"], smooth(run.series(column), window))
                for run in group
            ]
        )
        mean = curves.mean(axis=0)
        spread = (
            Z_95 * curves.std(axis=0, ddof=1) / math.sqrt(len(group))
            if len(group) > 1
            else np.zeros_like(mean)
        )
        bands.append(Band(label, steps, mean, mean - spread, mean + spread, len(group)))
    return bands


@torch.no_grad()
def policy_on_grid(session: Session, probe: GridProbe) -> tuple[np.ndarray, np.ndarray | None]:
    """Meta choice probabilities (N, choices) and option terminations β (N, K) per cell."""
    agent = session.trainer.agent
    obs = torch.as_tensor(probe.observations)
    choices = agent.meta_log_probs(agent.meta_inputs(obs)).exp().numpy()
    if not agent.spec.options:
        return choices, None
    _, _, beta = agent.option_outputs(agent.features(obs))
    return choices, beta.numpy()


# --- figures --------------------------------------------------------------------------------


def _label_steps(axis) -> None:
    """Steps on the x axis as 250k or 1.5M, so long budgets' tick labels do not collide."""
    from matplotlib.ticker import FuncFormatter

    def label(x: float, _position) -> str:
        return f"{x / 1e6:g}M" if abs(x) >= 1e6 else f"{x / 1e3:g}k" if x else "0"

    axis.xaxis.set_major_formatter(FuncFormatter(label))
    axis.set_xlabel("environment steps")


def plot_learning_curves(runs: list[RunMetrics], path: Path) -> Path:
    plt = pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(11, 4))
    for axis, column, title in (
        (axes[0], "success", "success rate"),
        (axes[1], "return", "return"),
    ):
        for band in curve_bands(runs, column):
            seeds = f"{band.seeds} seed{'s' if band.seeds > 1 else ''}"
            (line,) = axis.plot(band.steps, band.mean, label=f"{band.label} ({seeds})")
            if band.seeds > 1:
                axis.fill_between(
                    band.steps, band.low, band.high, alpha=0.2, color=line.get_color()
                )
        _label_steps(axis)
        axis.set_title(title)
        axis.grid(alpha=0.3)
    axes[0].set_ylim(-0.02, 1.02)  # a curve at 1.0 stays visible above the frame
    handles, labels = axes[0].get_legend_handles_labels()
    rows = math.ceil(len(labels) / 3)
    figure.legend(handles, labels, loc="lower center", ncol=min(3, len(labels)), fontsize=8)
    figure.tight_layout(rect=(0, 0.05 + 0.05 * rows, 1, 1))
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_grid(
    probe: GridProbe, values: np.ndarray, names: list[str], title: str, path: Path
) -> Path:
    """One row per name, one column per panel: each free cell coloured by its value."""
    plt = pyplot()
    panels = len(probe.titles)
    figure, axes = plt.subplots(
        len(names), panels, figsize=(2.4 * panels + 1, 2.4 * len(names)), squeeze=False
    )
    image = None
    for row, name in enumerate(names):
        for panel in range(panels):
            grid = np.full(probe.walls[panel].shape, np.nan)
            here = probe.cells[:, 0] == panel
            grid[probe.cells[here, 1], probe.cells[here, 2]] = values[here, row]
            axis = axes[row, panel]
            axis.imshow(probe.walls[panel], cmap="Greys", vmin=0, vmax=1.6)
            image = axis.imshow(grid, cmap="viridis", vmin=0, vmax=1)
            for p, y, x, letter in probe.landmarks:
                if p == panel:
                    axis.text(x, y, letter, ha="center", va="center", color="red", weight="bold")
            axis.set_xticks([])
            axis.set_yticks([])
            if row == 0:
                axis.set_title(probe.titles[panel], fontsize=9)
            if panel == 0:
                axis.set_ylabel(name)
    figure.suptitle(title)
    figure.colorbar(image, ax=axes, shrink=0.8)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_option_series(
    run: RunMetrics, levels: list[list[str]], prefix: str, title: str, path: Path
) -> Path:
    """Activity shares (stacked, one panel per level: each adds up to 1), execution
    lengths (lines, log scale) or how often executions reached their goals (lines, `goal_`)
    of each option over training."""
    plt = pyplot()
    steps = run.columns["steps"]
    groups = levels if prefix == "share_" else [[name for names in levels for name in names]]
    figure, axes = plt.subplots(len(groups), 1, figsize=(8, 3.5 * len(groups)), squeeze=False)
    for axis, names in zip(axes[:, 0], groups, strict=True):
        series = [smooth(run.series(f"{prefix}{name}"), 10) for name in names]
        if prefix == "share_":
            axis.stackplot(steps, np.nan_to_num(np.stack(series)), labels=names, alpha=0.8)
            axis.set_ylim(0, 1)
        else:
            for name, values in zip(names, series, strict=True):
                axis.plot(steps, values, label=name)
            if prefix == "goal_":
                axis.set_ylim(0, 1.02)
            else:
                axis.set_yscale("log")
        _label_steps(axis)
        axis.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        axis.grid(alpha=0.3)
    axes[0, 0].set_title(f"{title}: {run.name}", fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def _has_goal(agent, option: str) -> bool:
    return any(o.name == option and o.has_goal for o in agent.spec.options)


def _with_sweeps(directories: list[Path], skipped: list[str]) -> list[tuple[Path, str | None]]:
    """Run directories, a sweep directory standing for its finished trials, labelled by
    variant so that its seeds draw one band."""
    from nudge_dsl.training.sweep import SWEEP_FILE, TRIALS_DIR, open_sweep

    found: list[tuple[Path, str | None]] = []
    for directory in directories:
        if not (directory / SWEEP_FILE).is_file():
            found.append((directory, None))
            continue
        _, records = open_sweep(directory, check_files=False)
        for record in records:
            if record.state == "done":
                found.append((directory / TRIALS_DIR / record.trial, record.variant))
            else:
                skipped.append(f"{record.trial}: {record.state}, not plotted")
    return found


def plot_runs(directories: list[Path], out: Path, checkpoint: str = "best", seed: int = 0):
    """Every figure for these runs into `out`; returns the files written and what was skipped."""
    from nudge_dsl.training.session import open_run

    pyplot()  # fail before any work when matplotlib is missing
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise PlotError(f"cannot write plots into {out}: {error.strerror}") from None
    runs, written, skipped = [], [], []
    for directory, label in _with_sweeps(directories, skipped):
        session = open_run(directory, checkpoint)
        label = label or f"{session.rule_file.stem} ({session.config.meta})"
        metrics = read_metrics(directory, label)
        runs.append(metrics)
        agent, name = session.trainer.agent, directory.name
        options = [o.name for o in agent.spec.options]
        levels = [
            [o.name for o in agent.spec.options if o.level == level]
            for level in range(agent.spec.depth)
        ]
        if options:
            shares = out / f"{name}-shares.png"
            written.append(plot_option_series(metrics, levels, "share_", "activity share", shares))
            lengths = out / f"{name}-lengths.png"
            title = "mean execution length (steps)"
            written.append(plot_option_series(metrics, levels, "length_", title, lengths))
            with_goals = [[o for o in names if f"goal_{o}" in metrics.columns] for names in levels]
            goal_levels = [[o for o in names if _has_goal(agent, o)] for names in with_goals]
            if any(goal_levels):
                reached = out / f"{name}-goals.png"
                title = "executions that reached their goal"
                levels_with = [names for names in goal_levels if names]
                written.append(plot_option_series(metrics, levels_with, "goal_", title, reached))
        make_probe = session.program.environment.probe
        if make_probe is None:
            env = session.program.environment.name
            skipped.append(f"{name}: environment `{env}` has no grid probe, so no heatmaps")
            continue
        info = session.program.environment
        probe = make_probe(env_constructor_keywords(info, session.env_keywords), seed)
        choices, betas = policy_on_grid(session, probe)
        kind = "option" if options else "action"
        written.append(
            plot_grid(
                probe,
                choices,
                list(agent.spec.choices),
                f"meta policy: probability of each {kind} ({name})",
                out / f"{name}-choices.png",
            )
        )
        learned = [i for i, o in enumerate(agent.spec.options) if not o.has_goal]
        if betas is not None and learned:  # an option with a goal never reads its β
            written.append(
                plot_grid(
                    probe,
                    betas[:, learned],
                    [options[i] for i in learned],
                    f"termination probability β ({name})",
                    out / f"{name}-terminations.png",
                )
            )
    written.insert(0, plot_learning_curves(runs, out / "learning-curves.png"))
    return written, skipped
