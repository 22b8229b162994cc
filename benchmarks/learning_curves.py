"""Learning curves of the agents at equal budgets, as the sweep files in benchmarks/sweeps/.

    python benchmarks/learning_curves.py [--task meetingroom] [--steps N] [--seeds 0 1 2]
    python benchmarks/learning_curves.py --task keydoor --steps 500000 --backend ray
    python benchmarks/learning_curves.py --agents "ω-NUDGE" "NUDGE flat"   # names start so

Each task is a sweep file (`meetingroom` is equal_budget.toml); this runs it through
`nudge sweep` with the budget and seeds given, keeps the sweep directory under `--out`
(for `nudge plot DIR` and `nudge sweep report DIR`), and prints the report as markdown.
The same without this script: `nudge sweep benchmarks/sweeps/TASK.toml`.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from nudge_dsl.reports.sweep_report import markdown, summarise
from nudge_dsl.training.sweep import create_sweep, run_sweep
from nudge_dsl.training.sweep_spec import read_sweep

SWEEPS = Path(__file__).resolve().parent / "sweeps"
FILES = {"meetingroom": "equal_budget.toml"}


def main() -> None:
    tasks = sorted(
        {p.stem for p in SWEEPS.glob("*.toml") if p.stem not in ("equal_budget", "speedup")}
        | set(FILES)
    )
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=tasks, default="meetingroom")
    parser.add_argument("--steps", type=int, default=None, help="the sweep file's by default")
    parser.add_argument("--seeds", type=int, nargs="+", default=None)
    parser.add_argument("--agents", nargs="+", default=None, help="names starting so")
    parser.add_argument("--backend", choices=("serial", "ray"), default="serial")
    parser.add_argument("--out", type=Path, default=Path("sweeps"))
    args = parser.parse_args()
    sweep_file = SWEEPS / FILES.get(args.task, f"{args.task}.toml")
    spec = read_sweep(sweep_file)
    variants = tuple(
        v for v in spec.variants if args.agents is None or v.name.startswith(tuple(args.agents))
    )
    if not variants:
        parser.error(f"no agent starts with {args.agents}: {[v.name for v in spec.variants]}")
    spec = dataclasses.replace(
        spec,
        variants=variants,
        steps=args.steps or spec.steps,
        seeds=tuple(args.seeds) if args.seeds else spec.seeds,
    )
    directory = create_sweep(sweep_file, args.out, spec)
    print(f"sweep directory: {directory}")
    for record in run_sweep(directory, backend=args.backend):
        if record.state != "done":
            print(f"{record.trial}: {record.state}: {record.error}")
    print(markdown(summarise(directory)), end="")


if __name__ == "__main__":
    main()
