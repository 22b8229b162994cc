"""What clamping soft-or exponents at EXP_FLOOR (−80) buys: forward time with and without it.

    python benchmarks/exp_floor.py [--objects 1000] [--batch 1024] [--repeats 20]

With γ = 0.01 a row 0.87 below its group's maximum has exp((x − m)/γ) < e^−87, a float32
denormal, which CPUs compute on a slow path; such a term is below float32 resolution next
to the maximum's 1, so the clamp changes no output. Prints the median forward, and
forward with backward, of the N-enemy program (compile_scaling.py) in both semantics,
with and without the clamp, interleaved, and the largest output difference.
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from pathlib import Path

import torch
from compile_scaling import rule_file

from nudge_dsl.compiler import compile_file, reasoner


def forward_ms(program, obs) -> float:
    start = time.perf_counter()
    with torch.no_grad():
        program(obs)
    return (time.perf_counter() - start) * 1e3


def backward_ms(program, obs) -> float:
    start = time.perf_counter()
    program(obs).sum().backward()
    return (time.perf_counter() - start) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=1_000)
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    torch.manual_seed(0)
    obs = torch.rand(args.batch, 2 * args.objects, requires_grad=True)
    with torch.no_grad():  # mostly far away: zeros
        obs[:, : args.objects] = (obs[:, : args.objects] > 0.9).float()
    floors = {"clamped at -80": reasoner.EXP_FLOOR, "no clamp": -math.inf}
    print(f"N = {args.objects:,} enemies, batch {args.batch}, {torch.get_num_threads()} threads")
    with tempfile.TemporaryDirectory() as folder:
        path = rule_file(Path(folder), args.objects)
        for semantics in ("nsfr", "default"):
            program = compile_file(str(path), semantics=semantics)
            for label, measure in (("forward", forward_ms), ("with backward", backward_ms)):
                times = {name: [] for name in floors}
                outputs = {}
                for _ in range(args.repeats):
                    for name, floor in floors.items():
                        reasoner.EXP_FLOOR = floor
                        times[name].append(measure(program, obs))
                        with torch.no_grad():
                            outputs[name] = program(obs)
                reasoner.EXP_FLOOR = floors["clamped at -80"]
                medians = {name: statistics.median(t) for name, t in times.items()}
                difference = (outputs["clamped at -80"] - outputs["no clamp"]).abs().max()
                print(
                    f"{semantics:>7} {label:>13}: "
                    + ", ".join(f"{name} {ms:.1f} ms" for name, ms in medians.items())
                    + f"; ratio {medians['no clamp'] / medians['clamped at -80']:.2f}×"
                    + f", largest output difference {difference.item():.3g}"
                )


if __name__ == "__main__":
    main()
