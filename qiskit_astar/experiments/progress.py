"""A study's progress: a bar on a terminal, else a line now and then, and no plan's own warning.

A study (``reproduce``, ``scen``) runs many plans; each plan alone warns once when its remaining
rows would take long, which inside a study says nothing about the study (a one-seed FakeFez
reproduction printed six such warnings). The study reports its own progress instead: the cells
or problems done and the time left at the rate so far.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from types import TracebackType
from typing import Any

from ..planner import within_study

__all__ = ["REPORT_SECONDS", "StudyProgress", "within_study"]

REPORT_SECONDS = 30.0
"""Without a bar, a study reports its progress at most this often."""


def _duration(seconds: float) -> str:
    minutes, s = divmod(round(seconds), 60)
    return f"{minutes} min {s:02d} s" if minutes else f"{s} s"


class StudyProgress:
    """``total`` units of a study (``unit``: "cell", "problem"): a tqdm bar on stderr when
    ``bar``, else through ``report`` (None: silent) a line at most every :data:`REPORT_SECONDS`
    with the units done and the time left at the rate so far.
    """

    def __init__(
        self,
        total: int,
        unit: str,
        *,
        bar: bool,
        report: Callable[[str], None] | None,
        clock: Any = time.monotonic,
    ) -> None:
        self.total, self.unit, self.done = total, unit, 0
        self._report, self._clock = report, clock
        self._start = self._last = clock()
        self._bar = None
        if bar and total:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=f"{unit}s", unit=unit, file=sys.stderr)

    def update(self, n: int = 1) -> None:
        """``n`` more units done."""
        self.done += n
        if self._bar is not None:
            self._bar.update(n)
            return
        now = self._clock()
        if self._report is None or self.done >= self.total or now - self._last < REPORT_SECONDS:
            return
        self._last = now
        spent = now - self._start
        left = spent / self.done * (self.total - self.done)
        self._report(
            f"{self.unit}s: {self.done} of {self.total} done in {_duration(spent)}; "
            f"about {_duration(left)} left at this rate"
        )

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

    def __enter__(self) -> StudyProgress:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
