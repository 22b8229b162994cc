"""`nudge sweep`: every trial of a sweep file as an ordinary run directory, run one after
another (`serial`) or as Ray tasks of `cpus_per_trial` CPUs each (`ray`).

A sweep directory holds `sweep.toml` (the resolved sweep), `trials.csv` (each trial's
state, written whole after every change) and `trials/<trial>/`, one run directory per
trial with its `evaluation.json` once done. A trial resumes from its latest checkpoint
wherever it stopped: a failure, a killed worker, Ctrl-C.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import shutil
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import tomllib

from ..errors import UserError
from ..files import atomic_write
from .sweep_spec import SweepSpec, Trial, read_sweep

SWEEP_FILE, TRIALS_FILE, TRIALS_DIR, RESULT_FILE = (
    "sweep.toml",
    "trials.csv",
    "trials",
    "evaluation.json",
)
STATES = ("pending", "running", "done", "failed", "interrupted")
RAY_HINT = "Ray is the [ray] extra: pip install 'nudge-dsl[ray]', or use --backend serial"


class SweepError(UserError, RuntimeError):
    """A sweep directory or backend that cannot be used; the message says why."""


@dataclass(frozen=True)
class TrialRecord:
    """One row of trials.csv."""

    trial: str
    variant: str
    seed: int
    state: str = "pending"
    run_dir: str = ""
    error: str = ""
    success: float = float("nan")
    mean_return: float = float("nan")
    steps_per_s: float = float("nan")
    wall_s: float = float("nan")


def create_sweep(sweep_file: Path, out: Path, spec: SweepSpec | None = None) -> Path:
    """A new sweep directory under `out` for the sweep file (or `spec`, a sweep made from
    it), its trials all pending."""
    spec = spec or read_sweep(sweep_file)
    try:
        tomllib.loads(spec.to_toml())  # what --resume reads back must parse
    except tomllib.TOMLDecodeError as error:
        raise SweepError(f"{sweep_file}: the resolved sweep is not TOML: {error}") from None
    directory = out / f"{sweep_file.stem}-{time.strftime('%Y%m%d-%H%M%S')}"
    try:
        (directory / TRIALS_DIR).mkdir(parents=True, exist_ok=False)
    except OSError as error:
        raise SweepError(f"cannot create the sweep directory {directory}: {error}") from None
    (directory / SWEEP_FILE).write_text(spec.to_toml(), encoding="utf-8")
    write_records(directory, [_record(directory, t) for t in spec.trials()])
    return directory


def open_sweep(directory: Path, check_files: bool = True) -> tuple[SweepSpec, list[TrialRecord]]:
    """The sweep and its trials' records; `check_files=False` to read a moved sweep."""
    if not (directory / SWEEP_FILE).is_file():
        raise SweepError(f"{directory}: not a sweep directory (no {SWEEP_FILE})")
    spec = read_sweep(directory / SWEEP_FILE, check_files)
    known = {r.trial: r for r in read_records(directory)}
    records = [known.get(t.name, _record(directory, t)) for t in spec.trials()]
    return spec, records


def run_sweep(
    directory: Path,
    backend: str = "ray",
    address: str | None = None,
    cpus_per_trial: float = 1.0,
    on_change: Callable[[TrialRecord], None] | None = None,
) -> list[TrialRecord]:
    """Run every trial not yet done; each failure is recorded and the others go on."""
    spec, records = open_sweep(directory)
    by_name = {r.trial: r for r in records}
    todo = [t for t in spec.trials() if by_name[t.name].state != "done"]

    def update(record: TrialRecord) -> None:
        by_name[record.trial] = record
        write_records(directory, list(by_name.values()))
        if on_change is not None:
            on_change(record)

    run = _run_serial if backend == "serial" else _run_ray
    if backend not in ("serial", "ray"):
        raise SweepError(f"unknown backend `{backend}`: use ray or serial")
    kwargs = {} if backend == "serial" else {"address": address, "cpus": cpus_per_trial}
    try:
        run(directory, spec, todo, by_name, update, **kwargs)
    except KeyboardInterrupt:  # the trials keep their checkpoints: `--resume` goes on
        for record in list(by_name.values()):
            if record.state == "running":
                update(replace(record, state="interrupted", error="stopped by Ctrl-C"))
        raise
    return list(by_name.values())


