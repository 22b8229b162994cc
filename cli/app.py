"""The `nudge` command: each command parses its arguments and calls one library function."""

from __future__ import annotations

import sys
import time
from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from nudge_dsl import __version__, compiler
from nudge_dsl.checks import check_files
from nudge_dsl.compiler.cost import check_budget
from nudge_dsl.compiler.cost import render as render_cost
from nudge_dsl.compiler.reasoner import compiled_summary
from nudge_dsl.diagnostics import render_json, render_text
from nudge_dsl.environments import find_environment
from nudge_dsl.formatter import format_source
from nudge_dsl.nudge_import import import_nudge
from nudge_dsl.source import SourceFile

app = typer.Typer(
    name="nudge",
    help="Interpretable hierarchical RL with logic meta policies over neural options.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


class OutputFormat(str, Enum):
    text = "text"
    json = "json"


RuleFiles = Annotated[
    list[Path],
    typer.Argument(exists=True, dir_okay=False, readable=True, help="Rule files to read."),
]
FormatOption = Annotated[
    OutputFormat, typer.Option("--format", help="`text` for people, `json` for editors and CI.")
]


def _version(value: bool) -> None:
    if value:
        typer.echo(f"nudge-dsl {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    """Interpretable hierarchical RL with logic meta policies over neural options."""


def _report(files: list[Path], warnings: bool, output: OutputFormat) -> None:
    diagnostics = check_files([str(f) for f in files], warnings=warnings)
    render = render_json if output is OutputFormat.json else render_text
    typer.echo(render(diagnostics, len(files)))
    raise typer.Exit(1 if diagnostics else 0)


@app.command(epilog="Example: nudge check rules/meetingroom.pl")
def check(files: RuleFiles, output: FormatOption = OutputFormat.text) -> None:
    """Report the errors in rule files (syntax, undefined names, types, bindings).

    Exit status: 0 when clean, 1 when there are errors, 2 for a usage error.
    """
    _report(files, warnings=False, output=output)


@app.command(epilog="Example: nudge lint rules/meetingroom_flat.pl --format json")
def lint(files: RuleFiles, output: FormatOption = OutputFormat.text) -> None:
    """Report errors and warnings (singletons, duplicates, unused or underived names).

    Exit status: 0 when there is nothing to report, 1 otherwise, 2 for a usage error.
    """
    _report(files, warnings=True, output=output)


@app.command(epilog="Example: nudge fmt --check rules/*.pl")
def fmt(
    files: RuleFiles,
    check_only: Annotated[
        bool, typer.Option("--check", help="Exit 1 if a file is not formatted; change nothing.")
    ] = False,
    write: Annotated[bool, typer.Option("--write", help="Rewrite the files in place.")] = False,
) -> None:
    """Print rule files in the canonical layout, keeping their comments."""
    if check_only and write:
        raise typer.BadParameter("choose one of --check and --write")
    status = 0
    for path in files:
        source = SourceFile.read(path)
        result = format_source(source)
        if result.text is None:
            typer.echo(render_text(list(result.diagnostics), 1), err=True)
            status = 1
        elif check_only:
            if result.text != source.text:
                typer.echo(f"would reformat {path}")
                status = 1
        elif write:
            if result.text != source.text:
                path.write_text(result.text, encoding="utf-8")
                typer.echo(f"reformatted {path}")
        else:
            sys.stdout.write(result.text)
    if check_only and status == 0:
        typer.echo(f"{len(files)} file{'s' if len(files) != 1 else ''} already formatted")
    raise typer.Exit(status)


@app.command(
    "import-nudge",
    epilog="Example: nudge import-nudge examples/nudge_ruleset --env meetingroom -o flat.pl",
)
def import_nudge_command(
    directory: Annotated[
        Path,
        typer.Argument(exists=True, file_okay=False, help="A NUDGE rule-set folder."),
    ],
    env: Annotated[
        str | None, typer.Option(help="The environment the rule set is for (maps action heads).")
    ] = None,
    valuations: Annotated[
        str | None,
        typer.Option(help="Module holding the valuation functions, if not the environment's."),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="Write here instead of stdout.")
    ] = None,
) -> None:
    """Convert a NUDGE five-file rule set (consts, preds, neural_preds, clauses, bk) to one file.

    Then run `nudge lint` on the result: it reports what NUDGE silently ignored.
    """
    info = None
    if env is not None:
        info = find_environment(env).info
        if info is None:
            raise typer.BadParameter(f"unknown environment `{env}`", param_hint="--env")
    result = import_nudge(directory, info, env, valuations)
    if result.diagnostics:
        typer.echo(render_text(list(result.diagnostics), len(result.diagnostics)), err=True)
    if result.text is None:
        raise typer.Exit(1)
    if output is None:
        sys.stdout.write(result.text)
    else:
        output.write_text(result.text, encoding="utf-8")
        typer.echo(f"wrote {output}", err=True)
    raise typer.Exit(1 if result.diagnostics else 0)


class Semantics(str, Enum):
    default = "default"
    nsfr = "nsfr"


@app.command("compile", epilog="Example: nudge compile rules/meetingroom.pl --stats")
def compile_command(
    file: Annotated[
        Path, typer.Argument(exists=True, dir_okay=False, readable=True, help="A rule file.")
    ],
    stats: Annotated[
        bool, typer.Option("--stats", help="Print the cost report (counted before compiling).")
    ] = False,
    max_memory: Annotated[
        str | None,
        typer.Option(help="Refuse a program estimated above this, e.g. `2GiB`."),
    ] = None,
    batch_size: Annotated[int, typer.Option(min=1, help="Batch size for the estimate.")] = 1024,
    semantics: Annotated[Semantics, typer.Option(help="`default`, or NSFR's numbers.")] = (
        Semantics.default
    ),
) -> None:
    """Compile a rule file into its sparse tensor program and report what it costs.

    Exit status: 0 when it compiles within budget, 1 otherwise, 2 for a usage error.
    """
    budget = None
    if max_memory is not None:
        try:
            budget = compiler.parse_size(max_memory)
        except ValueError as error:
            raise typer.BadParameter(str(error), param_hint="--max-memory") from None
    try:
        program = compiler.lower_file(str(file))
        report = compiler.estimate(program, semantics.value)
        if stats:
            typer.echo(render_cost(report, batch_size))
        if budget is not None:
            check_budget(report, budget, batch_size)
        start = time.perf_counter()
        compiled = compiler.compile_program(program, semantics=semantics.value)
    except compiler.CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1))
        raise typer.Exit(1) from None
    except compiler.MemoryBudgetError as error:
        typer.echo(str(error))
        raise typer.Exit(1) from None
    elapsed = (time.perf_counter() - start) * 1000
    typer.echo(compiled_summary(compiled, file, elapsed))


class MetaKind(str, Enum):
    logic = "logic"
    neural = "neural"


@app.command(
    epilog="Example: nudge train rules/meetingroom.pl --steps 300000 --envs 32 --seed 1",
)
def train(
    file: Annotated[
        Path | None,
        typer.Argument(exists=True, dir_okay=False, readable=True, help="The rule file."),
    ] = None,
    steps: Annotated[int | None, typer.Option(min=1, help="Environment steps in all.")] = None,
    envs: Annotated[int | None, typer.Option(min=1, help="Parallel environments.")] = None,
    seed: Annotated[int | None, typer.Option(help="Random seed.")] = None,
    device: Annotated[
        str, typer.Option(help="`cpu` (or `auto`, which is the CPU: CUDA training is not built).")
    ] = "cpu",
    out: Annotated[Path | None, typer.Option(help="Folder for run directories.")] = None,
    config: Annotated[
        Path | None, typer.Option(exists=True, dir_okay=False, help="A TOML config file.")
    ] = None,
    meta: Annotated[
        MetaKind | None, typer.Option(help="`logic`, or `neural` for the neural baselines.")
    ] = None,
    setting: Annotated[
        list[str] | None, typer.Option("--set", help="Override one setting: `option.clip=0.2`.")
    ] = None,
    resume: Annotated[
        Path | None, typer.Option(file_okay=False, help="Continue this run directory.")
    ] = None,
    eval_episodes: Annotated[
        int, typer.Option(min=0, help="Evaluate on this many fresh episodes at the end.")
    ] = 0,
) -> None:
    """Train the agent a rule file declares with option-PPO; print the learned rules.

    A run directory keeps the resolved config, the rule file, metrics.csv and the
    latest and best checkpoints; `--resume RUN_DIR` continues from the latest.
    """
    from nudge_dsl.training import config as configuration
    from nudge_dsl.training import session as sessions
    from nudge_dsl.training.optionppo import TrainingError

    if (file is None) == (resume is None):
        raise typer.BadParameter("give a rule file, or --resume RUN_DIR (not both)")
    if device not in ("auto", "cpu"):
        raise typer.BadParameter(
            f"`{device}`: training runs on the CPU only for now; use --device cpu",
            param_hint="--device",
        )
    device = "cpu"
    try:
        if resume is not None:
            run = sessions.resume(resume, steps)
        else:
            overrides = dict(_split_setting(item) for item in setting or [])
            chosen = configuration.load(
                config,
                overrides,
                total_steps=steps,
                num_envs=envs,
                seed=seed,
                device=device,
                meta=meta.value if meta else None,
            )
            run = sessions.create(file, chosen, out, configuration.environment_table(config))
        typer.echo(f"run directory: {run.directory}")
        with _progress(run) as show:
            sessions.train(run, show)
    except compiler.CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1), err=True)
        raise typer.Exit(1) from None
    except (configuration.ConfigError, sessions.SessionError, TrainingError) as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None
    if run.config.meta == "logic":
        typer.echo(sessions.learned_rules(run))
    if eval_episodes:
        typer.echo(f"evaluation: {sessions.evaluate_run(run, eval_episodes)}")
        typer.echo(f"evaluation: {sessions.evaluate_run(run, eval_episodes, greedy=True)}")


def _split_setting(item: str) -> tuple[str, str]:
    key, equals, value = item.partition("=")
    if not equals:
        raise typer.BadParameter(f"`{item}` is not `key=value`", param_hint="--set")
    return key.strip(), value.strip()


def _progress(run):
    from contextlib import contextmanager

    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    @contextmanager
    def display():
        columns = (
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            TextColumn("{task.completed:,.0f}/{task.total:,.0f} steps"),
            TextColumn("{task.fields[status]}"),
            TimeRemainingColumn(),
        )
        with Progress(*columns, transient=False) as progress:
            task = progress.add_task(
                "training",
                total=run.config.updates * run.config.rollout_length * run.config.num_envs,
                completed=run.trainer.steps,
                status="",
            )

            def show(row: dict) -> None:
                lengths = " ".join(
                    f"{k[7:]}={v:.1f}" for k, v in row.items() if k.startswith("length_") and v == v
                )
                status = (
                    f"{row['steps_per_s']:,.0f} steps/s  return {row['return']:.2f}  "
                    f"success {row['success']:.0%}  {lengths}"
                )
                progress.update(task, completed=row["steps"], status=status)

            yield show

    return display()


@app.command(epilog="Example: nudge pretrain rules/meetingroom.pl --option to_target --goal target")
def pretrain(
    file: Annotated[Path, typer.Argument(exists=True, dir_okay=False, help="The rule file.")],
    option: Annotated[str, typer.Option(help="The option to pretrain.")],
    goal: Annotated[str, typer.Option(help="The sub-task: the env's `goal` keyword.")] = "target",
    steps: Annotated[int, typer.Option(min=1, help="Environment steps.")] = 300_000,
    floors: Annotated[int, typer.Option(min=1, help="Floors in the sub-task world.")] = 1,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
    output: Annotated[Path, typer.Option("-o", "--output", help="Checkpoint to write.")] = Path(
        "pretrained/option.pt"
    ),
) -> None:
    """Train one option alone on its sub-task and save a checkpoint for `checkpoint = ...`."""
    from nudge_dsl.training import pretraining
    from nudge_dsl.training.session import SessionError

    try:
        result = pretraining.pretrain(file, option, goal, steps, floors, seed, output)
    except compiler.CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1), err=True)
        raise typer.Exit(1) from None
    except (SessionError, ValueError) as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None
    typer.echo(result)


# --- reading a run ------------------------------------------------------------------------

RunDir = Annotated[
    Path, typer.Argument(exists=True, file_okay=False, help="A run directory of `nudge train`.")
]


class Checkpoint(str, Enum):
    best = "best"
    latest = "latest"


CheckpointOption = Annotated[
    Checkpoint, typer.Option(help="`best` (highest training success) or `latest`.")
]


class RulesFormat(str, Enum):
    pl = "pl"
    json = "json"


def _open_run(directory: Path, checkpoint: Checkpoint = Checkpoint.best):
    """Open a run for reading, turning bad input into a one-line error and exit 1."""
    from nudge_dsl.training import session as sessions

    try:
        return sessions.open_run(directory, checkpoint.value)
    except compiler.CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1), err=True)
        raise typer.Exit(1) from None
    except sessions.SessionError as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None


@app.command(epilog="Example: nudge rules runs/meetingroom-logic-seed0-... --min-weight 0.2")
def rules(
    run_dir: RunDir,
    min_weight: Annotated[
        float | None, typer.Option(min=0.0, max=1.0, help="Leave out rules below this weight.")
    ] = None,
    output_format: Annotated[
        RulesFormat, typer.Option("--format", help="`pl`: a rule file; `json`: data.")
    ] = RulesFormat.pl,
    checkpoint: CheckpointOption = Checkpoint.latest,
) -> None:
    """Print the learned program: a valid rule file with each rule's learned weight."""
    import json

    from nudge_dsl.training import session as sessions

    run = _open_run(run_dir, checkpoint)
    try:
        learned = sessions.learned_rules(run, min_weight, output_format is RulesFormat.json)
    except sessions.SessionError as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None
    typer.echo(
        json.dumps(learned, indent=2) if output_format is RulesFormat.json else learned, nl=False
    )
    if output_format is RulesFormat.json:
        typer.echo()


@app.command(
    name="eval", epilog="Example: nudge eval runs/meetingroom-logic-seed0-... --episodes 200"
)
def evaluate(
    run_dir: RunDir,
    episodes: Annotated[int, typer.Option(min=1, help="Fresh evaluation episodes.")] = 200,
    checkpoint: CheckpointOption = Checkpoint.best,
    deterministic: Annotated[
        bool, typer.Option(help="Take the most probable choice and action (β still sampled).")
    ] = False,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the evaluation episodes.")] = 10_000,
    output_format: FormatOption = OutputFormat.text,
) -> None:
    """Evaluate a run: return with a 95% interval, success, length, and option usage."""
    import json

    from nudge_dsl.reports.evaluation import evaluation_text
    from nudge_dsl.training import session as sessions

    run = _open_run(run_dir, checkpoint)
    result = sessions.evaluate_run(run, episodes, seed, deterministic)
    if output_format is OutputFormat.json:
        typer.echo(json.dumps(result.as_dict(), indent=2))
    else:
        typer.echo(evaluation_text(result, checkpoint.value))


class GraphFormat(str, Enum):
    dot = "dot"
    mermaid = "mermaid"
    tree = "tree"


@app.command(epilog="Example: nudge graph rules/meetingroom_flat.pl -o graph.svg")
def graph(
    target: Annotated[
        Path, typer.Argument(exists=True, help="A rule file, or a run directory for its weights.")
    ],
    output_format: Annotated[
        GraphFormat, typer.Option("--format", help="`dot`, `mermaid` or a `tree` in the terminal.")
    ] = GraphFormat.dot,
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", help="Write here: .svg/.png/.pdf draws with Graphviz."),
    ] = None,
    checkpoint: CheckpointOption = Checkpoint.latest,
) -> None:
    """Draw the rule graph: valuation sources, predicates, rules, option and action heads."""
    from rich.console import Console

    from nudge_dsl.reports import rule_graph as graphs

    if target.is_dir():
        run = _open_run(target, checkpoint)
        program, weights = run.program, None
        if run.config.meta == "logic":
            weights = run.trainer.agent.meta.program.rule_weights.tolist()
    else:
        try:
            program, weights = compiler.lower_file(str(target)), None
        except compiler.CompileError as error:
            typer.echo(render_text(list(error.diagnostics), 1), err=True)
            raise typer.Exit(1) from None
    drawn = graphs.rule_graph(program, weights)
    suffix = output.suffix.lower().lstrip(".") if output else ""
    if output is not None and suffix not in (*graphs.IMAGE_FORMATS, *graphs.TEXT_FORMATS):
        typer.echo(
            f"error: {output}: write .svg, .png or .pdf to draw, or .dot, .mmd, .md or .txt "
            "for text",
            err=True,
        )
        raise typer.Exit(1)
    if suffix in graphs.IMAGE_FORMATS:
        try:
            graphs.render_image(graphs.to_dot(drawn), output)
        except graphs.GraphRenderError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(1) from None
        typer.echo(f"wrote {output}")
        return
    if output_format is GraphFormat.tree and output is None:
        Console().print(graphs.to_tree(drawn))
        return
    if output_format is GraphFormat.tree:
        text = graphs.tree_text(drawn)
    elif output_format is GraphFormat.dot:
        text = graphs.to_dot(drawn)
    else:
        text = graphs.to_mermaid(drawn)
    if output is None:
        typer.echo(text, nl=False)
        return
    try:
        output.write_text(text, encoding="utf-8")
    except OSError as error:
        typer.echo(f"error: cannot write {output}: {error.strerror}", err=True)
        raise typer.Exit(1) from None
    typer.echo(f"wrote {output}")


@app.command(epilog="Example: nudge play runs/meetingroom-logic-seed0-... --seed 3 --explain")
def play(
    run_dir: RunDir,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the episode.")] = 0,
    explain: Annotated[
        bool, typer.Option(help="At each meta decision, show the rule instances behind it.")
    ] = False,
    checkpoint: CheckpointOption = Checkpoint.best,
    delay: Annotated[float, typer.Option(min=0.0, help="Seconds to pause after each step.")] = 0.0,
) -> None:
    """Watch one episode step by step: the map, the active option and the action."""
    from nudge_dsl.reports.episode import episode, frame_text

    run = _open_run(run_dir, checkpoint)
    kind = "option" if run.trainer.agent.spec.options else "choice"
    total, steps = 0.0, 0
    for frame in episode(run, seed, explain):
        typer.echo(frame_text(frame, kind) + "\n")
        total, steps = total + frame.reward, steps + 1
        if delay:
            time.sleep(delay)
    typer.echo(f"episode over after {steps} steps, return {total:+.2f}")


@app.command(epilog="Example: nudge distill runs/meetingroom-logic-seed0-... --min-weight 0.3")
def distill(
    run_dir: RunDir,
    min_weight: Annotated[
        float, typer.Option(min=0.0, max=1.0, help="Keep the rules of at least this weight.")
    ] = 0.5,
    episodes: Annotated[
        int, typer.Option(min=1, help="Evaluation episodes for each measure.")
    ] = 200,
    checkpoint: CheckpointOption = Checkpoint.best,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the evaluation episodes.")] = 10_000,
    output_format: FormatOption = OutputFormat.text,
) -> None:
    """Prune the learned program, make it crisp, and measure how often it agrees."""
    import json

    from nudge_dsl.reports.distill import distill as distilled
    from nudge_dsl.training.session import SessionError

    run = _open_run(run_dir, checkpoint)
    try:
        result = distilled(run, min_weight, episodes, seed)
    except SessionError as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None
    typer.echo(
        json.dumps(result.as_dict(), indent=2)
        if output_format is OutputFormat.json
        else str(result)
    )


@app.command(epilog="Example: nudge plot runs/meetingroom-logic-seed0-... -o plots")
def plot(
    run_dirs: Annotated[
        list[Path], typer.Argument(exists=True, file_okay=False, help="Run directories.")
    ],
    output: Annotated[
        Path, typer.Option("-o", "--output", help="Folder for the PNG files.")
    ] = Path("plots"),
    checkpoint: CheckpointOption = Checkpoint.best,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the world the heatmaps show.")] = 0,
) -> None:
    """Learning curves (bands over seeds), option and termination heatmaps, shares, lengths."""
    from nudge_dsl.reports.plots import PlotError, plot_runs
    from nudge_dsl.training.session import SessionError

    try:
        written, skipped = plot_runs(run_dirs, output, checkpoint.value, seed)
    except compiler.CompileError as error:
        typer.echo(render_text(list(error.diagnostics), 1), err=True)
        raise typer.Exit(1) from None
    except (PlotError, SessionError) as error:
        typer.echo(f"error: {error}", err=True)
        raise typer.Exit(1) from None
    for path in written:
        typer.echo(f"wrote {path}")
    for note in skipped:
        typer.echo(f"skipped: {note}")


def main() -> None:
    app()
