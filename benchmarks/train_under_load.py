"""`nudge train` on a machine with other work running: the speed of the README's command with
default settings while two busy processes of this benchmark's own share the cores, as a
share of its speed on the quiet machine, measured side by side in one run. The same is
measured with `--threads N` (what torch would take by default) for contrast, and for a
pure-Python loop, whose share under the same load is the ceiling for any one-thread
program: with two busy processes on two cores, fair scheduling gives each of the three
two thirds of a core.

    python benchmarks/train_under_load.py [--steps 100000] [--rounds 1] [--threads 2]

Prints wall time and steps/s per setting and the loaded/unloaded ratio; the target is
≥ 70% with the default (one thread).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BUSY = "import time\nend = time.monotonic() + {seconds}\nwhile time.monotonic() < end: pass\n"


@contextmanager
def busy_processes(count: int, seconds: float):
    """`count` processes spinning on a core each; they stop by themselves after `seconds`."""
    spinners = [
        subprocess.Popen([sys.executable, "-c", BUSY.format(seconds=seconds)]) for _ in range(count)
    ]
    try:
        time.sleep(0.5)  # let them reach the cores
        yield
    finally:
        for spinner in spinners:
            spinner.kill()
            spinner.wait()


CEILING = "total = 0\nfor i in range(40_000_000):\n    total += i\n"


def ceiling_seconds() -> float:
    """A one-thread pure-Python loop: the most any one-thread program can keep under load."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", CEILING], check=True)
    return time.perf_counter() - start


def train_seconds(steps: int, threads: int | None, folder: Path) -> float:
    command = [sys.executable, "-m", "nudge_dsl.cli", "train", "rules/meetingroom.pl"]
    command += ["--steps", str(steps), "--out", str(folder)]
    if threads is not None:
        command += ["--threads", str(threads)]
    environment = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    start = time.perf_counter()
    subprocess.run(command, cwd=ROOT, env=environment, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--busy", type=int, default=2, help="busy processes for the load")
    args = parser.parse_args()
    settings = [("default (1 thread)", None), (f"--threads {args.threads}", args.threads)]
    settings.append(("one-thread ceiling", "ceiling"))
    times: dict[tuple[str, bool], list[float]] = {}
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.rounds):  # interleaved, so host drift falls on every setting alike
            for label, threads in settings:
                for loaded in (False, True):

                    def measure(threads=threads):
                        if threads == "ceiling":
                            return ceiling_seconds()
                        return train_seconds(args.steps, threads, Path(folder))

                    if loaded:
                        with busy_processes(args.busy, seconds=1800):
                            seconds = measure()
                    else:
                        seconds = measure()
                    times.setdefault((label, loaded), []).append(seconds)
                    state = "loaded" if loaded else "quiet"
                    print(f"  {label:20s} {state:7s} {seconds:6.1f} s", flush=True)
    print(f"\nnudge train rules/meetingroom.pl --steps {args.steps:,} (median of {args.rounds})")
    print(
        f"{'setting':22s}{'quiet s':>9s}{'loaded s':>10s}{'quiet/s':>10s}{'loaded/s':>10s}  ratio"
    )
    for label, threads in settings:
        quiet = statistics.median(times[(label, False)])
        loaded = statistics.median(times[(label, True)])
        rates = (
            "         –         –"
            if threads == "ceiling"
            else f"{args.steps / quiet:10,.0f}{args.steps / loaded:10,.0f}"
        )
        print(f"{label:22s}{quiet:9.1f}{loaded:10.1f}{rates}  {quiet / loaded:5.0%}")
    print(f"(load: {args.busy} busy processes on {os.cpu_count()} cores; target ≥ 70% by default)")


if __name__ == "__main__":
    main()
