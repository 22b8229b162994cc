"""Learning curves of the agents at equal budgets: MeetingRoom 1×4, FourRooms, KeyDoor, MiniGrid.

    python benchmarks/learning_curves.py [--steps 300000] [--seeds 0 1 2] [--out DIR]
    python benchmarks/learning_curves.py --agents "ω-NUDGE" "NUDGE flat"   # names start so
    python benchmarks/learning_curves.py --task keydoor --steps 500000 --seeds 0 1 2
    python benchmarks/learning_curves.py --task minigrid_doorkey --steps 150000 --seeds 0 1 2

Trains, on MeetingRoom, ω-NUDGE (options with goals, from scratch), ω-NUDGE over the
pretrained options, NUDGE flat, neural flat PPO and the neural hierarchy; on FourRooms
and KeyDoor, ω-NUDGE, NUDGE flat, neural flat PPO and the neural hierarchy over the same
options; on MiniGrid's DoorKey and UnlockPickup, ω-NUDGE and neural flat PPO on the same
object-centric observation. Each runs for `--steps`; prints training success
(mean over windows of updates) at tenths of the budget, the mean option execution
lengths, and a final evaluation on 200 fresh episodes; with several seeds, the mean
evaluation success with its 95% interval. `--out DIR` keeps the run directories, for
`nudge plot DIR/*`.
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from pathlib import Path

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
TASKS = {
    "meetingroom": (
        ("ω-NUDGE", "rules/meetingroom.pl", "logic"),
        ("ω-NUDGE, pretrained options", "rules/meetingroom_pretrained.pl", "logic"),
        ("NUDGE flat", "rules/meetingroom_flat.pl", "logic"),
        ("neural flat", "rules/meetingroom_flat.pl", "neural"),
        ("neural hierarchy", "rules/meetingroom.pl", "neural"),
    ),
    "fourrooms": (
        ("ω-NUDGE", "rules/fourrooms.pl", "logic"),
        ("NUDGE flat", "rules/fourrooms_flat.pl", "logic"),
        ("neural flat", "rules/fourrooms_flat.pl", "neural"),
        ("neural hierarchy", "rules/fourrooms.pl", "neural"),
    ),
    "keydoor": (
        ("ω-NUDGE", "rules/keydoor.pl", "logic"),
        ("NUDGE flat", "rules/keydoor_flat.pl", "logic"),
        ("neural flat", "rules/keydoor_flat.pl", "neural"),
        ("neural hierarchy", "rules/keydoor.pl", "neural"),
    ),
    "minigrid_doorkey": (
        ("ω-NUDGE", "rules/minigrid_doorkey.pl", "logic"),
        ("neural flat", "rules/minigrid_doorkey_flat.pl", "neural"),
    ),
    "minigrid_unlockpickup": (
        ("ω-NUDGE", "rules/minigrid_unlockpickup.pl", "logic"),
        ("neural flat", "rules/minigrid_unlockpickup_flat.pl", "neural"),
    ),
}


def windowed(rows: list[dict], key: str, parts: int = 10) -> list[float]:
    size = max(1, len(rows) // parts)
    means = []
    for start in range(0, size * parts, size):
        values = [r[key] for r in rows[start : start + size] if not math.isnan(r[key])]
        means.append(sum(values) / len(values) if values else math.nan)
    return means


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=sorted(TASKS), default="meetingroom")
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--out", type=Path, default=None, help="keep the run directories here")
    parser.add_argument(
        "--agents", nargs="+", default=None, help="only the agents whose names start so"
    )
    args = parser.parse_args()
    every = TASKS[args.task]
    agents = [a for a in every if args.agents is None or a[0].startswith(tuple(args.agents))]
    if not agents:
        parser.error(f"no agent name starts with {args.agents}; names: {[a[0] for a in every]}")
    print(f"{args.task}, {args.steps:,} steps per agent, seeds {args.seeds}")
    print("training success per tenth of the budget, then 200 evaluation episodes")
    with tempfile.TemporaryDirectory() as folder:
        out = args.out or Path(folder)
        for name, rule_file, meta in agents:
            successes = [
                train_one(name, rule_file, meta, args.steps, seed, out) for seed in args.seeds
            ]
            if len(successes) > 1:
                mean = statistics.mean(successes)
                half = 1.96 * statistics.stdev(successes) / math.sqrt(len(successes))
                print(f"  over {len(successes)} seeds: {mean:.1%} ± {half:.1%} (95% interval)")


def train_one(name: str, rule_file: str, meta: str, steps: int, seed: int, out: Path) -> float:
    config = load(None, None, total_steps=steps, seed=seed, meta=meta)
    run = sessions.create(ROOT / rule_file, config, out)
    start = time.perf_counter()
    rows = sessions.train(run)
    seconds = time.perf_counter() - start
    curve = " ".join(
        f"{v:4.0%}" if not math.isnan(v) else "  - " for v in windowed(rows, "success")
    )
    lengths = {k[7:]: _mean(r[k] for r in rows[-20:]) for k in rows[-1] if k.startswith("length_")}
    goals = {k[5:]: _mean(r[k] for r in rows[-20:]) for k in rows[-1] if k.startswith("goal_")}
    evaluation = sessions.evaluate_run(run, 200)
    print(
        f"\n{name} ({rule_file}, --meta {meta}, seed {seed}): {seconds:.0f} s, "
        f"{run.trainer.steps / seconds:,.0f} steps/s"
    )
    print(f"  success: {curve}")
    if lengths:
        print(
            "  mean option length (last 20 updates): "
            + ", ".join(f"{k} {v:.1f}" for k, v in lengths.items())
        )
    if goals:
        print(
            "  executions reaching their goal (last 20 updates): "
            + ", ".join(f"{k} {v:.0%}" for k, v in goals.items())
        )
    print(f"  evaluation: {evaluation}")
    return evaluation.success_rate


def _mean(values) -> float:
    """The mean of the defined values (an option that never ran in an update is NaN)."""
    defined = [v for v in values if not math.isnan(v)]
    return sum(defined) / len(defined) if defined else math.nan


if __name__ == "__main__":
    main()
