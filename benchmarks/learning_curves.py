"""Learning curves of the thesis's agents at equal budgets on MeetingRoom 1×4.

    python benchmarks/learning_curves.py [--steps 300000] [--seed 0]

Trains ω-NUDGE (options from scratch), ω-NUDGE over the pretrained options, NUDGE flat,
neural flat PPO and the neural hierarchy, each for `--steps`; prints training success
(mean over windows of updates) at tenths of the budget, the mean option execution
lengths, and a final evaluation on 200 fresh episodes.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
AGENTS = (
    ("ω-NUDGE", "rules/meetingroom.pl", "logic"),
    ("ω-NUDGE, pretrained options", "rules/meetingroom_pretrained.pl", "logic"),
    ("NUDGE flat", "rules/meetingroom_flat.pl", "logic"),
    ("neural flat", "rules/meetingroom_flat.pl", "neural"),
    ("neural hierarchy", "rules/meetingroom.pl", "neural"),
)


def windowed(rows: list[dict], key: str, parts: int = 10) -> list[float]:
    size = max(1, len(rows) // parts)
    means = []
    for start in range(0, size * parts, size):
        values = [r[key] for r in rows[start : start + size] if not math.isnan(r[key])]
        means.append(sum(values) / len(values) if values else math.nan)
    return means


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(f"MeetingRoom 1x4, {args.steps:,} steps per agent, seed {args.seed}")
    print("training success per tenth of the budget, then 200 evaluation episodes")
    with tempfile.TemporaryDirectory() as folder:
        for name, rule_file, meta in AGENTS:
            config = load(None, None, total_steps=args.steps, seed=args.seed, meta=meta)
            run = sessions.create(ROOT / rule_file, config, Path(folder))
            start = time.perf_counter()
            rows = sessions.train(run)
            seconds = time.perf_counter() - start
            curve = " ".join(
                f"{v:4.0%}" if not math.isnan(v) else "  - " for v in windowed(rows, "success")
            )
            lengths = {
                k[7:]: sum(r[k] for r in rows[-20:] if not math.isnan(r[k])) / 20
                for k in rows[-1]
                if k.startswith("length_")
            }
            evaluation = sessions.evaluate_run(run, 200)
            print(
                f"\n{name} ({rule_file}, --meta {meta}): {seconds:.0f} s, "
                f"{run.trainer.steps / seconds:,.0f} steps/s"
            )
            print(f"  success: {curve}")
            if lengths:
                print(
                    "  mean option length (last 20 updates): "
                    + ", ".join(f"{k} {v:.1f}" for k, v in lengths.items())
                )
            print(f"  evaluation: {evaluation}")


if __name__ == "__main__":
    main()
