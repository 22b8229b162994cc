"""The compiled default semantics against clingo's answer sets on random stratified programs.

    python benchmarks/oracle_agreement.py                  # 3,000 programs, batch 4
    python benchmarks/oracle_agreement.py --programs 10000 --first 5000

Each program (tests/oracle.py: up to 8 constants per type, recursion, mutual recursion,
stratified negation, constants in heads and bodies) gets a batch of 0/1 valuations with
all rule weights 1. Prints the mismatches (an atom more than 1e-3 from its answer-set
value), the largest value of a false atom and the smallest of a true one.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from oracle import agreement, generate, random_rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--programs", type=int, default=3_000)
    parser.add_argument("--first", type=int, default=10_000, help="seed of the first program")
    parser.add_argument("--batch", type=int, default=4)
    args = parser.parse_args()
    start = time.perf_counter()
    mismatched, atoms, largest_false, smallest_true = 0, 0, 0.0, 1.0
    for seed in range(args.first, args.first + args.programs):
        rng = random.Random(seed)
        program = generate(rng)
        result = agreement(program, random_rows(program, rng, args.batch))
        atoms += result.atoms
        largest_false = max(largest_false, result.largest_false)
        smallest_true = min(smallest_true, result.smallest_true)
        if result.mismatches:
            mismatched += 1
            print(f"seed {seed}: {len(result.mismatches)} mismatches, e.g. {result.mismatches[0]}")
            print(program.text)
    seconds = time.perf_counter() - start
    print(
        f"{args.programs:,} programs, {atoms:,} atom values checked in {seconds:.0f} s: "
        f"{mismatched} programs with mismatches"
    )
    print(f"largest value of a false atom: {largest_false:.3g}")
    print(f"smallest value of a true atom: {smallest_true:.7f}")


if __name__ == "__main__":
    main()
