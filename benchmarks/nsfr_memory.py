"""The cost report's estimate against the measured peak memory, per semantics.

    python benchmarks/nsfr_memory.py                          # N = 100, 300, 1,000 enemies
    python benchmarks/nsfr_memory.py --sizes 2000 --batch 256 --semantics nsfr

Each measurement runs in a fresh process: it compiles the N-enemy program of
compile_scaling.py, then runs one forward and backward at `--batch` with the
observation requiring grad, as neural valuations would. The program's peak is the peak
resident set size minus the resident size after importing torch; the ratio is the
estimate over that peak (1.0 is exact; the issue's bound is within 1.5× either way).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from compile_scaling import rule_file

from nudge_dsl.compiler import estimate, lower_file
from nudge_dsl.compiler.cost import format_bytes

CHILD = r"""
import json, resource, sys, torch
from nudge_dsl.compiler.reasoner import compile_file
torch.set_num_threads(1)
def rss():
    with open("/proc/self/status") as status:
        return next(int(l.split()[1]) * 1024 for l in status if l.startswith("VmRSS"))
base = rss()
path, semantics, batch, objects = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
program = compile_file(path, semantics=semantics)
obs = torch.rand(batch, 2 * objects, requires_grad=True)
program(obs).sum().backward()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps({"base": base, "peak": peak}))
"""


def measure(path: Path, semantics: str, batch: int, objects: int) -> dict:
    command = [sys.executable, "-c", CHILD, str(path), semantics, str(batch), str(objects)]
    output = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    return json.loads(output.splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 300, 1_000])
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--semantics", nargs="+", default=["nsfr", "default"])
    args = parser.parse_args()
    print(f"N-enemy program, forward + backward at batch {args.batch}, one process each")
    print(f"{'semantics':>9} {'N':>6} | {'estimate':>10} {'peak':>10} {'estimate/peak':>14}")
    with tempfile.TemporaryDirectory() as folder:
        for semantics in args.semantics:
            for objects in args.sizes:
                path = rule_file(Path(folder), objects)
                report = estimate(lower_file(str(path)), semantics)
                estimated = report.total_bytes(args.batch)
                measured = measure(path, semantics, args.batch, objects)
                peak = measured["peak"] - measured["base"]
                print(
                    f"{semantics:>9} {objects:>6,} | {format_bytes(estimated):>10} "
                    f"{format_bytes(peak):>10} {estimated / peak:>13.2f}×"
                )


if __name__ == "__main__":
    main()
