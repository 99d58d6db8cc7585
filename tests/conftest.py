from __future__ import annotations

from pathlib import Path

import pytest

MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"
"""The Moving AI benchmark files, vendored with their origin and licence (README.md there)."""


@pytest.fixture
def movingai() -> Path:
    return MOVINGAI
