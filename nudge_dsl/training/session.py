"""A training session on disk: the run directory, its checkpoints, resume, and the
training loop that writes them.

A run directory holds `config.toml` (resolved), the rule file, `metrics.csv`
(`metrics.py`; and `tensorboard/` when the package is installed), and
`checkpoints/latest.pt` and `best.pt`, written atomically in a
`torch.load(weights_only=True)`-safe format: the trainer's own `state_dict()` (the
trainer owns its state; this module only writes it) and the run's best evaluation.
"""

from __future__ import annotations

import contextlib
import math
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch

from nudge_dsl import ast
from nudge_dsl.compiler import CompileOptions, TypedProgram, lower_file
from nudge_dsl.environments import SUCCESS, VECTOR
from nudge_dsl.errors import UserError
from nudge_dsl.files import atomic_write
from nudge_dsl.runtime.agent import Agent, AgentError, describe
from nudge_dsl.runtime.factories import (
    environment_keywords,
    episode_limit,
    make_env,
    make_vector_env,
    require_environment,
)

from . import config as configuration
from .board import open_board
from .config import TrainConfig
from .evaluation_plan import EvaluationPlan, plan_evaluations
from .metrics import append_metrics, trim_metrics
from .optionppo import OptionPPO, StateMismatch, TrainingError, run

CHECKPOINT_FORMAT = 4  # 3: one meta param group; 4: the trainer's own state_dict
AGENT_FORMATS = (2, 3, 4)  # formats whose agent weights load as they are (eval, rules, play)
EVAL_SEED = 50_000  # the episodes that choose `best.pt`: apart from training's and `nudge eval`'s


class SessionError(UserError, RuntimeError):
    """A run cannot start or resume; the message names the file at fault."""


@dataclass
class Session:
    directory: Path
    rule_file: Path
    config: TrainConfig
    trainer: OptionPPO
    env_keywords: dict
    program: TypedProgram
    best: tuple[float, float] = (-math.inf, -math.inf)  # (success, return) of `best.pt`
    plan: EvaluationPlan | None = None  # made on first use: it makes an env to learn its limit
    evaluator: object = None  # the evaluations' own vector env, made on first use
    timing: Timing | None = None  # of the last `train`
    kept_eval_episodes: int | None = None  # a resumed run's: its best was chosen by as many

    @property
    def checkpoints(self) -> Path:
        return self.directory / "checkpoints"

    def close(self) -> None:
        """End the environments (and their worker processes, where they have them)."""
        for env in (self.trainer.env, self.evaluator):
            if env is not None:
                with contextlib.suppress(Exception):  # workers a Ctrl-C ended: nothing to do
                    env.close()
        self.evaluator = None


@dataclass(frozen=True)
class Timing:
    """Where a `train` call's wall time went."""

    steps: int  # trained in this call
    training_s: float  # rollouts and updates
    evaluation_s: float  # the evaluations that choose `best.pt`
    wall_s: float

    @property
    def steps_per_s(self) -> float:
        return self.steps / self.training_s if self.training_s > 0 else math.nan

    def __str__(self) -> str:
        if not self.steps:
            return "trained 0 steps: the run had already spent its budget"
        share = self.evaluation_s / self.wall_s if self.wall_s > 0 else 0.0
        return (
            f"trained {self.steps:,} steps in {self.wall_s:.1f} s: "
            f"{self.steps_per_s:,.0f} training steps/s; "
            f"evaluations took {self.evaluation_s:.1f} s, {share:.1%} of the wall time"
        )


def evaluation_plan(session: Session) -> EvaluationPlan:
    """How many evaluations choose `best.pt`, and of how many episodes (made once)."""
    if session.plan is None:
        config = session.config
        env = make_env(session.program, session.env_keywords)
        try:
            limit = episode_limit(env)
        finally:
            env.close()
        steps = config.updates * config.rollout_length * config.num_envs
        session.plan = plan_evaluations(
            steps, config.updates, limit, config.eval_budget, config.evaluations,
            config.eval_episodes, session.kept_eval_episodes,
        )  # fmt: skip
    return session.plan


def build(
    rule_file: Path,
    config: TrainConfig,
    directory: Path,
    env_overrides=None,
    resuming=False,
    reading=False,
) -> Session:
    """Check and compile the rule file, build the agent and the environments (for
    `reading` a run, one env in this process: nothing trains on it)."""
    torch.set_num_threads(config.threads)
    try:
        program = lower_file(str(rule_file))
    except Exception as error:
        if hasattr(error, "diagnostics"):
            raise
        raise SessionError(str(error)) from None
    require_environment(program)
    keywords = environment_keywords(program, env_overrides)
    made = keywords | {VECTOR.name: "sync"} if reading else keywords
    env = make_vector_env(program, config.num_envs, made)
    size = int(np.prod(env.single_observation_space.shape))
    torch.manual_seed(config.seed)  # before the agent, so its initial weights are seeded too
    try:
        spec = describe(program, config.meta, size)
        agent = Agent(spec, program, CompileOptions(), load_checkpoints=not resuming)
    except AgentError as error:
        raise SessionError(str(error)) from None
    trainer = OptionPPO(agent, env, config, keywords.get(SUCCESS.name, "auto"))
    return Session(directory, rule_file, config, trainer, keywords, program)


