"""Fixtures of the backend tests: a random 8-qubit, 40-parameter template and 1000 rows."""

from __future__ import annotations

import numpy as np
import pytest
from _oracles import random_template


@pytest.fixture(scope="module")
def template():
    return random_template()


@pytest.fixture(scope="module")
def rows():
    return np.random.default_rng(1).uniform(-np.pi, np.pi, (1000, 40))
