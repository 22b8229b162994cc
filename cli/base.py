"""The `nudge` app, the options its commands share, and the boundary that turns bad input
into one line on stderr and exit status 1.

Nothing here imports torch or an environment: `nudge check` and `--help` stay instant.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from enum import Enum
from pathlib import Path
from typing import Annotated, NoReturn

import typer
from typer.core import TyperArgument, TyperCommand

from nudge_dsl.errors import UserError
from nudge_dsl.training.limits import MAX_SEED, MAX_THREADS


class Command(TyperCommand):
    """Usage lines name arguments as people write them: `FILE...`, `[FILE]`."""

    def collect_usage_pieces(self, ctx) -> list[str]:
        pieces = [self.options_metavar] if self.options_metavar else []
        for param in self.get_params(ctx):
            if isinstance(param, TyperArgument):
                name = param.metavar or (param.name or "").upper()
                if param.nargs != 1 and not name.endswith("..."):
                    name += "..."
                pieces.append(name if param.required else f"[{name}]")
        return pieces


app = typer.Typer(
    name="nudge",
    help="Interpretable hierarchical RL with logic meta policies over neural options.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def command(name: str | None = None, *, example: str):
    """Mark a function as a command for `app.py` to register; its help ends with an example."""

    def mark(function):
        function.registration = {"name": name, "cls": Command, "epilog": f"Example: {example}"}
        return function

    return mark


class OutputFormat(str, Enum):
    text = "text"
    json = "json"


class Checkpoint(str, Enum):
    best = "best"
    latest = "latest"


RuleFiles = Annotated[
    list[Path],
    typer.Argument(
        exists=True, dir_okay=False, readable=True, metavar="FILE...", help="Rule files to read."
    ),
]
RuleFile = Annotated[
    Path,
    typer.Argument(exists=True, dir_okay=False, readable=True, metavar="FILE", help="A rule file."),
]
RunDir = Annotated[
    Path,
    typer.Argument(
        exists=True, file_okay=False, metavar="RUN_DIR", help="A run directory of `nudge train`."
    ),
]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", help="`text` for people, `json` for editors and CI.")
]
DEFAULT_CHECKPOINT = Checkpoint.best  # every command that reads a run reads this one
CheckpointOption = Annotated[
    Checkpoint,
    typer.Option(
        help="`best` (highest success, then return, in the periodic evaluations on fresh "
        "episodes) or `latest` (the end of training)."
    ),
]
Threads = Annotated[
    int | None,
    typer.Option(
        min=1,
        max=MAX_THREADS,
        metavar="N",
        help="Torch threads (default 1: the networks are small; see docs/performance.md).",
    ),
]


def seed_option(default_help: str):
    """A `--seed` that torch and gymnasium both accept."""
    return typer.Option(min=0, max=MAX_SEED, metavar="S", help=default_help)


def fail(message: str, err: bool = True) -> NoReturn:
    typer.echo(f"error: {message}", err=err)
    raise typer.Exit(1)


@contextlib.contextmanager
def user_errors(err: bool = True) -> Iterator[None]:
    """Diagnostics for a rule file with errors, one line for any other bad input; exit 1.

    They go to stderr, or with `err=False` to stdout (where `check` prints its report).
    """
    from nudge_dsl.compiler.ir import CompileError
    from nudge_dsl.diagnostics import render_text

    try:
        yield
    except CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1), err=err)
        raise typer.Exit(1) from None
    except UserError as error:
        fail(str(error), err)
