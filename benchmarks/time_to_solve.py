"""Wall seconds from scratch to 95% evaluation success on MeetingRoom 1×4 (rules/meetingroom.pl),
for `nudge train`'s default schedule and each preset, over seeds, in one run.

Training runs as `nudge train` runs it; every `--check` seconds of training it stops the
clock and evaluates the current weights on 100 fresh episodes (sampled, as `nudge eval`
does). The time to solve is the training time up to the first evaluation at or above
the target; the evaluations' own time is reported apart. Each run's budget (`total_steps`,
which sets the learning-rate decay) is `--budget`; a run that has not solved within it,
or within `--cap` seconds of training, counts as not solved (its time shows as `>` the
training seconds it spent).

    python benchmarks/time_to_solve.py [--seeds 0 1 2] [--cap 300] [--check 3]
    python benchmarks/time_to_solve.py --schedule wide "num_envs=256 steps_per_update=4096"
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import torch

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import PRESETS, load
from nudge_dsl.training.optionppo import run

ROOT = Path(__file__).resolve().parent.parent
RULE_FILE = ROOT / "rules" / "meetingroom.pl"
TARGET = 0.95
EPISODES = 100
EVAL_SEED = 90_000  # apart from training's and the evaluations that choose best.pt


class Solved(Exception):
    pass


@dataclass(frozen=True)
class Outcome:
    schedule: str
    seed: int
    solved: bool
    training_s: float  # to the first evaluation at the target (or the cap)
    steps: int
    success: float  # at that evaluation (or the best seen)
    evaluating_s: float


def solve(
    schedule: str, preset: str | None, overrides: dict, seed: int, args: argparse.Namespace
) -> Outcome:
    settings = {"evaluations": "0", "total_steps": str(args.budget), **overrides}
    config = load(None, settings, preset=preset, seed=seed)  # the budget sets the lr decay
    cap, check = args.cap, args.check
    with tempfile.TemporaryDirectory() as folder:
        session = sessions.create(args.rule_file, config, Path(folder))
        trainer = session.trainer
        clock = {"training": 0.0, "evaluating": 0.0, "since_check": 0.0, "best": 0.0}
        last = [time.perf_counter()]

        def on_update(row: dict) -> None:
            now = time.perf_counter()
            spent = now - last[0]
            clock["training"] += spent
            clock["since_check"] += spent
            if clock["since_check"] >= check or clock["training"] >= cap:
                clock["since_check"] = 0.0
                start = time.perf_counter()
                result = sessions.evaluate_run(session, EPISODES, seed=EVAL_SEED + seed)
                clock["evaluating"] += time.perf_counter() - start
                clock["best"] = max(clock["best"], result.success_rate)
                if result.success_rate >= TARGET or clock["training"] >= cap:
                    clock["success"] = result.success_rate
                    raise Solved
            last[0] = time.perf_counter()

        try:
            run(trainer, on_update)
            result = sessions.evaluate_run(session, EPISODES, seed=EVAL_SEED + seed)
            clock["success"] = result.success_rate  # the budget ran out first
        except Solved:
            pass
        finally:
            session.close()
    solved = clock.get("success", 0.0) >= TARGET
    return Outcome(
        schedule,
        seed,
        solved,
        clock["training"],
        trainer.steps,
        clock.get("success", clock["best"]),
        clock["evaluating"],
    )


def parse_overrides(text: str) -> dict:
    return dict(item.split("=", 1) for item in text.split())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--cap", type=float, default=300.0, help="training seconds per run")
    parser.add_argument("--check", type=float, default=3.0, help="training seconds per check")
    parser.add_argument("--budget", type=int, default=1_000_000, help="total_steps of each run")
    parser.add_argument("--rule-file", type=Path, default=RULE_FILE, help="a MeetingRoom 1×4 file")
    parser.add_argument(
        "--schedule", nargs=2, action="append", metavar=("NAME", "SETTINGS"), default=None,
        help='instead of the default and the presets: a named "key=value ..." schedule',
    )  # fmt: skip
    parser.add_argument("--preset", default=None, help="under --schedule: the preset to start from")
    args = parser.parse_args()
    torch.set_num_threads(1)
    if args.schedule:
        schedules = [(name, args.preset, parse_overrides(text)) for name, text in args.schedule]
    else:
        schedules = [("default", None, {})] + [(name, name, {}) for name in PRESETS]
    print(
        f"MeetingRoom 1×4 from scratch to {TARGET:.0%} success on {EPISODES} fresh episodes; "
        f"checks every {args.check:g} s of training, capped at {args.cap:g} s; "
        f"{time.strftime('%Y-%m-%d')}"
    )
    header = f"{'schedule':<12}{'seed':>5}{'solved':>8}{'train s':>10}{'steps':>11}"
    print(header + f"{'success':>9}{'eval s':>8}", flush=True)
    outcomes: dict[str, list[Outcome]] = {}
    for seed in args.seeds:  # seeds outermost: the schedules meet the same machine load
        for name, preset, overrides in schedules:
            outcome = solve(name, preset, overrides, seed, args)
            outcomes.setdefault(name, []).append(outcome)
            shown = f"{outcome.training_s:.1f}" if outcome.solved else f">{outcome.training_s:.0f}"
            print(
                f"{name:<12}{seed:>5}{'yes' if outcome.solved else 'no':>8}{shown:>10}"
                f"{outcome.steps:>11,}{outcome.success:>9.0%}{outcome.evaluating_s:>8.1f}",
                flush=True,
            )
    print("\nmedian wall seconds to solve (training only; a run not solved counts as never)")
    medians = {
        name: statistics.median(o.training_s if o.solved else math.inf for o in runs)
        for name, runs in outcomes.items()
    }
    reference = medians.get("default", math.inf)
    for name, runs in outcomes.items():
        median = medians[name]
        steps = statistics.median(o.steps for o in runs)
        known = math.isfinite(median) and math.isfinite(reference)
        ratio = f"   {reference / median:.1f}× the default" if known else ""
        shown = f"{median:.1f} s" if math.isfinite(median) else "never"
        solved = sum(o.solved for o in runs)
        print(f"{name:<12}{shown:>10}  {steps:>11,.0f} steps  {solved}/{len(runs)} solved{ratio}")


if __name__ == "__main__":
    main()
