from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHIPPED_RULES = sorted((ROOT / "rules").glob("*.pl"))
GOLDEN_RULES = sorted((ROOT / "tests" / "golden").glob("*.pl"))


@pytest.fixture
def root() -> Path:
    return ROOT