def create(
    rule_file: Path,
    config: TrainConfig,
    out: Path | None,
    env_overrides=None,
    name: str | None = None,
) -> Session:
    """A new run directory `out/name` (by default named after the rule file, meta, seed
    and time), filled and checkpointed before any training."""
    name = name or (
        f"{rule_file.stem}-{config.meta}-seed{config.seed}-{time.strftime('%Y%m%d-%H%M%S')}"
    )
    directory = (out or Path("runs")) / name
    session = build(rule_file, config, directory, env_overrides)  # bad input leaves no directory
    session.trainer.start(config.seed)
    try:
        (directory / "checkpoints").mkdir(parents=True, exist_ok=False)
    except OSError as error:
        raise SessionError(
            f"cannot create the run directory {directory}: {error.strerror}"
        ) from None
    try:
        _fill_run_directory(session, rule_file, config)
        save_checkpoint(session, "latest.pt")  # resumable from its first moment
    except BaseException as error:
        shutil.rmtree(directory, ignore_errors=True)  # a half-made run directory misleads
        if isinstance(error, OSError):
            raise SessionError(f"cannot fill the run directory {directory}: {error}") from None
        raise
    return session


def _fill_run_directory(session: Session, rule_file: Path, config: TrainConfig) -> None:
    """The rule file, the Python files it binds, and the resolved config.toml."""
    directory = session.directory
    shutil.copy(rule_file, directory / rule_file.name)
    for companion in companion_files(session.program):  # so the run reads on its own
        target = directory / companion
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(rule_file.parent / companion, target)
    environment = "".join(
        f"{key} = {configuration.toml_value(value)}\n"
        for key, value in session.env_keywords.items()
    )
    (directory / "config.toml").write_text(
        configuration.to_toml(config)
        + f"\n[run]\nrule_file = {configuration.toml_value(rule_file.name)}\n"
        + "\n[environment]\n"
        + environment,
        encoding="utf-8",
    )


def companion_files(program: TypedProgram) -> list[Path]:
    """The files a rule file names by relative path (valuations, an env class, a features
    function, option checkpoints)."""
    from nudge_dsl.bindings import parse_binding

    texts = [d.binding for d in program.program.of_kind(ast.ValuationDecl) if d.binding]
    for option in program.program.of_kind(ast.OptionDecl):
        texts += [k.value for k in option.keywords if k.name == "checkpoint"]
    for decl in program.program.of_kind(ast.EnvDecl):
        texts += [decl.name] if decl.is_reference else []
        texts += [k.value for k in decl.keywords if k.name == "features" and decl.is_gym_id]
    files = []
    for text in texts:
        binding = parse_binding(text, "", None)
        is_file = binding and (binding.is_file or text.endswith(".pt"))
        path = Path(text if text.endswith(".pt") else binding.module) if is_file else None
        if path and not path.is_absolute() and ".." not in path.parts and path not in files:
            files.append(path)
    return files


def _read_run(directory: Path) -> tuple[Path, TrainConfig, dict]:
    """The rule file, resolved config and environment keywords a run directory keeps."""
    config_path = directory / "config.toml"
    rule_files = sorted(directory.glob("*.pl"))
    if not rule_files or not config_path.is_file():
        raise SessionError(f"{directory} is not a run directory (no rule file or config.toml)")
    try:
        data = configuration.read_toml(config_path)
        env_keywords = configuration.environment_keywords(data, config_path)
    except configuration.ConfigError as error:
        raise SessionError(str(error)) from None
    record = data.pop("run", {})
    named = record.get("rule_file") if isinstance(record, dict) else None
    if named is not None:
        rule_file = directory / str(named)
        if not rule_file.is_file():
            raise SessionError(f"{config_path} names the rule file {named}, which is missing")
    elif len(rule_files) > 1:
        names = ", ".join(p.name for p in rule_files)
        raise SessionError(
            f"{directory}: several rule files ({names}) and config.toml names none; "
            "move the extra ones out"
        )
    else:
        rule_file = rule_files[0]
    data.pop("environment", None)
    try:
        config = configuration._apply(TrainConfig(), configuration._flatten(data), str(config_path))
    except configuration.ConfigError as error:
        raise SessionError(str(error)) from None
    return rule_file, config, env_keywords


