"""`nudge search`: rules for a file's heads, found from a trained teacher."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .base import (
    DEFAULT_CHECKPOINT,
    CheckpointOption,
    RuleFile,
    Threads,
    command,
    seed_option,
    user_errors,
)


@command(
    example="nudge search rules/search/meetingroom.pl --teacher runs/meetingroom_flat-neural-... "
    "--negation -o searched.pl"
)
def search(
    rule_file: RuleFile,
    teacher: Annotated[
        Path,
        typer.Option(
            exists=True,
            file_okay=False,
            metavar="RUN_DIR",
            help="A trained run whose meta policy chooses among the file's heads' actions "
            "(a `--meta neural` flat run) or options.",
        ),
    ],
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="FILE", help="The rule file to write.")
    ],
    states: Annotated[
        int, typer.Option(min=1, metavar="N", help="Teacher decisions to score rules on.")
    ] = 10_000,
    beam: Annotated[int, typer.Option(min=1, metavar="B", help="Rules kept per depth.")] = 5,
    depth: Annotated[int, typer.Option(min=1, metavar="D", help="Most body literals.")] = 3,
    top: Annotated[int, typer.Option(min=1, metavar="K", help="Rules written per head.")] = 3,
    negation: Annotated[bool, typer.Option(help="Try negated literals too.")] = False,
    keep_rules: Annotated[
        bool,
        typer.Option(
            help="Keep the file's own rules of the searched heads, above the found ones "
            "(the search runs as if they were not there)."
        ),
    ] = False,
    states_file: Annotated[
        Path | None,
        typer.Option(
            exists=True,
            dir_okay=False,
            metavar="FILE",
            help="Reuse the states an earlier search saved (OUTPUT.states.pt).",
        ),
    ] = None,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
    seed: Annotated[int, seed_option("Seed of the teacher's first episode.")] = 0,
    threads: Threads = None,
) -> None:
    """Find rules for the file's action or option heads by beam search, each scored by
    how well it predicts the teacher's choice; write them as a rule file."""
    from nudge_dsl.search.beam import SearchSettings
    from nudge_dsl.search.run import run_search

    def progress(step) -> None:
        scored = f"{step.candidates:,} candidates scored"
        typer.echo(f"depth {step.depth}: {scored} ({step.seconds:.1f} s)")

    settings = SearchSettings(beam, depth, top, negation, keep_rules)
    with user_errors():
        outcome = run_search(
            rule_file,
            teacher,
            output,
            settings,
            states,
            seed,
            checkpoint.value,
            threads,
            states_file,
            progress,
        )
    result = outcome.result
    kept = f", beside the file's {result.given} kept" if result.kept and result.given else ""
    for head in result.heads:
        best = f"best score {head.rules[0].score:.3f}" if head.rules else "no rule found"
        typer.echo(f"  {head.head.name}: {len(head.rules)} rules, {best}")
    typer.echo(
        f"wrote {outcome.output} ({result.rule_count} rules from {result.candidates:,} "
        f"candidates on {outcome.states:,} states in {result.seconds:.1f} s{kept}) and "
        f"{outcome.states_path}"
    )
    if result.given and not result.kept:
        typer.echo(
            f"note: the file's {result.given} rules of the searched heads are left out; "
            "--keep-rules keeps them"
        )
    typer.echo(f"next: nudge train {outcome.output}")
