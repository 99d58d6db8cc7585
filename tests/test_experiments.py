from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely
from _figures import assert_figure

from qiskit_astar import SCENARIOS, experiments
from qiskit_astar.cli import main
from qiskit_astar.experiments import (
    ReproductionSettings,
    SummaryRow,
    check_scen,
    reproduce,
    summarize,
    write_outputs,
)
from qiskit_astar.experiments import reproduction as reproduction_module
from qiskit_astar.io import environment_from_geojson, load_movingai_scen

SETTINGS = ReproductionSettings(scenarios=("20-17", "20-35"), seeds=(0, 1), backend="exact")


@pytest.fixture(scope="module")
def cells():
    return reproduce(SETTINGS)


def test_lengths_are_the_lengths_of_the_paths(cells):
    for cell in cells:
        env = environment_from_geojson(cell.environment)
        assert abs(env.density - SCENARIOS[cell.scenario].density) <= 0.01
        for name, r in cell.planners.items():
            xy = np.asarray(r.path)
            assert r.length == pytest.approx(np.hypot(*np.diff(xy, axis=0).T).sum())
            segs = shapely.linestrings(np.stack((xy[:-1], xy[1:]), axis=1))
            assert not shapely.intersects(segs, env.union).any(), name
            assert r.length >= r.exact_length - 1e-9
            assert r.optimal_length >= r.exact_length - 1e-9
        euclid = cell.planners["euclidean"]
        assert euclid.length == pytest.approx(euclid.optimal_length)


def test_summary_and_outputs(cells, tmp_path):
    rows = summarize(cells, SETTINGS.planners)
    assert [(r.scenario, r.planner) for r in rows] == [
        (s, p) for s in SETTINGS.scenarios for p in SETTINGS.planners
    ]
    qaoa = [r for r in rows if r.planner == "qaoa" and r.scenario == "20-17"][0]
    lengths = [c.planners["qaoa"].length for c in cells if c.scenario == "20-17"]
    assert qaoa.seeds == 2 and qaoa.length_mean == pytest.approx(np.mean(lengths))
    assert qaoa.length_std == pytest.approx(np.std(lengths, ddof=1))
    written = write_outputs(cells, SETTINGS, tmp_path)
    assert [p.name for p in written] == ["reproduction.json", "reproduction.csv", "reproduction.md"]
    md = (tmp_path / "reproduction.md").read_text()
    straight = math.dist((2, 2), (18, 18))
    assert "Audit" in md and f"| 20-17 | {straight:.2f} |" in md
    back = json.loads((tmp_path / "reproduction.json").read_text())
    assert back["rows"][0] == rows[0].to_dict() and back["settings"]["backend"]["name"] == "exact"


def test_audit_flags_the_impossible_paper_length():
    rows = [
        SummaryRow(
            **{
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
                "seeds": 1,
                "device_error": None,
                "exact_spread": None,
                "jobs": 0,
                "circuits": 0,
                "shots": 0,
                "paper_length": None,
                "paper_seconds": None,
            }
        )
    ]
    md = experiments.markdown_report(rows, SETTINGS)
    line = [ln for ln in md.splitlines() if "| 20-30 |" in ln and "21.71" in ln][0]
    assert "no path is that short" in line


def test_parallel_equals_serial(cells):
    par = reproduce(SETTINGS, jobs=2)
    for a, b in zip(cells, par, strict=True):
        assert (a.scenario, a.seed) == (b.scenario, b.seed)
        for name in SETTINGS.planners:
            assert a.planners[name].path == b.planners[name].path
            assert a.planners[name].length == b.planners[name].length


def test_interrupt_keeps_finished_cells_and_resume_runs_the_rest(tmp_path, monkeypatch):
    real = reproduction_module.run_cell
    calls = []

    def flaky(scenario, seed, settings):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append((scenario, seed))
        return real(scenario, seed, settings)

    monkeypatch.setattr(reproduction_module, "run_cell", flaky)
    with pytest.raises(KeyboardInterrupt):
        reproduce(SETTINGS, out=tmp_path)
    assert len(list((tmp_path / "cells").glob("*.json"))) == 2
    calls.clear()
    monkeypatch.setattr(reproduction_module, "run_cell", lambda *a: calls.append(a[:2]) or real(*a))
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
    assert_figure(tmp_path / "summary.png")
    code = main(["reproduce", "--scenarios", "99-9"])
    assert (
        code == 2
        and "--scenarios must be one of 20-17, 20-30, 20-35, 30-17, 30-30, 30-35, got '99-9'"
        in capsys.readouterr().err
    )
    assert main(["reproduce", "--resume"]) == 2


