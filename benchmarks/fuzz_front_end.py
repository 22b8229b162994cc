"""Fuzz the front end harder than the test suite does, and report the count and rate.

python benchmarks/fuzz_front_end.py --count 100000 --seed 7
"""

from __future__ import annotations

import argparse
import random
import time
from pathlib import Path

from nudge_dsl.fuzzing import exercise, mutants
from nudge_dsl.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent
_ALPHABET = "abXY_09 .,:-()[]=\"%/*\\+\n'@;\tnot "


def random_texts(count: int, seed: int):
    rng = random.Random(seed)
    for _ in range(count):
        size = rng.randrange(120)
        yield SourceFile("fuzz.pl", "".join(rng.choice(_ALPHABET) for _ in range(size)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100_000, help="inputs in all")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    corpus = [
        SourceFile.read(p)
        for p in sorted([*ROOT.glob("rules/*.pl"), *ROOT.glob("tests/golden/*.pl")])
    ]
    mutated = args.count * 9 // 10
    inputs = [*mutants(corpus, mutated, args.seed), *random_texts(args.count - mutated, args.seed)]
    start = time.perf_counter()
    violations, crashes = [], []
    for source in inputs:
        try:
            violation = exercise(source)
        except Exception as error:  # counted and shown: any traceback is a bug
            crashes.append((source, error))
            continue
        if violation is not None:
            violations.append(violation)
    elapsed = time.perf_counter() - start
    random_count = len(inputs) - mutated
    print(f"inputs:      {len(inputs)} ({mutated} corpus mutants, {random_count} random texts)")
    print(f"tracebacks:  {len(crashes)}")
    print(f"violations:  {len(violations)} (spans out of range, or formatting changing meaning)")
    print(f"time:        {elapsed:.1f} s ({len(inputs) / elapsed:.0f} inputs/s)")
    for source, error in crashes[:3]:
        print(f"  {type(error).__name__}: {error}\n  {source.text!r}")
    for violation in violations[:3]:
        print(f"  {violation.problem}\n  {violation.source.text!r}")
    raise SystemExit(1 if violations or crashes else 0)


if __name__ == "__main__":
    main()
