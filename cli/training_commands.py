"""Commands that train: `train` (and `--resume`) and `pretrain`."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from nudge_dsl.training.config import PRESETS

from .base import RuleFile, Threads, command, seed_option, user_errors


class MetaKind(str, Enum):
    logic = "logic"
    neural = "neural"


Preset = Enum("Preset", {name: name for name in PRESETS}, type=str)


class VectorKind(str, Enum):
    sync = "sync"
    async_ = "async"


@command(example="nudge train rules/meetingroom.pl --steps 300000 --envs 32 --seed 1")
def train(
    file: Annotated[
        Path | None,
        typer.Argument(
            exists=True, dir_okay=False, readable=True, metavar="FILE", help="The rule file."
        ),
    ] = None,
    steps: Annotated[
        int | None, typer.Option(min=1, metavar="N", help="Environment steps in all.")
    ] = None,
    envs: Annotated[int | None, typer.Option(min=1, metavar="N", help="Parallel environments.")] = (
        None
    ),
    seed: Annotated[int | None, seed_option("Random seed.")] = None,
    threads: Threads = None,
    device: Annotated[
        str, typer.Option(help="`cpu` (or `auto`, which is the CPU: CUDA training is not built).")
    ] = "cpu",
    out: Annotated[
        Path | None, typer.Option(metavar="DIR", help="Folder for run directories [runs].")
    ] = None,
    config: Annotated[
        Path | None,
        typer.Option(exists=True, dir_okay=False, metavar="FILE", help="A TOML config file."),
    ] = None,
    meta: Annotated[
        MetaKind | None, typer.Option(help="`logic`, or `neural` for the neural baselines.")
    ] = None,
    setting: Annotated[
        list[str] | None,
        typer.Option("--set", metavar="KEY=VALUE", help="Override one setting: `option.clip=0.2`."),
    ] = None,
    preset: Annotated[
        Preset | None,
        typer.Option(help="A named schedule under --config and --set: `fast`, or `thesis`."),
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option(file_okay=False, metavar="RUN_DIR", help="Continue this run directory."),
    ] = None,
    eval_episodes: Annotated[
        int,
        typer.Option(min=0, metavar="N", help="Evaluate on this many fresh episodes at the end."),
    ] = 0,
    vector: Annotated[
        VectorKind | None,
        typer.Option(
            help="`async`: a worker process per env (the default for Atari ids); `sync`: all "
            "in this process (elsewhere the default). Same results either way."
        ),
    ] = None,
) -> None:
    """Train the agent a rule file declares with option-PPO; print the learned rules.

    A run directory keeps the resolved config, the rule file, metrics.csv and the
    latest checkpoint (every 10 updates and every 30 s) and the best (by evaluation on
    fresh episodes, within 5% of the training steps); `--resume RUN_DIR` continues from
    the latest.
    The rules printed, like every command that reads the run, are the best checkpoint's.
    """
    from nudge_dsl.reports.learned import run_rules
    from nudge_dsl.training import config as configuration
    from nudge_dsl.training import session as sessions

    if (file is None) == (resume is None):
        raise typer.BadParameter("give a rule file, or --resume RUN_DIR (not both)")
    if device not in ("auto", "cpu"):
        raise typer.BadParameter(
            f"`{device}`: training runs on the CPU only for now; use --device cpu",
            param_hint="--device",
        )
    with user_errors():
        stepping = {"vector": vector.value} if vector else {}
        if resume is not None:
            if preset is not None:
                raise typer.BadParameter(
                    "a run resumes with its own settings (config.toml)", param_hint="--preset"
                )
            if vector is not None:
                raise typer.BadParameter(
                    "a run resumes in its own vector mode (config.toml's [environment]): "
                    "an env with saved state would start fresh episodes in the other",
                    param_hint="--vector",
                )
            run = sessions.resume(resume, steps, threads)
        else:
            overrides = dict(_split_setting(item) for item in setting or [])
            chosen = configuration.load(
                config,
                overrides,
                preset.value if preset else None,
                total_steps=steps,
                num_envs=envs,
                seed=seed,
                threads=threads,
                device="cpu",
                meta=meta.value if meta else None,
            )
            table = configuration.environment_table(config) | stepping
            run = sessions.create(file, chosen, out, table)
        typer.echo(f"run directory: {run.directory.resolve()}")
        per_update = run.config.rollout_length * run.config.num_envs
        planned = run.config.updates * per_update
        if planned != run.config.total_steps:
            typer.echo(
                f"note: training {run.config.updates:,} updates of {per_update:,} steps "
                f"= {planned:,} steps (asked for {run.config.total_steps:,})"
            )
        try:
            plan = sessions.evaluation_plan(run)
            typer.echo(plan.note)
            if plan.warning:
                typer.echo(plan.warning, err=True)
            with _progress(run.trainer.steps, planned) as show:
                sessions.train(run, show)
        finally:
            run.close()
        typer.echo(str(run.timing))
        best = sessions.open_run(run.directory, "best", run.config.threads)  # what commands read
        success, returned = run.best
        if plan.evaluates:
            typer.echo(
                f"best checkpoint: {best.trainer.steps:,} steps, success {success:.1%} and "
                f"return {returned:.3f} over {plan.episodes} evaluation episodes"
            )
        else:
            typer.echo(f"best checkpoint: the last weights, {best.trainer.steps:,} steps")
        if run.config.meta == "logic":
            typer.echo(run_rules(best))
        if eval_episodes:
            typer.echo(f"evaluation (best): {sessions.evaluate_run(best, eval_episodes)}")
            greedy = sessions.evaluate_run(best, eval_episodes, greedy=True)
            typer.echo(f"evaluation (best): {greedy}")
    typer.echo(f"run directory: {run.directory.resolve()}")


def _split_setting(item: str) -> tuple[str, str]:
    key, equals, value = item.partition("=")
    if not equals:
        raise typer.BadParameter(f"`{item}` is not `key=value`", param_hint="--set")
    return key.strip(), value.strip()


def status_text(row: dict) -> str:
    """One update's figures; `–` where no episode has ended yet. Per option: its mean
    execution length, and the share reaching its goal where it has one (`to_door=9.1/95%`)."""
    lengths = " ".join(
        f"{k[7:]}={v:.1f}{_goal_share(row.get('goal_' + k[7:], math.nan))}"
        for k, v in row.items()
        if k.startswith("length_") and v == v
    )
    evaluation = row.get("evaluation_s", 0.0)
    spent = f" (+{evaluation:.0f} s evaluating)" if evaluation >= 0.5 else ""
    figures = (
        f"{row['steps_per_s']:,.0f} steps/s{spent}  return {_figure(row['return'], '{:.2f}')}  "
        f"success {_figure(row['success'], '{:.0%}')}"
    )
    return f"{figures}  {lengths}".rstrip()


def _goal_share(value: float) -> str:
    return "" if math.isnan(value) else f"/{value:.0%}"


def _figure(value: float, pattern: str) -> str:
    return "–" if math.isnan(value) else pattern.format(value)


@contextmanager
def _progress(done: int, total: int) -> Iterator[Callable[[dict], None]]:
    """A live bar on a terminal; elsewhere (a log, a pipe) a whole line every 10 s."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    console = Console()
    if not console.is_terminal:
        last = [0.0]

        def log(row: dict) -> None:
            now = time.monotonic()
            if now - last[0] >= 10 or row["steps"] >= total:
                last[0] = now
                typer.echo(f"{row['steps']:,}/{total:,} steps  {status_text(row)}")

        yield log
        return
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed:,.0f}/{task.total:,.0f} steps"),
        TextColumn("{task.fields[status]}"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task("training", total=total, completed=done, status="")
        yield lambda row: progress.update(task, completed=row["steps"], status=status_text(row))


@command(example="nudge pretrain rules/meetingroom.pl --option to_target -o to_target.pt")
def pretrain(
    file: RuleFile,
    option: Annotated[str, typer.Option(help="The option to pretrain.")],
    goal: Annotated[
        str | None,
        typer.Option(
            help="The env's `goal` keyword as the sub-task (MeetingRoom); without it, the "
            "option's `until` goal in the env as the rule file declares it."
        ),
    ] = None,
    steps: Annotated[int, typer.Option(min=1, metavar="N", help="Environment steps.")] = 300_000,
    floors: Annotated[
        int | None,
        typer.Option(
            min=1, metavar="N", help="Floors in the sub-task world, for envs with floors [1]."
        ),
    ] = None,
    seed: Annotated[int, seed_option("Random seed.")] = 0,
    threads: Threads = None,
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="FILE", help="Checkpoint to write.")
    ] = Path("pretrained/option.pt"),
) -> None:
    """Train one option alone on its sub-task and save a checkpoint for `checkpoint = ...`."""
    from nudge_dsl.training import pretraining

    with user_errors():
        result = pretraining.pretrain(
            file, option, goal, steps, floors, seed, output.resolve(), threads or 1
        )
    typer.echo(result)
