"""A planner from another distribution (``tests/plugins``: its own metadata and entry point)
appears and runs everywhere a built-in one does; a plugin that fails to load gives one
warning naming it and its error, and everything else works."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from qiskit.quantum_info import SparsePauliOp, Statevector

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.backends import ExactBackend, get_backend
from qiskit_astar.cli import main
from qiskit_astar.experiments import ReproductionSettings, check_scen, reproduce
from qiskit_astar.planner import PLANNERS, get_planner

PLUGINS = Path(__file__).resolve().parent / "plugins"


@pytest.fixture
def coin(monkeypatch):
    """The plugin distributions on the path, the registry reloaded; both undone after."""
    monkeypatch.syspath_prepend(str(PLUGINS))
    PLANNERS.reload()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spec = get_planner("coin")
    yield spec, caught
    monkeypatch.undo()
    PLANNERS.reload()


def test_plugin_is_registered_with_its_origin_and_the_broken_one_warns(coin):
    spec, caught = coin
    assert spec.origin == "qiskit-astar-coin" and spec.quantum and spec.label == "Coin-A*"
    assert [c.name for c in spec.controls] == ["coin-weighted"]  # the generic control
    messages = [str(w.message) for w in caught]
    assert len(messages) == 1 and "planner plugin 'broken'" in messages[0]
    assert "ModuleNotFoundError" in messages[0] and "qiskit_astar_no_such_module" in messages[0]
    assert {"zero", "euclidean", "octile", "influence", "qaoa", "cqrw", "coin"} <= set(PLANNERS)


def test_plugin_heuristic_on_exact_and_aer_against_statevector(coin):
    spec, _ = coin
    g = build_graph(generate_scenario("20-17", seed=0))
    config = spec.make_config("default", coin_scale=0.5)
    model = spec.model(g, config)
    nodes = np.arange(0, g.num_nodes, 37)
    rows = model.rows(nodes)
    z = np.array(
        [
            Statevector(model.template.assign_parameters(r)).expectation_value(SparsePauliOp("Z")).real
            for r in rows
        ]
    )
    expected = g.distances_to_goal(nodes) * (1 + 0.1 * (1 - z) / 2)  # the oracle
    exact = spec.build(model, ExactBackend(model), seed=0, cache=None).evaluate(nodes)
    np.testing.assert_allclose(exact, expected, atol=1e-12)
    env = generate_scenario("20-17", seed=0)
    on_exact = plan(env, planner="coin", graph=g, config=config, backend="exact")
    on_aer = plan(env, planner="coin", graph=g, config=config, backend="aer")
    assert on_exact.path == on_aer.path and on_aer.jobs == on_aer.heuristic_batches > 0
    assert on_exact.optimal_length <= on_exact.length <= 1.1 * on_exact.optimal_length  # h <= 1.1 d
    sampled = plan(env, planner="coin", graph=g, config=config, backend="aer-shots")
    error = sampled.stats.device_error  # from the shared quantum-heuristic base
    assert 0 < error["mean"] <= error["max"] < 0.02 and on_exact.stats.device_error is None


def test_plugin_in_the_reproduction_with_grid_and_generic_control(coin):
    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("euclidean", "coin"),
        backend="exact",
        controls=True,
        grid=(("coin_scale", (0.5, 2.0)),),
    )
    labels = settings.labels()
    assert labels == (
        "euclidean",
        "coin[coin_scale=0.5]",
        "coin-weighted[coin_scale=0.5]",
        "coin[coin_scale=2.0]",
        "coin-weighted[coin_scale=2.0]",
    )
    (cell,) = reproduce(settings)
    row = cell.planners["coin-weighted[coin_scale=0.5]"]
    w = row.control_value
    g = build_graph(generate_scenario("20-17", seed=0))
    goal = g.points[g.goal]

    def h(u, _v):  # networkx's A* with the same weighted heuristic: the oracle
        return 0.0 if u == g.goal else w * float(np.hypot(*(g.points[u] - goal)))

    assert row.length == pytest.approx(nx.astar_path_length(g.to_networkx(), g.start, g.goal, h, "weight"))
    assert 1.0 <= w <= 1.1
    plain = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("coin",), backend="exact")
    from qiskit_astar.experiments.report import markdown_report, summarize

    md = markdown_report(summarize(reproduce(plain), plain.labels()), plain)
    assert "Coin-A*" in md and "against the paper's" not in md  # the paper timed no plugin
    assert "none of these rows is work the paper timed" in md


def test_plugin_in_the_cli_circuits_job_plan_and_scen(coin, capsys, movingai):
    code = main(["circuits", "--planner", "coin", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["logical"]["qubits"] == 1 and d["logical"]["parameters"] == 1
    spec, _ = coin
    g = build_graph(generate_scenario("20-17", seed=0))
    with get_backend("fake:FakeFez", shots=100) as be:
        jp = spec.job_plan(g, spec.make_config(), be, schedule="eager")
    assert jp.rows == len(g.reachable) - 1 and jp.two_qubit_gates == 0
    arena = movingai / "arena.map"
    report = check_scen(arena, f"{arena}.scen", planner="coin", limit=4)
    assert report.problems == 4 and 1.0 <= report.mean_ratio <= report.worst_ratio <= 1.1
    code = main(
        [
            "plan",
            "--scenario",
            "20-17",
            "--planner",
            "coin",
            "--coin-scale",
            "0.5",
            "--backend",
            "exact",
            "--json",
        ]
    )
    d = json.loads(capsys.readouterr().out)
    assert (
        code == 0
        and d["planner"] == "coin"
        and d["optimal_length"] <= d["length"] <= 1.1 * d["optimal_length"]
    )
    argv = ["reproduce", "--planners", "coin", "--controls", "--grid", "coin_scale=0.5,2", "--scenarios"]
    code = main([*argv, "20-17", "--seeds", "1", "--backend", "exact", "--json"])
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and [r["planner"] for r in rows] == [
        "coin[coin_scale=0.5]",
        "coin-weighted[coin_scale=0.5]",
        "coin[coin_scale=2.0]",
        "coin-weighted[coin_scale=2.0]",
    ]
    code = main(["scen", str(arena), f"{arena}.scen", "--planner", "coin", "--limit", "3", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["planner"] == "coin" and d["problems"] == 3


def test_plugins_listed_by_the_cli_in_a_fresh_process():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(PLUGINS), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run(
        [sys.executable, "-m", "qiskit_astar.cli", "planners", "--json"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    rows = {r["name"]: r for r in json.loads(proc.stdout)}
    assert rows["coin"]["origin"] == "qiskit-astar-coin" and rows["coin"]["kind"] == "quantum"
    assert rows["qaoa"]["controls"] == ["weighted", "qaoa-gamma0"]
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("qiskit-astar: warning: planner plugin 'broken'")


@pytest.fixture
def collide(monkeypatch):
    """A plugin whose settings are named like the command line's own options (seed, k), or like
    ours with another type (an int alpha), with a bool, an int defaulting to 0 and a required
    setting."""
    monkeypatch.syspath_prepend(str(PLUGINS))
    import qiskit_astar_collide

    PLANNERS.reload()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        PLANNERS.register(qiskit_astar_collide.planner())
    yield PLANNERS["collide"]
    PLANNERS.reload()


def test_a_plugin_whose_settings_collide_with_ours_leaves_the_cli_working(collide, capsys):
    import qiskit_astar.cli.options

    assert main(["--version"]) == 0
    capsys.readouterr()
    qiskit_astar.cli.options._WARNED.clear()  # said once a process: say it again here
    assert main(["plan", "--help"]) == 0
    out, err = capsys.readouterr()
    for flag in ("--collide-seed", "--collide-k", "--collide-alpha", "--flip", "--no-flip", "--zero"):
        assert flag in out, flag
    assert "--seed" in out and "--k K" in out  # ours are still ours
    assert "(default: collide required)" in " ".join(out.split()) and "MISSING" not in out
    assert "offered as --collide-seed (--seed is another option's)" in err  # said once, naming it
    argv = ["plan", "--scenario", "20-17", "--planner", "collide", "--backend", "exact", "--json"]
    code = main(
        [*argv, "--collide-alpha", "2", "--collide-seed", "3", "--collide-k", "5", "--flip", "--zero", "0"]
    )
    settings = json.loads(capsys.readouterr().out)["settings"]
    assert code == 0 and settings == {
        "seed": 3, "k": 5, "alpha": 2, "flip": True, "zero": 0, "needed": 0.5, "coin_scale": 1.0,
    }  # fmt: skip
    assert main([*argv, "--no-flip", "--zero", "0"]) == 0
    assert json.loads(capsys.readouterr().out)["settings"]["flip"] is False
    assert main([*argv, "--collide-alpha", "2.7"]) == 2  # an int is an int
    assert "--collide-alpha must be an integer, got '2.7'" in capsys.readouterr().err
    # the grid: our alpha stays a number, the plugin's is its own key
    code = main(["reproduce", "--planners", "qaoa", "--scenarios", "20-17", "--backend", "exact", "--grid",
                 "alpha=0.05", "--json"])  # fmt: skip
    assert code == 0 and json.loads(capsys.readouterr().out)[0]["planner"] == "qaoa[alpha=0.05]"


def test_a_required_plugin_setting_is_asked_for_by_name(collide):
    with pytest.raises(ValueError, match="collide needs needed .*CollideConfig has no default"):
        dataclasses.replace(collide, presets={"default": {}}).make_config()
    with pytest.raises(TypeError, match="CollideConfig.zero must be an integer"):
        collide.make_config(zero=0.5)


@pytest.mark.parametrize("name", ["", "a,b", "x[1]", 3, "with space"])
def test_a_planner_name_that_cannot_be_written_is_refused(name, coin):
    spec, _ = coin
    with pytest.raises((ValueError, TypeError), match="Planner.name must be"):
        dataclasses.replace(spec, name=name)


def test_a_plugin_that_exits_at_import_is_one_warning_and_the_rest_works(tmp_path):
    (tmp_path / "exiting_plugin.py").write_text("import sys\nsys.exit(3)\n")
    info = tmp_path / "exiting_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: exiting-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[qiskit_astar.planners]\nexiting = exiting_plugin:planner\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run(
        [sys.executable, "-m", "qiskit_astar.cli", "planners", "--json"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert {"euclidean", "qaoa", "cqrw"} <= {r["name"] for r in json.loads(proc.stdout)}
    said = "plugin 'exiting' (exiting_plugin:planner) was not loaded: SystemExit: it exited with status 3"
    assert said in proc.stderr
