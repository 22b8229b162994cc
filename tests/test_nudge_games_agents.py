"""The shipped ω-NUDGE programs for NUDGE's games learn on a small budget (docs/results.md
has the 1M-step tables): the training return climbs well above its first updates'."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from nudge_dsl.training import session as sessions
from nudge_dsl.training.config import load

ROOT = Path(__file__).resolve().parent.parent
# the fast preset's schedule at an eighth of its envs, with NUDGE's γ (as results.md trains)
SCHEDULE = {
    "num_envs": 32,
    "steps_per_update": 256,
    "epochs": 4,
    "batch_size": 128,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "evaluations": 0,
}


def mean_return(rows: list[dict]) -> float:
    values = [row["return"] for row in rows if not math.isnan(row["return"])]
    return sum(values) / len(values)


@pytest.mark.parametrize(
    "game, steps, gain",
    [("getout", 40_960, 5.0), ("threefish", 81_920, 0.4)],
)
def test_the_shipped_program_learns(tmp_path: Path, game: str, steps: int, gain: float) -> None:
    config = load(None, None, total_steps=steps, seed=0, **SCHEDULE)
    rows = sessions.train(sessions.create(ROOT / "rules" / f"{game}.pl", config, tmp_path))
    first, last = mean_return(rows[:20]), mean_return(rows[-20:])
    assert last - first >= gain, (first, last)
