"""Commands about environments: check-env (does an env keep the contract?) and new."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .base import RuleFile, command, user_errors


@command("check-env", example="nudge check-env rules/minigrid_doorkey.pl")
def check_env_command(
    file: RuleFile,
    steps: Annotated[
        int, typer.Option(min=2, metavar="N", help="Random steps whose observations are read.")
    ] = 256,
) -> None:
    """Check the rule file's environment against the contract of docs/environments.md.

    Builds the env, runs gymnasium's check_env, and calls every valuation on real
    observations, checking shape, dtype and range; prints a table.
    Exit status: 0 when the contract holds, 1 otherwise.
    """
    from nudge_dsl.compiler import lower_file
    from nudge_dsl.reports.env_check import check_environment
    from nudge_dsl.reports.env_table import report_text
    from nudge_dsl.runtime.factories import require_environment

    with user_errors():
        program = lower_file(str(file))
        require_environment(program)
        report = check_environment(program, steps)
    typer.echo(report_text(report), nl=False)
    raise typer.Exit(0 if report.ok else 1)


@command(example="nudge new demo --env CartPole-v1")
def new(
    name: Annotated[str, typer.Argument(metavar="NAME", help="The files' name: NAME.pl, ...")],
    env: Annotated[str, typer.Option(metavar="ID", help="A registered gymnasium id.")],
    directory: Annotated[
        Path, typer.Option("--dir", file_okay=False, metavar="DIR", help="Where to write [.].")
    ] = Path("."),
) -> None:
    """Scaffold a rule file, a valuation module and a flat baseline for a gymnasium id.

    The files check, lint and train as they are: edit them to say what matters.
    """
    from nudge_dsl.scaffold import scaffold, write

    with user_errors():
        written = write(scaffold(name, env, directory), directory)
    for path in written:
        typer.echo(f"wrote {path}")
    typer.echo(f"next: nudge check-env {written[0]} && nudge train {written[0]}")
