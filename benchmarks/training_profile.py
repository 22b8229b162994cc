"""Where a training step's time goes, part by part, in the trainer's own process.

The env steps in-process here (`vector = "sync"`) so that its share is measured too;
each part is timed around the agent's own calls during real updates of `nudge train`'s
defaults. Milliseconds per environment step (per vector step divided by the envs):

    python benchmarks/training_profile.py rules/freeway.pl rules/seaquest.pl [--steps 16384]
    python benchmarks/training_profile.py rules/meetingroom.pl --envs 16
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import torch

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

PARTS = {  # part: the agent methods it times
    "valuations + logic forward (meta policy)": ("meta_inputs", "meta_log_probs"),
    "goals (valuations of `until`)": ("goals_reached",),
    "option networks (acting)": ("option_outputs",),
    "meta critic": ("meta_value",),
}


def timed(spent: dict, name: str, function):
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            spent[name] += time.perf_counter() - start

    return wrapper


def profile(
    rule_file: Path, steps: int, folder: Path, envs: int | None = None
) -> tuple[dict, int, int]:
    config = load(None, {"eval_budget": "0"}, total_steps=steps, num_envs=envs)
    run = sessions.create(rule_file, config, folder, {"vector": "sync"})
    spent: dict[str, float] = defaultdict(float)
    trainer, agent = run.trainer, run.trainer.agent
    for part, methods in PARTS.items():
        for method in methods:
            setattr(agent, method, timed(spent, part, getattr(agent, method)))
    trainer.env.step = timed(spent, "environment step", trainer.env.step)
    trainer.learn = timed(spent, "PPO update (all epochs)", trainer.learn)
    trainer.collect = timed(spent, "rollout in all", trainer.collect)
    try:
        start = time.perf_counter()
        while trainer.update < config.updates:
            trainer.learn(trainer.collect())
            trainer.report()
        spent["training in all"] = time.perf_counter() - start
    finally:
        run.close()
    inside = sum(spent[p] for p in (*PARTS, "environment step"))
    spent["rollout: sampling, hierarchy, bookkeeping"] = spent["rollout in all"] - inside
    return spent, trainer.steps, config.num_envs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rule_files", nargs="+", type=Path)
    parser.add_argument("--steps", type=int, default=16_384)
    parser.add_argument("--envs", type=int, default=None, help="num_envs (default: the default)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for rule_file in args.rule_files:
            results[rule_file.name] = profile(rule_file, args.steps, Path(folder), args.envs)
    names = list(results)
    order = [
        "environment step", *PARTS, "rollout: sampling, hierarchy, bookkeeping",
        "rollout in all", "PPO update (all epochs)", "training in all",
    ]  # fmt: skip
    print(
        f"ms per environment step, {args.steps:,} steps of `nudge train` defaults, in-process envs"
    )
    print(f"{'part':<44}" + "".join(f"{name:>16}" for name in names))
    for part in order:
        cells = [1e3 * spent[part] / steps for spent, steps, _ in results.values()]
        print(f"{part:<44}" + "".join(f"{cell:>16.3f}" for cell in cells))
    envs = [str(envs) for _, _, envs in results.values()]
    print(f"{'(environments)':<44}" + "".join(f"{e:>16}" for e in envs))


if __name__ == "__main__":
    main()
