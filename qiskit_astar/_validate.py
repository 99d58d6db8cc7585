"""One wording for the checks of numeric settings: ``"<what> must be <rule>, got <value>."``.

A value of the wrong type raises ``TypeError``; a number outside its range ``ValueError``.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import numbers
from typing import Any

__all__ = ["check_flag", "check_int", "check_real", "fields_dict"]


def _rule(low: float | None, high: float | None, *, low_open: bool = False) -> str:
    if low is not None and high is not None:
        return f"in {'(' if low_open else '['}{low:g}, {high:g}]"
    if low is not None:
        return f"{'>' if low_open else '>='} {low:g}"
    if high is not None:
        return f"<= {high:g}"
    return "finite"


def check_int(value: object, what: str, *, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int; ``TypeError`` unless it is an integer, ``ValueError`` outside [low, high].

    Example:
        >>> check_int(3, "QAOAConfig.p", low=1)
        3
        >>> check_int(0, "QAOAConfig.p", low=1)
        Traceback (most recent call last):
        ...
        ValueError: QAOAConfig.p must be an integer >= 1, got 0.

    """
    rule = _rule(low, high)
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what} must be an integer {rule}, got {type(value).__name__} {value!r}.")
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        raise ValueError(f"{what} must be an integer {rule}, got {value!r}.")
    return v


def check_real(
    value: object,
    what: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """``value`` as a finite float in the range; ``TypeError`` for a non-number.

    Example:
        >>> check_real(0, "CQRWConfig.time", low=0, low_open=True)
        Traceback (most recent call last):
        ...
        ValueError: CQRWConfig.time must be > 0, got 0.

    """
    rule = _rule(low, high, low_open=low_open)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what} must be a number {rule}, got {type(value).__name__} {value!r}.")
    v = float(value)
    bad = not math.isfinite(v)
    bad |= low is not None and (v <= low if low_open else v < low)
    bad |= high is not None and v > high
    if bad:
        raise ValueError(f"{what} must be {rule if rule != 'finite' else 'a finite number'}, got {value!r}.")
    return v


def check_flag(value: object, what: str) -> bool:
    """``value`` if it is a bool, else ``TypeError``."""
    if not isinstance(value, bool):
        raise TypeError(f"{what} must be True or False, got {type(value).__name__} {value!r}.")
    return value


def fields_dict(config: Any) -> dict[str, Any]:
    """Every field of a frozen config dataclass, JSON-ready (enums as their values, tuples as
    lists): what reports record and cache keys hash, so a field added later is in both
    without anyone remembering to add it.
    """

    def plain(value: Any) -> Any:
        if isinstance(value, enum.Enum):
            return value.value
        if isinstance(value, (tuple, list)):
            return [plain(v) for v in value]
        if isinstance(value, numbers.Integral) and not isinstance(value, bool):
            return int(value)
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            return float(value)
        return value

    return {f.name: plain(getattr(config, f.name)) for f in dataclasses.fields(config)}
