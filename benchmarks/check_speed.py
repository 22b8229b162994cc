"""How fast `nudge check` answers: wall time of whole commands, as a person runs them, beside
`ruff check` on a Python package of the project, median of N runs each, interleaved; then one
check of a 20,000-rule derived chain written top-down (the worst order for type inference).

    python benchmarks/check_speed.py [--runs 10] [--chain 20000]

Targets: `nudge check rules/meetingroom.pl` ≤ 0.4 s (median of 10, idle machine); the chain
≤ 5 s.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADER = (
    ":- env meetingroom with n_buildings = 1, n_floors = 4.\n:- type agent = [agent].\n"
    ":- valuation on_target_floor(agent).\n"
)


def wall(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, cwd=ROOT, check=False, capture_output=True)
    return time.perf_counter() - start


def nudge(*args: str) -> list[str]:
    script = shutil.which("nudge", path=str(Path(sys.executable).parent))
    return [script, *args] if script else [sys.executable, "-m", "nudge_dsl.cli", *args]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--chain", type=int, default=20_000)
    args = parser.parse_args()
    ruff = shutil.which("ruff", path=str(Path(sys.executable).parent)) or "ruff"
    contenders = {
        "nudge check rules/meetingroom.pl": nudge("check", "rules/meetingroom.pl"),
        "nudge --help": nudge("--help"),
        "ruff check nudge_dsl/checks": [ruff, "check", "--no-cache", "nudge_dsl/checks"],
    }
    for command in contenders.values():
        wall(command)  # warm the disk cache (and lark's table cache) first
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for _ in range(args.runs):
        for name, command in contenders.items():
            times[name].append(wall(command))
    print(f"{'command':36s}{'median s':>10s}{'best s':>9s}")
    for name, measured in times.items():
        print(f"{name:36s}{statistics.median(measured):10.3f}{min(measured):9.3f}")
    nudge_median = statistics.median(times["nudge check rules/meetingroom.pl"])
    ruff_median = statistics.median(times["ruff check nudge_dsl/checks"])
    print(f"nudge check / ruff check: {nudge_median / ruff_median:.1f}× (target: nudge ≤ 0.4 s)")
    with tempfile.TemporaryDirectory() as folder:
        chain = Path(folder) / "chain.pl"
        n = args.chain
        rules = "".join(f"p{i}(X) :- p{i + 1}(X).\n" for i in range(n))
        chain.write_text(HEADER + rules + f"p{n}(X) :- on_target_floor(X).\n")
        seconds = wall(nudge("check", str(chain)))
    print(f"nudge check on a {n:,}-rule chain written top-down: {seconds:.2f} s (target ≤ 5 s)")


if __name__ == "__main__":
    main()
