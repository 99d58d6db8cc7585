"""Runs over many problems: the Moving AI conformance check and the paper's experiment."""

from __future__ import annotations

from .conformance import ScenReport, check_scen
from .report import PAPER_RESULTS, SummaryRow, markdown_report, summarize, write_outputs
from .reproduction import (
    GRID_START,
    GRID_START_PARAM,
    PAPER_PLANNERS,
    Cell,
    PlannerCell,
    ReproductionSettings,
    reproduce,
    run_cell,
)

__all__ = [
    "GRID_START",
    "GRID_START_PARAM",
    "PAPER_PLANNERS",
    "PAPER_RESULTS",
    "Cell",
    "PlannerCell",
    "ReproductionSettings",
    "ScenReport",
    "SummaryRow",
    "check_scen",
    "markdown_report",
    "reproduce",
    "run_cell",
    "summarize",
    "write_outputs",
]