def test_resume_recomputes_cells_made_with_other_settings(tmp_path):
    """Regression: resuming with another backend relabelled exact cells as aer-shots."""
    small = ReproductionSettings(
        scenarios=("20-17",), seeds=(0,), planners=("euclidean", "cqrw"), backend="exact"
    )
    reproduce(small, out=tmp_path)
    lines = []
    shots = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("euclidean", "cqrw"),
        backend=_shots(64),
    )
    (cell,) = reproduce(shots, out=tmp_path, resume=True, report=lines.append)
    assert lines == ["resume: recomputing 1 stored cell(s): 1 made with other settings"]
    assert cell.planners["cqrw"].shots == 64 * cell.planners["cqrw"].circuits > 0
    stored = json.loads((tmp_path / "cells" / "20-17_seed0.json").read_text())
    assert (
        stored["produced_by"]["backend"]["name"] == "aer-shots"
        and stored["produced_by"]["backend"]["shots"] == 64
    )
    lines.clear()
    reproduce(shots, out=tmp_path, resume=True, report=lines.append)
    assert lines == []  # now it matches: reused


def _shots(n):
    from qiskit_astar import BackendConfig

    return BackendConfig(name="aer-shots", shots=n)


@pytest.mark.parametrize(
    "content",
    ['{"planners": ["influence", "euclidean", "qaoa", "cqrw"]}', "[1, 2]", "{not json", ""],
    ids=["wrong-shape", "list", "broken", "empty"],
)
def test_resume_recomputes_a_cell_of_the_wrong_shape(tmp_path, content):
    """Regression: a KeyError traceback, and the run stayed stuck."""
    small = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean",))
    (tmp_path / "cells").mkdir()
    (tmp_path / "cells" / "20-17_seed0.json").write_text(content)
    lines = []
    (cell,) = reproduce(small, out=tmp_path, resume=True, report=lines.append)
    assert lines == ["resume: recomputing 1 stored cell(s): 1 unreadable"]
    assert cell.planners["euclidean"].length == pytest.approx(cell.planners["euclidean"].optimal_length)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--seeds", "0"], "--seeds must be an integer in [1, 10000], got 0"),
        (["--seeds", "-1"], "--seeds must be an integer in [1, 10000], got -1"),
        (["--scenarios", ""], "--scenarios must be one of 20-17, "),
        (["--scenarios", "20-17,20-17"], "--scenarios must be one or more distinct values"),
        (
            ["--planners", "euclidean,,qaoa"],
            "--planners must be one of zero, euclidean, ",
        ),
        (
            ["--planners", "dijkstra"],
            "got 'dijkstra'",
        ),
    ],
)
def test_empty_or_bad_reproduction_is_an_error(capsys, argv, message):
    """Regression: empty runs printed an empty report and exited 0."""
    code = main(["reproduce", *argv])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1


