from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _circuits import random_template

MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"
"""The Moving AI benchmark files, vendored with their origin and licence (README.md there)."""


@pytest.fixture
def movingai() -> Path:
    return MOVINGAI


@pytest.fixture(scope="module")
def template():
    """A random 8-qubit, 40-parameter template."""
    return random_template()


@pytest.fixture(scope="module")
def rows():
    """1000 parameter rows for ``template``."""
    return np.random.default_rng(1).uniform(-np.pi, np.pi, (1000, 40))
