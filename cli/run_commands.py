"""Commands that read what a run learned: rules, eval, graph, play, distill, plot."""

from __future__ import annotations

import json
import time
from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from .base import (
    DEFAULT_CHECKPOINT,
    Checkpoint,
    CheckpointOption,
    FormatOption,
    OutputFormat,
    RunDir,
    Threads,
    command,
    seed_option,
    user_errors,
)

EvalSeed = Annotated[int, seed_option("Seed of the episodes and of the agent's sampling.")]


def _open_run(directory: Path, checkpoint: Checkpoint, threads: int | None = None):
    from nudge_dsl.training import session as sessions

    with user_errors():
        return sessions.open_run(directory, checkpoint.value, threads)


class RulesFormat(str, Enum):
    pl = "pl"
    json = "json"


@command(example="nudge rules runs/meetingroom-logic-seed0-... --min-weight 0.2")
def rules(
    run_dir: RunDir,
    min_weight: Annotated[
        float | None,
        typer.Option(min=0.0, max=1.0, metavar="W", help="Leave out rules below this weight."),
    ] = None,
    output_format: Annotated[
        RulesFormat, typer.Option("--format", help="`pl`: a rule file; `json`: data.")
    ] = RulesFormat.pl,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
) -> None:
    """Print the learned program: a valid rule file with each rule's learned weight."""
    from nudge_dsl.reports.learned import run_rules

    run = _open_run(run_dir, checkpoint)
    with user_errors():
        learned = run_rules(run, min_weight, output_format is RulesFormat.json)
    if output_format is RulesFormat.json:
        typer.echo(json.dumps(learned, indent=2))
    else:
        typer.echo(learned, nl=False)


@command("eval", example="nudge eval runs/meetingroom-logic-seed0-... --episodes 200")
def evaluate(
    run_dir: RunDir,
    episodes: Annotated[
        int, typer.Option(min=1, metavar="N", help="Fresh evaluation episodes.")
    ] = 200,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
    deterministic: Annotated[
        bool, typer.Option(help="Take the most probable choice and action (β still sampled).")
    ] = False,
    seed: EvalSeed = 10_000,
    threads: Threads = None,
    output_format: FormatOption = OutputFormat.text,
) -> None:
    """Evaluate a run: return with a 95% interval, success, length, and option usage."""
    from nudge_dsl.reports.evaluation import evaluation_text
    from nudge_dsl.training import session as sessions

    run = _open_run(run_dir, checkpoint, threads)
    with user_errors():
        result = sessions.evaluate_run(run, episodes, seed, deterministic)
    if output_format is OutputFormat.json:
        typer.echo(json.dumps(result.as_dict(), indent=2))
    else:
        typer.echo(evaluation_text(result, checkpoint.value))


class GraphFormat(str, Enum):
    dot = "dot"
    mermaid = "mermaid"
    tree = "tree"


@command(example="nudge graph rules/meetingroom_flat.pl -o graph.svg")
def graph(
    target: Annotated[
        Path,
        typer.Argument(
            exists=True,
            metavar="FILE|RUN_DIR",
            help="A rule file, or a run directory for its weights.",
        ),
    ],
    output_format: Annotated[
        GraphFormat, typer.Option("--format", help="`dot`, `mermaid` or a `tree` in the terminal.")
    ] = GraphFormat.dot,
    output: Annotated[
        Path | None,
        typer.Option(
            "-o", "--output", metavar="FILE", help="Write here: .svg/.png/.pdf draws with Graphviz."
        ),
    ] = None,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
) -> None:
    """Draw the rule graph: valuation sources, predicates, rules, option and action heads.

    A rule file is drawn without torch; a run directory loads its weights.
    """
    from nudge_dsl.compiler.ir import lower_file
    from nudge_dsl.reports import rule_graph as graphs
    from nudge_dsl.reports.learned import run_weights

    with user_errors():
        graphs.check_output(output)
    if target.is_dir():
        run = _open_run(target, checkpoint)
        program, weights = run.program, run_weights(run)
    else:
        with user_errors():
            program, weights = lower_file(str(target)), None
    drawn = graphs.rule_graph(program, weights)
    if output is not None:
        with user_errors():
            graphs.write_graph(drawn, output_format.value, output)
        typer.echo(f"wrote {output}")
    elif output_format is GraphFormat.tree:
        from rich.console import Console

        Console().print(graphs.to_tree(drawn))
    else:
        typer.echo(graphs.graph_text(drawn, output_format.value), nl=False)


@command(example="nudge play runs/meetingroom-logic-seed0-... --seed 3 --explain")
def play(
    run_dir: RunDir,
    seed: EvalSeed = 0,
    explain: Annotated[
        bool, typer.Option(help="At each meta decision, show the rule instances behind it.")
    ] = False,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
    delay: Annotated[
        float, typer.Option(min=0.0, metavar="SECONDS", help="Pause after each step.")
    ] = 0.0,
    threads: Threads = None,
    color: Annotated[
        bool | None,
        typer.Option(
            "--color/--no-color",
            help="Keep the env's ANSI colours [default: on a terminal; off when piped].",
        ),
    ] = None,
) -> None:
    """Watch one episode step by step: the map, the active option and the action."""
    from nudge_dsl.reports.episode import episode, frame_text

    run = _open_run(run_dir, checkpoint, threads)
    kind = "option" if run.trainer.agent.spec.options else "choice"
    total, steps = 0.0, 0
    with user_errors():
        for frame in episode(run, seed, explain):
            typer.echo(frame_text(frame, kind) + "\n", color=color)
            total, steps = total + frame.reward, steps + 1
            if delay:
                time.sleep(delay)
    typer.echo(f"episode over after {steps} steps, return {total:+.2f}")


@command(example="nudge distill runs/meetingroom-logic-seed0-... --min-weight 0.3")
def distill(
    run_dir: RunDir,
    min_weight: Annotated[
        float,
        typer.Option(min=0.0, max=1.0, metavar="W", help="Keep the rules of at least this weight."),
    ] = 0.5,
    episodes: Annotated[
        int, typer.Option(min=1, metavar="N", help="Evaluation episodes for each measure.")
    ] = 200,
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
    seed: EvalSeed = 10_000,
    threads: Threads = None,
    output_format: FormatOption = OutputFormat.text,
) -> None:
    """Prune the learned program, make it crisp, and measure how often it agrees."""
    from nudge_dsl.reports.distill import distill as distilled

    run = _open_run(run_dir, checkpoint, threads)
    with user_errors():
        result = distilled(run, min_weight, episodes, seed)
    typer.echo(
        json.dumps(result.as_dict(), indent=2)
        if output_format is OutputFormat.json
        else str(result)
    )


@command(example="nudge plot runs/meetingroom-logic-seed0-... -o plots")
def plot(
    run_dirs: Annotated[
        list[Path],
        typer.Argument(
            exists=True,
            file_okay=False,
            metavar="RUN_DIR...",
            help="Run directories, or sweep directories (each variant's seeds make one band).",
        ),
    ],
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="DIR", help="Folder for the PNG files.")
    ] = Path("plots"),
    checkpoint: CheckpointOption = DEFAULT_CHECKPOINT,
    seed: Annotated[int, seed_option("Seed of the world the heatmaps show.")] = 0,
) -> None:
    """Learning curves (bands over seeds), option and termination heatmaps, shares, lengths."""
    from nudge_dsl.reports.plots import plot_runs

    with user_errors():
        written, skipped = plot_runs(run_dirs, output, checkpoint.value, seed)
    for path in written:
        typer.echo(f"wrote {path}")
    for note in skipped:
        typer.echo(f"skipped: {note}")