def resume(directory: Path, total_steps: int | None = None, threads: int | None = None) -> Session:
    rule_file, config, env_keywords = _read_run(directory)
    if threads is not None:
        config = replace(config, threads=threads)
    latest = directory / "checkpoints" / "latest.pt"
    if not latest.is_file():
        raise SessionError(f"{directory}: no checkpoint to resume from ({latest} is missing)")
    if total_steps is not None:
        config = configuration._apply(config, {"total_steps": total_steps}, "--steps")
    # the run checkpoint holds every weight, so option checkpoints are not read again
    session = build(rule_file, config, directory, env_keywords, resuming=True)
    load_checkpoint(session, latest)
    trim_metrics(directory / "metrics.csv", session.trainer.update)
    return session


CHECKPOINTS = ("best", "latest")


def open_run(directory: Path, checkpoint: str = "best", threads: int | None = None) -> Session:
    """A finished or running run, its agent loaded from `best` or `latest`, for reading."""
    if checkpoint not in CHECKPOINTS:
        raise SessionError(f"unknown checkpoint `{checkpoint}`: use best or latest")
    rule_file, config, env_keywords = _read_run(directory)
    path = directory / "checkpoints" / f"{checkpoint}.pt"
    if not path.is_file():
        other = "latest" if checkpoint == "best" else "best"
        raise SessionError(
            f"{directory}: no `{checkpoint}` checkpoint ({path} is missing); "
            f"try --checkpoint {other}"
        )
    config = replace(config, num_envs=1, threads=threads or config.threads)
    session = build(rule_file, config, directory, env_keywords, resuming=True, reading=True)
    load_checkpoint(session, path, agent_only=True)
    return session


# --- checkpoints --------------------------------------------------------------------------


def checkpoint_state(session: Session) -> dict:
    """The trainer's state, and the run's own: the best evaluation so far and its size."""
    return {
        "format": CHECKPOINT_FORMAT,
        "trainer": session.trainer.state_dict(),
        "run": {
            "best": session.best[0],
            "best_return": session.best[1],
            "eval_episodes": session.plan.episodes if session.plan is not None else -1,
        },
    }


def save_checkpoint(session: Session, name: str) -> Path:
    path = session.checkpoints / name
    try:
        with atomic_write(path, "wb") as handle:  # a kill never leaves half a checkpoint
            torch.save(checkpoint_state(session), handle)
    except (OSError, RuntimeError) as error:  # torch.save reports a full disk as RuntimeError
        raise SessionError(
            f"cannot write {path} ({_first_line(error)}); is the disk full?"
        ) from None
    return path


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


AGENT_PARTS = ("trainer.agent", "trainer.progress.steps")
OLD_AGENT_PARTS = ("agent", "progress.steps")  # formats 2 and 3 kept the agent at the top
TRAINING_PARTS = (
    *AGENT_PARTS,
    *(f"trainer.{part}" for part in ("optimizer", "reward_norm", "progress.update", "rollout")),
    *("trainer.levels", "trainer.statistics", "trainer.env", "trainer.rng", "run.best"),
)


def _require_parts(state: dict, path: Path, parts: tuple[str, ...]) -> None:
    for part in parts:
        node = state
        for key in part.split("."):
            node = node.get(key) if isinstance(node, dict) else None
        if node is None:
            raise SessionError(
                f"{path} has no `{part}`: it is damaged or was not written by `nudge train`; "
                "use the other checkpoint (--checkpoint) or start a new run"
            )


def load_checkpoint(session: Session, path: Path, agent_only: bool = False) -> None:
    """Restore everything training needs, or with `agent_only` just the agent's weights."""
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:
        raise SessionError(
            f"{path} is not a readable checkpoint ({type(error).__name__})"
        ) from None
    found = state.get("format") if isinstance(state, dict) else None
    readable = AGENT_FORMATS if agent_only else (CHECKPOINT_FORMAT,)
    if found not in readable:
        if isinstance(found, int) and found in AGENT_FORMATS:
            raise SessionError(
                f"{path} was written by an older nudge-dsl (checkpoint format {found}, this "
                f"one resumes format {CHECKPOINT_FORMAT}); its agent still evaluates "
                "(`nudge eval`, `nudge rules`), but to train on, start a new run"
            )
        raise SessionError(f"{path} is not a nudge-dsl checkpoint of format {CHECKPOINT_FORMAT}")
    older = found != CHECKPOINT_FORMAT
    parts = OLD_AGENT_PARTS if older else AGENT_PARTS if agent_only else TRAINING_PARTS
    _require_parts(state, path, parts)
    trainer = session.trainer
    try:
        if agent_only:
            trainer.load_agent_state(state if older else state["trainer"])
        else:
            trainer.load_state_dict(state["trainer"])
            _restore_run_state(session, state["run"])
    except StateMismatch as error:
        raise SessionError(
            f"{path} does not match the agent of {session.rule_file.name} ({error.detail}); "
            "was the rule file edited after training?"
        ) from None
    except TrainingError as error:
        raise SessionError(f"{path}: {error}") from None
    except (KeyError, TypeError, ValueError, AttributeError, IndexError, RuntimeError) as error:
        raise SessionError(
            f"{path} is damaged ({type(error).__name__}: {error}); "
            "use the other checkpoint (--checkpoint) or start a new run"
        ) from None


