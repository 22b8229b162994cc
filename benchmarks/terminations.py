"""Learned terminators on MeetingRoom without goals: ξ (the thesis's regulariser) against
the deliberation cost η (Harb et al. 2018), beside the options with goals.

    python benchmarks/terminations.py [--steps 300000] [--seeds 0] [--cost 0.05]

The goal-free rule file is rules/meetingroom.pl with every `until` and `within` removed,
so each option ends by its learned terminator. Prints, per variant and seed, the final
evaluation (200 episodes) and each option's mean execution length over the last 20
updates: termination collapse shows as lengths near 1.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import tempfile
import time
from pathlib import Path

from nudge_dsl import ast
from nudge_dsl.formatter import format_program
from nudge_dsl.parser import parse
from nudge_dsl.source import SourceFile
from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent


def without_goals(path: Path) -> str:
    program = parse(SourceFile.read(str(path))).program
    clauses = tuple(
        dataclasses.replace(c, goal=(), timeout=None, keywords=_plain(c.keywords))
        if isinstance(c, ast.OptionDecl)
        else c
        for c in program.clauses
    )
    return format_program(dataclasses.replace(program, clauses=clauses))


def _plain(keywords: tuple[ast.Keyword, ...]) -> tuple[ast.Keyword, ...]:
    """The keywords that still apply without a goal (the intrinsic reward's need one)."""
    return tuple(k for k in keywords if k.name not in ("bonus", "step_cost", "extrinsic"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--cost", type=float, default=0.05, help="the deliberation cost η")
    args = parser.parse_args()
    variants = (
        ("goals (rules/meetingroom.pl)", None, {}),
        ("no goals, ξ = −0.2 (thesis)", "plain", {}),
        (
            f"no goals, ξ = 0, η = {args.cost:g}",
            "plain",
            {"termination_regularizer": "0", "deliberation_cost": str(args.cost)},
        ),
    )
    with tempfile.TemporaryDirectory() as folder:
        plain = Path(folder) / "meetingroom_no_goals.pl"
        plain.write_text(without_goals(ROOT / "rules" / "meetingroom.pl"))
        for name, kind, overrides in variants:
            rule_file = plain if kind else ROOT / "rules" / "meetingroom.pl"
            for seed in args.seeds:
                config = load(None, overrides, total_steps=args.steps, seed=seed)
                run = sessions.create(rule_file, config, Path(folder) / "runs")
                start = time.perf_counter()
                rows = sessions.train(run)
                seconds = time.perf_counter() - start
                lengths = {
                    k[7:]: _mean(r[k] for r in rows[-20:])
                    for k in rows[-1]
                    if k.startswith("length_")
                }
                evaluation = sessions.evaluate_run(run, 200)
                shown = ", ".join(f"{k} {v:.1f}" for k, v in lengths.items())
                print(f"{name}, seed {seed} ({seconds:.0f} s): {evaluation}")
                print(f"  mean option length (last 20 updates): {shown}")


def _mean(values) -> float:
    defined = [v for v in values if not math.isnan(v)]
    return sum(defined) / len(defined) if defined else math.nan


if __name__ == "__main__":
    main()
