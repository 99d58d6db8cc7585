from __future__ import annotations

from pathlib import Path

import pytest

MOVINGAI = Path(__file__).resolve().parents[1].parent / "shared" / "conformance" / "movingai"


@pytest.fixture
def movingai() -> Path:
    if not (MOVINGAI / "arena.map").exists():
        pytest.skip(f"Moving AI files not found in {MOVINGAI}")
    return MOVINGAI