def _restore_run_state(session: Session, run: dict) -> None:
    session.best = (float(run["best"]), float(run["best_return"]))
    if int(run.get("eval_episodes", -1)) > 0:  # the next evaluations compare alike
        session.kept_eval_episodes = int(run["eval_episodes"])


# --- the loop ---------------------------------------------------------------------------


def train(session: Session, on_update: Callable[[dict], None] | None = None) -> list[dict]:
    """Train to the budget, writing metrics and checkpoints; returns the metric rows."""
    rows: list[dict] = []
    metrics_path = session.directory / "metrics.csv"
    writer_state: dict = {}
    plan = evaluation_plan(session)
    if plan.evaluates and session.evaluator is None:  # forked before the board's thread starts
        session.evaluator = make_vector_env(session.program, plan.episodes, session.env_keywords)
    board = open_board(session.directory, session.trainer.steps)
    began, steps_at_start = time.perf_counter(), session.trainer.steps
    last_saved = [time.monotonic()]
    evaluating_s = [0.0]

    def choose_best() -> dict:
        started = time.perf_counter()
        try:
            return _choose_best(session)
        finally:
            evaluating_s[0] += time.perf_counter() - started

    def record(row: dict) -> None:
        rows.append(row)
        now = time.monotonic()
        every, seconds = session.config.checkpoint_every, session.config.checkpoint_seconds
        due = session.trainer.update % every == 0 or now - last_saved[0] >= seconds
        update, last = session.trainer.update, session.config.updates
        evaluating = plan.evaluates and (plan.due(update) or update == last)  # the end too
        row.update(choose_best() if evaluating else UNEVALUATED)
        append_metrics(metrics_path, row, writer_state, durable=due)
        if board is not None:
            board.log(row)
        if due:
            save_checkpoint(session, "latest.pt")
            last_saved[0] = now
        if on_update is not None:
            on_update({**row, "evaluation_s": evaluating_s[0]})

    try:
        training_s = run(session.trainer, record)
        if not plan.evaluates:
            save_checkpoint(session, "best.pt")  # nothing to choose by: the last weights
        elif not rows:  # resumed at its end: the final state competes still
            choose_best()
    except TrainingError as error:
        latest = session.checkpoints / "latest.pt"
        kept = f"; the last good checkpoint is {latest}" if latest.exists() else ""
        raise TrainingError(f"{error}{kept}") from None
    finally:
        if board is not None:
            board.close()
        if session.evaluator is not None:
            with contextlib.suppress(Exception):  # an error or Ctrl-C already on its way
                session.evaluator.close()
            session.evaluator = None
    session.timing = Timing(
        session.trainer.steps - steps_at_start,
        training_s,
        evaluating_s[0],
        time.perf_counter() - began,
    )
    save_checkpoint(session, "latest.pt")  # after the choice: a resume knows the best so far
    if board is not None:
        board.raise_failure()  # after the checkpoints: a logging failure loses no training
    return rows


UNEVALUATED = {"eval_success": math.nan, "eval_return": math.nan}


def _choose_best(session: Session) -> dict:
    """Evaluate on fresh episodes; keep `best.pt` if success, then return, is the highest."""
    episodes = evaluation_plan(session).episodes
    if session.evaluator is None:  # its own envs, kept for every evaluation of the run
        session.evaluator = make_vector_env(session.program, episodes, session.env_keywords)
    evaluation = evaluate_run(session, episodes, seed=EVAL_SEED, env=session.evaluator)
    score = (evaluation.success_rate, evaluation.mean_return)
    if score > session.best:
        session.best = score
        save_checkpoint(session, "best.pt")
    return {"eval_success": score[0], "eval_return": score[1]}


def evaluate_run(
    session: Session, episodes: int = 200, seed: int = 10_000, greedy=False, env=None, **hooks
):
    """Success and option usage over `episodes` fresh episodes of the run's environment,
    on `env` (a vector env of `episodes` environments) or on envs made for the purpose."""
    from .evaluate import evaluate

    own = env is None
    if own:
        env = make_vector_env(session.program, episodes, session.env_keywords)
    rule = session.env_keywords.get(SUCCESS.name, "auto")
    try:
        return evaluate(
            session.trainer.agent, env, episodes, seed, greedy, success_rule=rule, **hooks
        )
    finally:
        if own:
            env.close()
