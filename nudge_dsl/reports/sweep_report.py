"""`nudge sweep report`: one row per variant, over its seeds, from the trials'
evaluation.json files: success and return as mean ± 1.96 standard errors (1.96 · s / √n,
the normal approximation results.md uses; with 3 seeds Student's t would widen it 2.2×),
steps/s, and each option's mean execution length."""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
from dataclasses import asdict, dataclass
from pathlib import Path

from nudge_dsl.training.sweep import RESULT_FILE, TRIALS_DIR, open_sweep


@dataclass(frozen=True)
class VariantSummary:
    variant: str
    rule_file: str
    settings: str
    trials: int
    done: int
    per_seed_success: tuple[float, ...]
    success: float
    success_interval: float
    mean_return: float
    return_interval: float
    steps_per_s: float
    option_lengths: tuple[tuple[str, float], ...]


def summarise(directory: Path) -> list[VariantSummary]:
    spec, records = open_sweep(directory, check_files=False)
    summaries = []
    for variant in spec.variants:
        results = []
        for record in records:
            path = directory / TRIALS_DIR / record.trial / RESULT_FILE
            if record.variant == variant.name and record.state == "done" and path.is_file():
                results.append(json.loads(path.read_text(encoding="utf-8")))
        evaluations = [r["evaluation"] for r in results if r.get("evaluation")]
        success = [e["success_rate"] for e in evaluations]
        returns = [e["mean_return"] for e in evaluations]
        lengths: dict[str, list[float]] = {}
        for evaluation in evaluations:
            for option in evaluation.get("options", []):
                if option.get("mean_length") is not None:
                    lengths.setdefault(option["name"], []).append(option["mean_length"])
        summaries.append(
            VariantSummary(
                variant.name,
                str(variant.rule_file),
                " ".join(f"{k}={v}" for k, v in variant.settings),
                sum(r.variant == variant.name for r in records),
                len(results),
                tuple(success),
                *_mean_interval(success),
                *_mean_interval(returns),
                _mean([r["steps_per_s"] for r in results]),
                tuple((name, statistics.mean(v)) for name, v in lengths.items()),
            )
        )
    return summaries


def _mean_interval(values: list[float]) -> tuple[float, float]:
    if not values:
        return math.nan, math.nan
    if len(values) == 1:
        return values[0], math.nan
    return statistics.mean(values), 1.96 * statistics.stdev(values) / math.sqrt(len(values))


def _mean(values: list[float]) -> float:
    defined = [v for v in values if not math.isnan(v)]
    return statistics.mean(defined) if defined else math.nan


def _pm(mean: float, half: float, percent: bool) -> str:
    if math.isnan(mean):
        return "–"
    if percent:
        return f"{mean:.1%}" + ("" if math.isnan(half) else f" ± {half:.1%}")
    return f"{mean:.3f}" + ("" if math.isnan(half) else f" ± {half:.3f}")


def _cells(row: VariantSummary) -> list[str]:
    return [
        row.variant,
        f"{row.done}/{row.trials}",
        " / ".join(f"{s:.1%}" for s in row.per_seed_success) or "–",
        _pm(row.success, row.success_interval, True),
        _pm(row.mean_return, row.return_interval, False),
        "–" if math.isnan(row.steps_per_s) else f"{row.steps_per_s:,.0f}",
        ", ".join(f"{name} {length:.1f}" for name, length in row.option_lengths) or "–",
    ]


HEADER = [
    "variant",
    "done",
    "success per seed",
    "success ± 1.96 SE",
    "return ± 1.96 SE",
    "steps/s",
    "option lengths",
]


def markdown(rows: list[VariantSummary]) -> str:
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(_cells(row)) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def as_csv(rows: list[VariantSummary]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    names = [n for n in VariantSummary.__dataclass_fields__ if n not in ("option_lengths",)]
    writer.writerow([*names, "option_lengths"])
    for row in rows:
        data = asdict(row)
        values = [
            " ".join(f"{v:.6g}" for v in data[n]) if n == "per_seed_success" else data[n]
            for n in names
        ]
        lengths = " ".join(f"{name}={length:.6g}" for name, length in row.option_lengths)
        writer.writerow([*values, lengths])
    return buffer.getvalue()


def as_json(rows: list[VariantSummary]) -> str:
    def plain(value):
        if isinstance(value, float) and math.isnan(value):
            return None
        if isinstance(value, list | tuple):
            return [plain(v) for v in value]
        return value

    data = []
    for row in rows:
        item = {k: plain(v) for k, v in asdict(row).items() if k != "option_lengths"}
        item["option_lengths"] = {name: length for name, length in row.option_lengths}
        data.append(item)
    return json.dumps(data, indent=2) + "\n"


def rich_table(rows: list[VariantSummary], title: str):
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    for index, name in enumerate(HEADER):
        table.add_column(name, justify="left" if index in (0, 6) else "right")
    for row in rows:
        table.add_row(*_cells(row))
    return table