def run_trial(directory: Path, spec: SweepSpec, trial: Trial) -> dict:
    """Train one trial to its budget (resuming its run directory if it has one), then
    evaluate its best checkpoint on fresh episodes and write evaluation.json."""
    from . import session as sessions
    from .config import load
    from .metrics import metric_rows

    run_dir = directory / TRIALS_DIR / trial.name
    start = time.perf_counter()
    if (run_dir / "checkpoints" / "latest.pt").is_file():
        run = sessions.resume(run_dir)
    else:
        shutil.rmtree(run_dir, ignore_errors=True)  # a half-made directory from a crash
        config = load(None, dict(trial.variant.settings), total_steps=spec.steps, seed=trial.seed)
        run = sessions.create(trial.variant.rule_file, config, run_dir.parent, name=trial.name)
    try:
        sessions.train(run)
    finally:
        run.close()
    best = sessions.open_run(run_dir, "best", run.config.threads)
    evaluation = sessions.evaluate_run(best, spec.eval_episodes) if spec.eval_episodes else None
    rows = metric_rows(run_dir)
    result = {
        "trial": trial.name,
        "variant": trial.variant.name,
        "seed": trial.seed,
        "steps": run.trainer.steps,
        "steps_per_s": rows[-1]["steps_per_s"] if rows else float("nan"),
        "wall_s": time.perf_counter() - start,
        "evaluation": evaluation.as_dict() if evaluation is not None else None,
        "best": {"success": run.best[0], "return": run.best[1]},
    }
    (run_dir / RESULT_FILE).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    return result


def _run_serial(directory, spec, todo, by_name, update) -> None:
    for trial in todo:
        update(replace(by_name[trial.name], state="running", error=""))
        try:
            result = run_trial(directory, spec, trial)
        except KeyboardInterrupt:
            raise
        except Exception as error:  # the trial's own failure: recorded, the sweep goes on
            update(_failed(by_name[trial.name], error))
            continue
        update(_done(by_name[trial.name], result))


def _run_ray(directory, spec, todo, by_name, update, address, cpus) -> None:
    try:
        import ray
    except ImportError:
        raise SweepError(RAY_HINT) from None
    if not ray.is_initialized():
        try:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as error:
            raise SweepError(f"cannot start or join Ray at {address or 'local'}: {error}") from None
    task = ray.remote(num_cpus=cpus, max_retries=0)(_trial_task)
    pending = {}
    for trial in todo:  # an absolute path: workers do not share the driver's folder
        pending[task.remote(str(directory.resolve()), trial)] = trial
        update(replace(by_name[trial.name], state="running", error=""))
    try:
        while pending:
            finished, _ = ray.wait(list(pending), num_returns=1)
            trial = pending.pop(finished[0])
            try:
                result = ray.get(finished[0])
            except Exception as error:  # a trial that raised, or a worker that died
                update(_failed(by_name[trial.name], error))
                continue
            update(_done(by_name[trial.name], result))
    except KeyboardInterrupt:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise


def _trial_task(directory: str, trial: Trial) -> dict:
    """One trial inside a Ray worker: one torch thread, as training defaults to."""
    return run_trial(Path(directory), read_sweep(Path(directory) / SWEEP_FILE), trial)


def _record(directory: Path, trial: Trial) -> TrialRecord:
    run_dir = os.path.join(TRIALS_DIR, trial.name)
    return TrialRecord(trial.name, trial.variant.name, trial.seed, run_dir=run_dir)


def _done(record: TrialRecord, result: dict) -> TrialRecord:
    evaluation = result["evaluation"] or {}
    return replace(
        record,
        state="done",
        error="",
        success=evaluation.get("success_rate", float("nan")),
        mean_return=evaluation.get("mean_return", float("nan")),
        steps_per_s=result["steps_per_s"],
        wall_s=result["wall_s"],
    )


def _failed(record: TrialRecord, error: BaseException) -> TrialRecord:
    cause = getattr(error, "cause", None)  # a Ray task's error wraps the trial's own
    if isinstance(cause, BaseException):
        error = cause
    lines = traceback.format_exception_only(type(error), error)
    message = re.sub(r"\x1b\[[0-9;]*m", "", " ".join(lines))  # no terminal colours
    return replace(record, state="failed", error=" ".join(message.split())[:500])


def write_records(directory: Path, records: list[TrialRecord]) -> None:
    """trials.csv, replaced whole, so a reader never sees half of it."""
    buffer = io.StringIO()
    names = list(TrialRecord.__dataclass_fields__)
    writer = csv.DictWriter(buffer, fieldnames=names, lineterminator="\n")
    writer.writeheader()
    for record in records:
        writer.writerow(asdict(record))
    with atomic_write(directory / TRIALS_FILE) as handle:
        handle.write(buffer.getvalue())


def read_records(directory: Path) -> list[TrialRecord]:
    path = directory / TRIALS_FILE
    if not path.is_file():
        return []
    with path.open(encoding="utf-8", newline="") as handle:
        rows = list(csv.DictReader(handle))
    kinds = {name: field.type for name, field in TrialRecord.__dataclass_fields__.items()}
    records = []
    for row in rows:
        values = {}
        for name, text in row.items():
            kind = kinds.get(name)
            if kind in ("int", int):
                values[name] = int(text)
            elif kind in ("float", float):
                values[name] = float(text) if text else float("nan")
            elif kind is not None:
                values[name] = text
        records.append(TrialRecord(**values))
    return records
