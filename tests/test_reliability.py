"""Everything read back or passed in is checked against what it claims and against the request;
every option changes the result or is refused; no run is overwritten; no traceback."""

from __future__ import annotations

import dataclasses
import json
import socket
import sys
import threading
import time
from concurrent import futures as cf
from http.server import BaseHTTPRequestHandler, HTTPServer

import matplotlib
import pytest
from qiskit_ibm_runtime.fake_provider import FakeManilaV2

from qiskit_astar import BackendConfig, _io, build_graph, generate_scenario, get_backend, plan
from qiskit_astar.backends import ExactBackend
from qiskit_astar.backends.ibm import ibm_runner
from qiskit_astar.cli import commands, main
from qiskit_astar.experiments import ReproductionSettings, check_scen, reproduce
from qiskit_astar.experiments import reproduction as reproduction_module
from qiskit_astar.heuristics import ParameterCache
from qiskit_astar.heuristics.qaoa_parameters import _key_fields
from qiskit_astar.models import QAOAConfig, QAOAModel
from qiskit_astar.plotting import plot_plan, save_figure
from qiskit_astar.result import references

matplotlib.use("Agg")

ENV = generate_scenario("20-17", seed=0)
GRAPH = build_graph(ENV)


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# 1. the QAOA parameter cache key holds everything the optimum depends on
OTHER_VALUES = {
    "p": 2,
    "alpha": 0.3,
    "weights": (1.0, 2.0, 1.0),
    "optimize_on": "backend",
    "synthesis": "gray",
}
OTHER_VALUES["cost_layer"] = False


def test_the_cache_key_holds_every_config_field():
    assert set(OTHER_VALUES) == {f.name for f in dataclasses.fields(QAOAConfig)}  # a new field: add it here
    base = QAOAModel(GRAPH, QAOAConfig())
    key = ParameterCache.key(_key_fields(base, ExactBackend(base), 0, 60))
    for name, value in OTHER_VALUES.items():
        model = QAOAModel(GRAPH, QAOAConfig(**{name: value}))
        assert ParameterCache.key(_key_fields(model, ExactBackend(model), 0, 60)) != key, name
    assert ParameterCache.key(_key_fields(base, ExactBackend(base), 0, 30)) != key  # maxiter
    assert ParameterCache.key(_key_fields(base, ExactBackend(base), 1, 60)) != key  # the optimiser's seed


def test_the_cache_key_holds_the_runner_it_is_optimised_on():
    model = QAOAModel(GRAPH, QAOAConfig(optimize_on="backend"))
    runners = [
        get_backend("aer-shots", seed=1),
        get_backend("aer-shots", seed=2),
        get_backend("aer-shots", seed=1, shots=100),
        get_backend("fake:FakeManilaV2", optimization_level=1),
        get_backend("fake:FakeManilaV2", optimization_level=2),
        get_backend("fake:FakeManilaV2", twirling=True),
    ]
    keys = {ParameterCache.key(_key_fields(model, r, 0, 60)) for r in runners}
    assert len(keys) == len(runners)


def test_a_grid_over_synthesis_gives_the_same_rows_in_either_order():
    def cells(order):
        settings = ReproductionSettings(
            scenarios=("20-17",),
            seeds=(0,),
            planners=("qaoa",),
            backend="exact",
            grid=(("synthesis", order),),
        )
        (cell,) = reproduce(settings)
        return {k: (v.length, v.expansions) for k, v in cell.planners.items()}

    assert cells(("flag", "gray")) == cells(("gray", "flag"))


# 2. a graph or references of another environment
def test_plan_refuses_another_environments_graph_or_references():
    other = generate_scenario("20-17", seed=1)
    with pytest.raises(ValueError, match="graph was built for another environment .*obstacles"):
        plan(other, graph=GRAPH)
    with pytest.raises(ValueError, match="refs were computed on another graph"):
        plan(ENV, graph=GRAPH, refs=references(build_graph(other)))
    r = plan(ENV, graph=GRAPH, refs=references(GRAPH))
    assert r.ratio == pytest.approx(1.0)


