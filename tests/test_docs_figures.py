"""No measured figure typed into the docs' prose: a time, a ratio or a percentage on a docs page
(or the README) is one that a published result under ``docs/results/`` holds, so that the prose
cannot go stale beside the results it describes. Prose includes a result's lines from there,
or says what it says without the figure."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]

_NUMBER = r"\d[\d,]*(?:\.\d+)?"
_RANGE = rf"({_NUMBER}(?:\s?[-–]\s?{_NUMBER})?)"
FIGURE = re.compile(
    rf"(?<![\w.,-]){_RANGE}\s?(s|ms|x|%|min|minutes|seconds|h|hours|times)(?!\w)"
    rf"|(?<![\w.,-])(\d+\.\d{{2,}}(?:\s?[-–]\s?\d+\.\d{{2,}})?)(?![\w.])"
)
"""A measured figure: a number or a range of two, then a unit of time, ``x``, ``%`` or
``times``; or a number of two decimals or more (a measured value, printed rounded)."""


def figures(text: str) -> set[tuple[str, str]]:
    """Each (number, unit) of ``text``'s figures, a range's two ends apart (unit "" for a
    bare decimal)."""
    found = set()
    for m in FIGURE.finditer(text):
        numbers, unit = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), "")
        found |= {(n, unit) for n in re.split(r"\s?[-–]\s?", numbers)}
    return found


def _prose(page: Path) -> str:
    return re.sub(r"```.*?```", "", page.read_text(), flags=re.S)  # commands and their output aside


def _held(text: str) -> set[tuple[str, str]]:
    """The figures of a result file, and each decimal value it holds at 2-4 decimals (prose
    quotes a value rounded)."""
    rounded = {
        (f"{float(x):.{d}f}", "") for x in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", text) for d in (2, 3, 4)
    }
    return figures(text) | rounded


HELD = set().union(
    *(
        _held(p.read_text(errors="ignore"))
        for p in RESULTS.rglob("*")
        if p.suffix in {".txt", ".md", ".csv", ".json"}
    )
)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_figure_on_a_page_is_one_a_published_result_holds(page):
    typed = [m.group(0) for m in FIGURE.finditer(_prose(page)) if not figures(m.group(0)) <= HELD]
    assert typed == [], f"{page.name}: figures no file under docs/results holds: {typed}"


def test_the_figure_rule_finds_what_it_is_for():
    assert figures("took 13-17 s, 2.3x faster, 95 % of it, 1.8-3.7 times; 8,010 problems, ratio 1.026") == {
        ("13", "s"), ("17", "s"), ("2.3", "x"), ("95", "%"), ("1.8", "times"), ("3.7", "times"), ("1.026", "")
    }  # fmt: skip
    assert figures("qubits 0-3, p = 1, FakeFez's 156 qubits, python3.11, version 0.51.0") == set()
    assert ("17.1", "s") not in HELD  # the figure a stale sentence once typed
