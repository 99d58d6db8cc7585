"""What a backend returns: values and, when they come from shots, standard errors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Estimate"]


@dataclass(frozen=True)
class Estimate:
    """Values from a backend and, when they come from shots, their standard errors."""

    values: np.ndarray
    """``(N, 2**n)`` probabilities or ``(N, K)`` expectation values."""
    stderr: np.ndarray | None = None
    """Standard errors of ``values`` (same shape); ``None`` for exact values."""
    shots: int | None = None
    """Shots per row the values come from, as the primitive returned them; ``None`` if exact."""