# 3. and 4. no run overwritten; files replaced whole or not at all
def test_reproduce_refuses_an_earlier_runs_folder_unless_resume_or_overwrite(tmp_path, capsys):
    argv = ["reproduce", "--scenarios", "20-17", "--planners", "euclidean", "--out", str(tmp_path)]
    assert run(capsys, *argv)[0] == 0
    (tmp_path / "mine.txt").write_text("keep me")
    code, _, err = run(capsys, *argv, "--planners", "euclidean,zero")
    assert code == 2 and "holds an earlier run" in err and "--resume" in err and "--overwrite" in err
    assert json.loads((tmp_path / "reproduction.json").read_text())["rows"][0]["planner"] == "euclidean"
    (tmp_path / "scenario-30-35.png").write_bytes(b"my own figure")  # files no run of ours wrote
    (tmp_path / "cells" / "notes.json").write_text("my notes")
    recorded = json.loads((tmp_path / "run.json").read_text())["files"]
    assert "cells/20-17_seed0.json" in recorded and "summary.png" in recorded
    assert run(capsys, *argv, "--planners", "euclidean,zero", "--overwrite")[0] == 0
    rows = json.loads((tmp_path / "reproduction.json").read_text())["rows"]
    assert [r["planner"] for r in rows] == ["euclidean", "zero"]
    assert (tmp_path / "scenario-30-35.png").read_bytes() == b"my own figure"
    assert (tmp_path / "cells" / "notes.json").read_text() == "my notes"
    assert (tmp_path / "mine.txt").read_text() == "keep me"


def test_overwrite_never_replaces_a_file_no_run_of_ours_wrote(tmp_path, capsys):
    argv = ["reproduce", "--scenarios", "20-17", "--planners", "euclidean", "--out", str(tmp_path)]
    (tmp_path / "summary.png").write_bytes(b"a figure of mine")  # where the run would write its own
    for extra in ([], ["--overwrite"], ["--resume"]):
        code, _, err = run(capsys, *argv, *extra)
        assert code == 2 and "summary.png, which a run would replace but no run of ours recorded" in err
    assert (tmp_path / "summary.png").read_bytes() == b"a figure of mine"
    assert not (tmp_path / "cells").exists()
    (tmp_path / "summary.png").unlink()
    (tmp_path / "a-file").write_text("x")
    code, _, err = run(capsys, *argv[:-1], str(tmp_path / "a-file"))
    assert code == 2 and "is not a folder" in err


def test_a_failed_write_leaves_the_old_figure_whole(tmp_path, monkeypatch):
    path = tmp_path / "plan.png"
    result = plan(ENV, graph=GRAPH)
    save_figure(plot_plan(ENV, [result]), path)
    before = path.read_bytes()

    def full_disk(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_io.os, "replace", full_disk)
    with pytest.raises(OSError, match="No space left"):
        save_figure(plot_plan(ENV, [result], graph=GRAPH), path)
    assert path.read_bytes() == before and before[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["plan.png"]  # no temporary file left behind


# 5. a reused runner
def test_a_reused_runner_reports_each_plans_own_usage():
    with get_backend("aer") as aer:
        first = plan(ENV, planner="cqrw", graph=GRAPH, backend=aer)
        second = plan(ENV, planner="cqrw", graph=GRAPH, backend=aer)
        assert (second.jobs, second.circuits) == (first.jobs, first.circuits) != (0, 0)
        assert aer.usage.jobs == first.jobs + second.jobs


# 6. and 7. tracebacks and hangs
def test_extreme_numbers_give_one_line_errors(capsys, tmp_path):
    code, _, err = run(capsys, "plan", "--scenario", "20-17", "--resolution", "1e-310")
    assert (
        code == 2 and "--resolution must be in (0, 1e+06] and not subnormal" in err and err.count("\n") == 1
    )
    code, _, err = run(capsys, "plan", "--scenario", "20-17", "--resolution", "0.001")
    assert code == 2 and "exceeds the limit" in err and err.count("\n") == 1
    env = {"type": "FeatureCollection", "bbox": [-1e308, -1e308, 1e308, 1e308], "features": []}
    (tmp_path / "huge.geojson").write_text(json.dumps(env))
    code, _, err = run(
        capsys, "plan", "--env", str(tmp_path / "huge.geojson"), "--start", "0,0", "--goal", "1,1"
    )
    assert code == 2 and "huge.geojson: bbox[0] must be a finite number in" in err and err.count("\n") == 1
    env["bbox"] = [-1e300, -1e300, 1e300, 1e300]
    (tmp_path / "huge.geojson").write_text(json.dumps(env))
    code, _, err = run(
        capsys, "plan", "--env", str(tmp_path / "huge.geojson"), "--start", "0,0", "--goal", "1,1"
    )
    assert code == 2 and "must each lie in [1e-100, 1e+100]" in err and err.count("\n") == 1
    env["bbox"] = [-1e99, -1e99, 1e99, 1e99]
    (tmp_path / "huge.geojson").write_text(json.dumps(env))
    code, _, err = run(
        capsys, "plan", "--env", str(tmp_path / "huge.geojson"), "--start", "0,0", "--goal", "1,1",
        "--resolution", "1e-300",
    )  # fmt: skip
    assert code == 2 and "more than 1e+308 points, which exceeds the limit" in err and err.count("\n") == 1


def test_a_resumed_cell_missing_a_row_is_recomputed(tmp_path):
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "zero"))
    reproduce(settings, out=tmp_path)
    path = tmp_path / "cells" / "20-17_seed0.json"
    data = json.loads(path.read_text())
    del data["planners"]["zero"]
    path.write_text(json.dumps(data))
    lines: list[str] = []
    (cell,) = reproduce(settings, out=tmp_path, resume=True, report=lines.append)
    assert lines == ["resume: recomputing 1 stored cell(s): 1 inconsistent"]
    assert set(cell.planners) == {"euclidean", "zero"}


