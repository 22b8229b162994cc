"""A run's metrics.csv: one row per update, appended as training goes, read back as
numbers, and cut back to the checkpoint on resume (the rows after it rerun)."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

from nudge_dsl.errors import UserError
from nudge_dsl.files import atomic_write


class MetricsError(UserError, RuntimeError):
    """metrics.csv cannot be read or written; the message names the line at fault."""


def metric_rows(directory: Path) -> list[dict]:
    """A run's metrics.csv as rows of numbers (NaN where a figure is undefined)."""
    rows = []
    for row in logged_rows(directory / "metrics.csv"):
        row.pop("__line__")
        rows.append({key: float(value) if value else math.nan for key, value in row.items()})
    return rows


def logged_rows(path: Path, upto: int | None = None) -> list[dict]:
    """metrics.csv as rows with their line numbers; with `upto`, only the rows up to that
    update (what follows reruns, whatever it holds); a row cut short by a kill is dropped."""
    lines = _metric_lines(path)
    if not lines:
        return []
    header = next(csv.reader(lines[:1]))
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if upto is not None and rows and int(rows[-1]["update"]) >= upto:
            break
        if not line.strip():
            continue
        values = next(csv.reader([line]))
        row = {**dict(zip(header, values, strict=False)), "__line__": number}
        if upto is not None and _update_after(row, upto):
            break
        _number(row, "update", path, integer=True)
        if len(values) != len(header):
            raise MetricsError(
                f"{path}:{number}: {len(values)} values where the header names {len(header)}; "
                "delete or mend that line"
            )
        rows.append(row)
    return rows


def _update_after(row: dict, upto: int) -> bool:
    try:
        return int(row.get("update", "")) > upto
    except ValueError:
        return False  # not a number: reported as such, since it comes before the checkpoint


def _metric_lines(path: Path) -> list[str]:
    """The whole lines of metrics.csv; the last one is dropped when a kill cut it short."""
    if not path.is_file():
        return []
    lines = _read_text(path).splitlines(keepends=True)
    if lines and not lines[-1].endswith("\n"):
        lines.pop()  # the write a kill interrupted; that update reruns
    return lines


def _number(row: dict, column: str, path: Path, integer: bool = False) -> float:
    text = row.get(column)
    try:
        if text == "" and not integer:
            return math.nan
        return int(text) if integer else float(text)
    except (TypeError, ValueError):
        raise MetricsError(
            f"{path}:{row['__line__']}: `{text}` in column `{column}` is not a number; "
            "delete or mend that line"
        ) from None


def _read_text(path: Path) -> str:
    """Bytes that are not UTF-8 read as U+FFFD: reported only in a row that is kept."""
    return path.read_bytes().decode("utf-8", "replace")


def trim_metrics(path: Path, update: int) -> None:
    """Drop rows logged after the checkpoint (a kill between checkpoints): they rerun."""
    if not path.is_file():
        return
    lines = _metric_lines(path)
    kept = logged_rows(path, upto=update)
    text = "".join(lines[:1] + [lines[r["__line__"] - 1] for r in kept])
    try:
        with atomic_write(path) as handle:
            handle.write(text)  # no header yet: the next row writes one
    except OSError as error:
        raise MetricsError(f"cannot rewrite {path} ({error.strerror}); is the disk full?") from None


def append_metrics(path: Path, row: dict, state: dict, durable: bool) -> None:
    """One row of metrics.csv; `durable` puts it on disk before the checkpoint that counts it."""
    try:
        new = not path.exists() or path.stat().st_size == 0
        with path.open("a", newline="", encoding="utf-8") as handle:
            fields = state.setdefault("fields", list(row))
            writer = csv.DictWriter(handle, fieldnames=fields, extrasaction="ignore")
            if new:
                writer.writeheader()
            writer.writerow(row)
            if durable:
                handle.flush()
                os.fsync(handle.fileno())
    except OSError as error:
        raise MetricsError(f"cannot write {path} ({error.strerror}); is the disk full?") from None
