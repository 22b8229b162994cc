"""The text of a `nudge check-env` report: a table of valuations, then the problems."""

from __future__ import annotations

import math

from .env_check import EnvReport


def report_text(report: EnvReport) -> str:
    if report.observations == 0:  # it could not run: no table to show
        lines = [f"environment {report.environment}: it did not run, so no valuation was called"]
        lines += [f"error: {problem}" for problem in report.problems]
        return "\n".join(lines) + "\n"
    lines = [
        f"environment {report.environment}: {report.observation_size} observation values, "
        f"{len(report.actions)} actions ({', '.join(report.actions)})",
        f"{report.observations} observations from random steps",
        "",
    ]
    header = ("valuation", "K", "shape", "dtype", "min", "max", "> 0.5", "")
    table = [header] + [
        (
            row.name,
            str(row.groundings),
            row.shape,
            row.dtype,
            _number(row.low),
            _number(row.high),
            _share(row.true_share),
            "error" if row.problem else (f"note: {row.note}" if row.note else "ok"),
        )
        for row in report.valuations
    ]
    widths = [max(len(r[i]) for r in table) for i in range(len(header))]
    for row in table:
        cells = [
            c.ljust(w) if i in (0, 2, 3, 7) else c.rjust(w)
            for i, (c, w) in enumerate(zip(row, widths, strict=True))
        ]
        lines.append("  ".join(cells).rstrip())
    if not report.valuations:
        lines.append("(the rule file declares no valuations)")
    problems = [*report.problems, *(r.problem for r in report.valuations if r.problem)]
    lines.append("")
    lines += [f"note: {note}" for note in report.notes]
    lines += [f"error: {problem}" for problem in problems]
    verdict = "the contract holds" if report.ok else f"{len(problems)} error(s)"
    count = len(report.valuations)
    lines.append(f"{count} valuation{'' if count == 1 else 's'} checked: {verdict}")
    return "\n".join(lines) + "\n"


def _number(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.3g}"


def _share(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.0%}"
