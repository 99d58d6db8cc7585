from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely

from qiskit_astar import SCENARIOS, Environment, experiments
from qiskit_astar.cli import main
from qiskit_astar.experiments import ReproductionSettings, reproduce, summarize, write_outputs

SETTINGS = ReproductionSettings(scenarios=("20-17", "20-35"), seeds=(0, 1), backend="exact")


@pytest.fixture(scope="module")
def cells():
    return reproduce(SETTINGS)


def test_lengths_are_the_lengths_of_the_paths(cells):
    for cell in cells:
        env = Environment.from_geojson(cell["environment"])
        assert abs(env.density - SCENARIOS[cell["scenario"]].density) <= 0.01
        for name, r in cell["planners"].items():
            xy = np.asarray(r["path"])
            assert r["length"] == pytest.approx(np.hypot(*np.diff(xy, axis=0).T).sum())
            segs = shapely.linestrings(np.stack((xy[:-1], xy[1:]), axis=1))
            assert not shapely.intersects(segs, env.union).any(), name
            assert r["length"] >= r["exact_length"] - 1e-9
            assert r["optimal_length"] >= r["exact_length"] - 1e-9
        assert cell["planners"]["euclidean"]["length"] == pytest.approx(
            cell["planners"]["euclidean"]["optimal_length"]
        )


def test_summary_and_outputs(cells, tmp_path):
    rows = summarize(cells, SETTINGS.planners)
    assert len(rows) == 2 * 4
    qaoa = [r for r in rows if r["planner"] == "qaoa" and r["scenario"] == "20-17"][0]
    assert qaoa["paper_length"] == 28.67 and qaoa["seeds"] == 2
    written = write_outputs(cells, SETTINGS, tmp_path)
    names = {p.name for p in written}
    assert {
        "reproduction.csv",
        "reproduction.json",
        "reproduction.md",
        "summary.png",
        "scenario-20-17.png",
    } <= names
    md = (tmp_path / "reproduction.md").read_text()
    assert "Audit" in md and "| 20-17 | 22.63 |" in md


def test_audit_flags_the_impossible_paper_length():
    rows = [
        {
            "scenario": "20-30",
            "planner": "euclidean",
            "straight_line": math.dist((2, 2), (18, 18)),
            "optimal_length": 24.0,
            "exact_length": 23.0,
            "expansions": 10,
            "perfect_expansions": 5,
            "seconds": 0.1,
            "density": 0.3,
            "length_mean": 24.0,
            "length_std": 0.0,
            "length_min": 24.0,
            "length_max": 24.0,
            "ratio": 1.0,
            "heuristic_evaluations": 1,
            "jobs": 0,
            "circuits": 0,
            "shots": 0,
            "paper_length": None,
            "paper_seconds": None,
        }
    ]
    md = experiments.markdown_report(rows, SETTINGS)
    line = [ln for ln in md.splitlines() if "| 20-30 |" in ln and "21.71" in ln][0]
    assert "no path is that short" in line


def test_parallel_equals_serial(cells):
    par = reproduce(SETTINGS, jobs=2)
    for a, b in zip(cells, par, strict=True):
        assert (a["scenario"], a["seed"]) == (b["scenario"], b["seed"])
        for name in SETTINGS.planners:
            assert a["planners"][name]["path"] == b["planners"][name]["path"]
            assert a["planners"][name]["length"] == b["planners"][name]["length"]


def test_interrupt_keeps_finished_cells_and_resume_runs_the_rest(tmp_path, monkeypatch):
    real = experiments.run_cell
    calls = []

    def flaky(scenario, seed, settings):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append((scenario, seed))
        return real(scenario, seed, settings)

    monkeypatch.setattr(experiments, "run_cell", flaky)
    with pytest.raises(KeyboardInterrupt):
        reproduce(SETTINGS, out=tmp_path)
    assert len(list((tmp_path / "cells").glob("*.json"))) == 2
    calls.clear()
    monkeypatch.setattr(experiments, "run_cell", lambda *a: calls.append(a[:2]) or real(*a))
    done = reproduce(SETTINGS, out=tmp_path, resume=True)
    assert len(done) == 4 and calls == [("20-35", 0), ("20-35", 1)]


def test_cli_reproduce(capsys, tmp_path):
    code = main(
        [
            "reproduce",
            "--scenarios",
            "20-17",
            "--planners",
            "influence,euclidean",
            "--out",
            str(tmp_path),
            "--json",
        ]
    )
    out, _ = capsys.readouterr()
    rows = json.loads(out)
    assert code == 0 and [r["planner"] for r in rows] == ["influence", "euclidean"]
    assert (tmp_path / "summary.png").exists()
    code = main(["reproduce", "--scenarios", "99-9"])
    assert code == 2 and "unknown scenario '99-9'" in capsys.readouterr().err
    assert main(["reproduce", "--resume"]) == 2
