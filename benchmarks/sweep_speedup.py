"""The same sweep on local Ray and one trial after another, timed side by side.

    python benchmarks/sweep_speedup.py [SWEEP.toml] [--cpus-per-trial 1]

By default benchmarks/sweeps/speedup.toml: 2 variants × 2 seeds at 300,000 steps, each
trial one torch thread. Prints each backend's wall time (Ray's start included), the
ratio, and whether both gave the same evaluations, trial by trial.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from nudge_dsl.training.sweep import RESULT_FILE, TRIALS_DIR, create_sweep, run_sweep

ROOT = Path(__file__).resolve().parent.parent


def timed(sweep_file: Path, out: Path, backend: str, cpus: float) -> tuple[float, Path]:
    directory = create_sweep(sweep_file, out)
    start = time.perf_counter()
    records = run_sweep(directory, backend=backend, cpus_per_trial=cpus)
    seconds = time.perf_counter() - start
    failed = [r.trial for r in records if r.state != "done"]
    if failed:
        raise SystemExit(f"{backend}: trials failed: {failed}")
    return seconds, directory


def evaluations(directory: Path) -> dict[str, dict]:
    found = {}
    for trial in sorted((directory / TRIALS_DIR).iterdir()):
        found[trial.name] = json.loads((trial / RESULT_FILE).read_text())["evaluation"]
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "sweep", nargs="?", type=Path, default=ROOT / "benchmarks/sweeps/speedup.toml"
    )
    parser.add_argument("--cpus-per-trial", type=float, default=1.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        ray_seconds, on_ray = timed(args.sweep, Path(folder) / "ray", "ray", args.cpus_per_trial)
        serial_seconds, serial = timed(args.sweep, Path(folder) / "serial", "serial", 1.0)
        same = evaluations(on_ray) == evaluations(serial)
    cpus = f"{args.cpus_per_trial:g} CPU per trial"
    print(f"sweep {args.sweep.name}: Ray (local, {cpus}) against serial")
    print(f"  ray     {ray_seconds:8.1f} s")
    print(f"  serial  {serial_seconds:8.1f} s")
    print(f"  ratio   {ray_seconds / serial_seconds:8.2f} (Ray's wall time over serial's)")
    print(f"  same evaluations trial by trial: {same}")


if __name__ == "__main__":
    main()