def test_workers_die_with_a_killed_parent(tmp_path):
    """Regression: after SIGKILL of reproduce --jobs 2 the workers lived on, reparented to init."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    argv = ["reproduce", "--seeds", "3", "--jobs", "2", "--backend", "exact", "--planners", "euclidean,cqrw"]
    cmd = [sys.executable, "-m", "qiskit_astar.cli", *argv, "--cache-dir", str(tmp_path)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    children: list[int] = []
    deadline = time.monotonic() + 60
    while len(children) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
        task = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
        children = [int(c) for c in task.read_text().split()] if task.exists() else []
    assert len(children) >= 2, "the workers did not start"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 10
    alive = children
    while alive and time.monotonic() < deadline:
        time.sleep(0.2)
        alive = [c for c in children if Path(f"/proc/{c}").exists() and "Z" not in _state(c)]
    assert alive == [], f"workers {alive} outlived their parent"


def _state(pid):
    from pathlib import Path

    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except OSError:
        return "Z"


def test_preset_and_schedule_reach_every_cell():
    small = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("cqrw",),
        backend="exact",
        preset="hardware",
        schedule="lazy",
    )
    (cell,) = reproduce(small)
    r = cell.planners["cqrw"]
    lazy = experiments.run_cell("20-17", 0, small).planners["cqrw"]
    assert cell.produced_by["planners"]["cqrw"]["config"]["qubits"] == 2
    assert cell.produced_by["schedule"] == "lazy"
    assert r.heuristic_batches == lazy.heuristic_batches > 1
    from qiskit_astar import generate_scenario, plan

    direct = plan(
        generate_scenario("20-17"), planner="cqrw", backend="exact", preset="hardware", schedule="lazy"
    )
    assert (r.path, r.heuristic_batches) == ([list(p) for p in direct.path], direct.heuristic_batches)


def _rows(path):
    lines = path.read_text().splitlines()
    return json.loads(lines[0])["produced_by"], [json.loads(x) for x in lines[1:]]


def test_scen_rows_jobs_and_resume(movingai, tmp_path):
    """Two processes give the rows one process gives; an interrupted file is resumed, and rows
    that do not parse or belong to another problem are planned again."""
    arena = movingai / "arena.map"
    one = check_scen(arena, f"{arena}.scen", out=tmp_path / "one.jsonl")
    two = check_scen(arena, f"{arena}.scen", out=tmp_path / "two.jsonl", jobs=2)
    header, rows1 = _rows(tmp_path / "one.jsonl")
    _, rows2 = _rows(tmp_path / "two.jsonl")
    assert one.matched == two.matched == 160 and len(rows1) == 160
    key = ("line", "length", "expansions", "published")
    assert sorted(tuple(r[k] for k in key) for r in rows1) == sorted(tuple(r[k] for k in key) for r in rows2)
    assert header["planner"] == "octile" and header["graph"] == "grid8" and len(header["map_sha256"]) == 64
    # the rows agree with the published optima of the .scen file
    published = {p.line: p.optimal_length for p in load_movingai_scen(f"{arena}.scen")}
    assert all(abs(r["length"] - published[r["line"]]) < 1e-3 for r in rows1)
    # interrupt: keep 100 rows, cut the last one in half, corrupt another's goal
    lines = (tmp_path / "one.jsonl").read_text().splitlines()
    bad = json.loads(lines[5])
    bad["goal"] = [0.0, 0.0]
    kept = [lines[0], *lines[1:5], json.dumps(bad), *lines[6:100], lines[100][:30]]
    (tmp_path / "one.jsonl").write_text("\n".join(kept))
    seen = []
    again = check_scen(arena, f"{arena}.scen", out=tmp_path / "one.jsonl", resume=True, report=seen.append)
    assert again.reused == 98 and again.matched == 160
    assert seen == ["resume: planning again 2 stored row(s) that do not parse or disagree with their problem"]
    _, rows3 = _rows(tmp_path / "one.jsonl")
    assert sorted(r["line"] for r in rows3) == sorted(r["line"] for r in rows1)
    with pytest.raises(ValueError, match="holds an earlier run's rows; pass resume=True"):
        check_scen(arena, f"{arena}.scen", out=tmp_path / "one.jsonl")
    with pytest.raises(ValueError, match=r"rows of another run \(its planner differ"):
        check_scen(arena, f"{arena}.scen", out=tmp_path / "one.jsonl", resume=True, planner="euclidean")


def test_a_maps_obstacle_union_is_computed_once_for_all_its_problems(monkeypatch, movingai):
    """It was computed again for each problem (the density of each problem's copy of the map):
    half of scen's time on maze512."""
    import shapely

    from qiskit_astar.experiments import check_scen, conformance

    monkeypatch.setattr(conformance, "_WORKER_GRAPH", {})
    calls = []
    real = shapely.union_all
    monkeypatch.setattr(shapely, "union_all", lambda *a, **k: calls.append(1) or real(*a, **k))
    report = check_scen(movingai / "arena.map", movingai / "arena.map.scen", limit=20)
    assert report.problems == 20 and report.matched == 20
    assert len(calls) <= 2  # the map's own union and its local frame's, once each
