"""`nudge sweep`: run a sweep file's trials (on Ray, or one after another), resume a sweep
directory, or report it."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from .base import command, fail, user_errors


class Backend(str, Enum):
    ray = "ray"
    serial = "serial"


class ReportFormat(str, Enum):
    text = "text"
    csv = "csv"
    json = "json"
    markdown = "markdown"


@command(example="nudge sweep benchmarks/sweeps/equal_budget.toml --out sweeps")
def sweep(
    target: Annotated[
        str | None,
        typer.Argument(
            metavar="SWEEP.toml | report DIR",
            help="A sweep file to run, or `report` and a sweep directory to summarise.",
            show_default=False,
        ),
    ] = None,
    directory: Annotated[
        Path | None, typer.Argument(metavar="[DIR]", help="With `report`: the sweep directory.")
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option(metavar="DIR", help="Re-run this sweep's unfinished or failed trials."),
    ] = None,
    backend: Annotated[
        Backend, typer.Option(help="`ray` (the [ray] extra) or `serial`, one after another.")
    ] = Backend.ray,
    address: Annotated[
        str | None,
        typer.Option(help="A Ray cluster to join (`ray://host:10001`, `auto`); default: local."),
    ] = None,
    cpus_per_trial: Annotated[
        float, typer.Option(min=0.1, help="CPUs Ray reserves for each trial.")
    ] = 1.0,
    out: Annotated[Path, typer.Option(metavar="DIR", help="Folder for sweep directories.")] = Path(
        "sweeps"
    ),
    output_format: Annotated[
        ReportFormat, typer.Option("--format", help="With `report`: the table's format.")
    ] = ReportFormat.text,
) -> None:
    """Run every trial of a sweep file (rule files × settings × seeds) as ordinary run
    directories, on Ray or one after another; `nudge sweep report DIR` prints a table per
    variant. Each trial resumes with `nudge train --resume`, the sweep with `--resume DIR`.
    """
    if target == "report":
        if directory is None:
            raise typer.BadParameter("give the sweep directory: nudge sweep report DIR")
        _report(directory, output_format)
        return
    if (target is None) == (resume is None):
        raise typer.BadParameter("give a sweep file, or --resume DIR (not both)")
    if directory is not None:
        raise typer.BadParameter(f"unexpected argument `{directory}`")
    from nudge_dsl.training.sweep import create_sweep, run_sweep

    with user_errors():
        if resume is None:
            path = Path(target)
            if not path.is_file():
                fail(f"no sweep file {path}")
            sweep_dir = create_sweep(path, out)
        else:
            sweep_dir = resume
        typer.echo(f"sweep directory: {sweep_dir.resolve()}")
        try:
            records = run_sweep(sweep_dir, backend.value, address, cpus_per_trial, on_change=_show)
        except KeyboardInterrupt:
            fail(f"stopped; the trials keep their checkpoints: nudge sweep --resume {sweep_dir}")
    failed = [r for r in records if r.state != "done"]
    typer.echo(f"{len(records) - len(failed)} of {len(records)} trials done: {sweep_dir}")
    if failed:
        typer.echo(f"re-run the others with: nudge sweep --resume {sweep_dir}", err=True)
    raise typer.Exit(1 if failed else 0)


def _show(record) -> None:
    detail = f": {record.error}" if record.error else ""
    if record.state == "done" and record.success == record.success:  # NaN: not evaluated
        detail = f": success {record.success:.1%}, return {record.mean_return:.3f}"
    typer.echo(f"{record.trial} {record.state}{detail}")


def _report(directory: Path, output_format: ReportFormat) -> None:
    from nudge_dsl.reports import sweep_report

    with user_errors():
        rows = sweep_report.summarise(directory)
    if output_format is ReportFormat.text:
        from rich.console import Console

        Console().print(sweep_report.rich_table(rows, f"sweep {directory}"))
        return
    writer = {
        ReportFormat.csv: sweep_report.as_csv,
        ReportFormat.json: sweep_report.as_json,
        ReportFormat.markdown: sweep_report.markdown,
    }[output_format]
    typer.echo(writer(rows), nl=False)