class _Http(BaseHTTPRequestHandler):
    def do_GET(self):
        self.send_response(200)
        self.end_headers()

    def log_message(self, *args):
        pass


def test_dask_gives_up_within_seconds_on_a_silent_peer_or_an_http_server():
    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    silent.listen(1)
    httpd = HTTPServer(("127.0.0.1", 0), _Http)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean",))
    try:
        for port in (silent.getsockname()[1], httpd.server_address[1]):
            address = f"tcp://127.0.0.1:{port}"
            t = time.perf_counter()
            with pytest.raises(ValueError, match=f"no Dask scheduler answers at '{address}' within 5 s"):
                reproduce(settings, dask=address)
            assert time.perf_counter() - t < 10
    finally:
        httpd.shutdown()
        silent.close()


def test_ctrl_c_with_jobs_keeps_the_finished_cells_and_stops_at_once(tmp_path, monkeypatch):
    def interrupted_after_one(fs):
        yield next(cf.as_completed(fs))
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduction_module, "as_completed", interrupted_after_one)
    settings = ReproductionSettings(scenarios=("20-17", "20-30"), seeds=(0, 1), planners=("euclidean",))
    t = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        reproduce(settings, out=tmp_path, jobs=2)
    assert time.perf_counter() - t < 30  # the workers are stopped, not waited for
    kept = sorted(p.name for p in (tmp_path / "cells").glob("*.json"))
    assert 1 <= len(kept) <= 4
    for name in kept:  # every kept cell is whole
        assert json.loads((tmp_path / "cells" / name).read_text())["planners"]["euclidean"]["ratio"] == 1.0


# 8. an option that changes nothing is refused
@pytest.mark.parametrize(
    "argv,message",
    [
        (
            ["plan", "--planner", "cqrw", "--backend", "aer", "--twirling"],
            "--twirling applies to qiskit-ibm-runtime devices",
        ),
        (
            ["plan", "--planner", "cqrw", "--backend", "exact", "--dd", "XX"],
            "--dd applies to qiskit-ibm-runtime devices",
        ),
        (
            ["plan", "--planner", "qaoa", "--backend", "aer", "--resilience-level", "1"],
            "--resilience-level applies to IBM Quantum",
        ),
        (
            ["plan", "--planner", "cqrw", "--backend", "fake:FakeManilaV2", "--session"],
            "--session applies to IBM Quantum",
        ),
        (
            ["plan", "--planner", "cqrw", "--backend", "aer", "--optimization-level", "1"],
            "--optimization-level applies to devices",
        ),
        (["plan", "--planner", "cqrw", "--backend", "aer", "--yes"], "--yes applies to IBM Quantum"),
        (
            ["plan", "--backend", "aer", "--twirling"],
            "--backend applies to quantum planners, not to euclidean",
        ),
        (["plan", "--show-graph"], "--show-graph applies with --plot, which is not given"),
        (["circuits", "--all-fakes", "--backend", "aer"], "--all-fakes applies without --backend"),
        (
            ["circuits", "--optimization-level", "1"],
            "--optimization-level applies with --backend or --all-fakes",
        ),
        (
            ["reproduce", "--backend", "exact", "--yes"],
            "--yes applies to IBM Quantum (ibm[:NAME]), not to backend 'exact'",
        ),
        (["reproduce", "--overwrite"], "--overwrite applies with --out, which is not given"),
        (
            ["reproduce", "--planners", "euclidean", "--backend", "aer"],
            "--backend applies to quantum planners",
        ),
        (
            ["plan", "--planner", "euclidean", "--lazy", "--batch-rows", "8"],
            "--batch-rows applies to the frontier schedule",
        ),
    ],
)
def test_an_option_that_changes_nothing_is_refused(capsys, argv, message):
    code, _, err = run(
        capsys, *argv, *(["--scenario", "20-17"] if argv[0] != "reproduce" else ["--scenarios", "20-17"])
    )
    assert code == 2 and message in err and err.count("\n") == 1


