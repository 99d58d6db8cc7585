"""Wall times as the benchmarks report them: every repeat kept, printed as min / median / max,
and ratios taken side by side (the functions take turns, so a noisy machine hits them alike)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Spread:
    """The wall times of repeated calls."""

    seconds: tuple[float, ...]

    @property
    def min(self) -> float:
        return min(self.seconds)

    @property
    def median(self) -> float:
        return statistics.median(self.seconds)

    @property
    def max(self) -> float:
        return max(self.seconds)

    def text(self, spec: str = ".3f") -> str:
        """``min / median / max``."""
        return f"{self.min:{spec}} / {self.median:{spec}} / {self.max:{spec}}"


def timed(fn: Callable[[], Any], repeat: int) -> tuple[Spread, Any]:
    """The wall times of ``repeat`` calls of ``fn``, and its last result."""
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return Spread(tuple(times)), out


def side_by_side(fns: Sequence[Callable[[], Any]], rounds: int = 7, budget: float = 0.03) -> list[Spread]:
    """Per function, the mean time per call in each of ``rounds`` rounds; the functions take
    turns within each round, and fast calls are looped to fill about ``budget`` seconds."""
    number = []
    for fn in fns:
        t = time.perf_counter()
        fn()
        number.append(max(1, int(budget / max(time.perf_counter() - t, 1e-9))))
    per_round: list[list[float]] = [[] for _ in fns]
    for _ in range(rounds):
        for i, fn in enumerate(fns):
            t = time.perf_counter()
            for _ in range(number[i]):
                fn()
            per_round[i].append((time.perf_counter() - t) / number[i])
    return [Spread(tuple(s)) for s in per_round]
