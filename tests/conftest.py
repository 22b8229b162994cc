from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHIPPED_RULES = sorted((ROOT / "rules").glob("*.pl"))
GOLDEN_RULES = sorted((ROOT / "tests" / "golden").glob("*.pl"))


@pytest.fixture
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def trained_run(tmp_path_factory) -> Path:
    """A run directory of a tiny ω-NUDGE training (2,048 steps), shared by report tests."""
    from nudge_dsl.training import session as sessions
    from nudge_dsl.training.config import load

    config = load(None, None, total_steps=2048, num_envs=16, seed=3)
    run = sessions.create(ROOT / "rules" / "meetingroom.pl", config, tmp_path_factory.mktemp("run"))
    sessions.train(run)
    return run.directory