def test_backend_config_refuses_device_options_off_devices():
    with pytest.raises(ValueError, match="BackendConfig.twirling applies to qiskit-ibm-runtime devices"):
        BackendConfig(name="aer", twirling=True)
    assert BackendConfig(name="fake:FakeFez", twirling=True, optimization_level=1).is_device


# 9. and 10. scen: the cache folder, file:line, unsolvable problems as rows
def test_scen_puts_qaoa_parameters_in_its_cache_dir(movingai, tmp_path):
    report = check_scen(
        movingai / "arena.map", movingai / "arena.map.scen", planner="qaoa", limit=1, cache_dir=str(tmp_path)
    )
    (entry,) = (tmp_path / "qaoa").glob("*.json")
    assert (
        report.problems == 1 and json.loads(entry.read_text())["key_fields"]["config"]["synthesis"] == "flag"
    )


def test_scen_names_file_and_line_and_reports_unsolvable_problems(movingai, tmp_path, capsys):
    lines = (movingai / "arena.map.scen").read_text().splitlines()[:4]
    bad = tmp_path / "bad.scen"
    bad.write_text("\n".join([*lines, "0\tmaps/dao/arena.map\t49\t49\t0\t0\t1\t12\t1"]) + "\n")
    with pytest.raises(ValueError, match=f"{bad}:5: start .* is inside or on an obstacle"):
        check_scen(movingai / "arena.map", bad)
    text = (movingai / "arena.map").read_text().splitlines()
    header, grid = text[:4], [list(row) for row in text[4:]]
    r, c = next(  # a free cell with eight free neighbours: wall them, and it has no way out
        (r, c)
        for r in range(5, 40)
        for c in range(5, 40)
        if all(grid[r + dr][c + dc] == "." for dr in (-1, 0, 1) for dc in (-1, 0, 1))
    )
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            grid[r + dr][c + dc] = "." if dr == dc == 0 else "T"
    walled = tmp_path / "walled.map"
    walled.write_text("\n".join([*header, *("".join(row) for row in grid)]) + "\n")
    scen = tmp_path / "walled.scen"
    trapped = f"0\twalled.map\t49\t49\t{c}\t{r}\t1\t12\t30"
    renamed = [line.replace("maps/dao/arena.map", "walled.map") for line in lines]
    scen.write_text("\n".join([renamed[0], renamed[1], trapped, renamed[2]]) + "\n")
    code, out, _ = run(capsys, "scen", str(walled), str(scen))
    assert code == 1 and f"{scen} lines 3" in out  # the run went on past line 3
    report = check_scen(walled, scen)
    assert report.unsolved == (3,) and report.problems == 3 and report.matched == 2


# 11. exit statuses
def test_closed_stdout_and_internal_errors_have_their_own_statuses(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdout", None)
    assert main(["plan", "--scenario", "20-17", "--json"]) == 2
    monkeypatch.undo()

    def broken(args):
        raise RuntimeError("a bug")

    monkeypatch.setitem(commands.COMMANDS, "backends", broken)
    code, _, err = run(capsys, "backends")
    assert code == 70 and "Traceback" in err and "internal error" in err


# 12. what a device's results record
def test_device_descriptions_name_the_device_and_the_seed():
    fake = get_backend("fake:FakeManilaV2", seed=7)
    assert fake.describe()["seed"] == 7 and fake.describe()["device"] == "fake_manila"
    other = get_backend("fake:FakeManilaV2", seed=8)
    assert fake.describe() != other.describe()
    ibm = ibm_runner(device=FakeManilaV2(), shots=1024)  # a device object: its own name, never "least busy"
    assert ibm.describe()["device"] == "fake_manila" and ibm.name == "ibm:fake_manila"
    assert ibm.describe()["target"] == get_backend(FakeManilaV2()).describe()["target"]
