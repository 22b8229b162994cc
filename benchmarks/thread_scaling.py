"""Where a second torch thread pays: the time of one option-MLP training step (forward,
backward, Adam) and of one reasoner forward pass, with 1 and N threads, side by side, on a
quiet machine. Training defaults to one thread; this shows the sizes at which `--threads`
is worth it.

    python benchmarks/thread_scaling.py [--threads 2] [--repeats 20]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile_scaling import rule_file, timed

from nudge_dsl.compiler import compile_file


def mlp_step(hidden: int, batch: int):
    """One PPO-style minibatch step of a 58 → hidden → hidden → 6 MLP."""
    torch.manual_seed(0)
    net = torch.nn.Sequential(
        torch.nn.Linear(58, hidden),
        torch.nn.Tanh(),
        torch.nn.Linear(hidden, hidden),
        torch.nn.Tanh(),
        torch.nn.Linear(hidden, 6),
    )
    optimizer = torch.optim.Adam(net.parameters(), lr=1e-3)
    inputs = torch.randn(batch, 58)

    def step() -> None:
        optimizer.zero_grad()
        net(inputs).logsumexp(1).mean().backward()
        optimizer.step()

    return step


def reasoner_forward(objects: int, batch: int, folder: Path):
    program = compile_file(str(rule_file(folder, objects)))
    obs = torch.rand(batch, 2 * objects)

    def step() -> None:
        with torch.no_grad():
            program(obs)

    return step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        cases = [
            (f"MLP {h}×{h}, batch {b} (training step)", mlp_step(h, b))
            for h, b in ((64, 256), (64, 4096), (256, 256), (256, 4096), (1024, 4096))
        ]
        cases += [
            (
                f"reasoner, {n:,} objects, batch 1024 (forward)",
                reasoner_forward(n, 1024, Path(folder)),
            )
            for n in (100, 1_000, 10_000)
        ]
        print(f"{'case':48s}{'1 thread':>11s}{f'{args.threads} threads':>11s}  speed-up")
        for label, step in cases:
            torch.set_num_threads(1)
            one = timed(step, args.repeats)
            torch.set_num_threads(args.threads)
            many = timed(step, args.repeats)
            print(f"{label:48s}{one * 1e3:9.2f}ms{many * 1e3:9.2f}ms  {one / many:6.2f}×")
    torch.set_num_threads(1)


if __name__ == "__main__":
    main()
