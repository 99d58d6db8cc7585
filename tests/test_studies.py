"""reproduce --controls, --grid and --dask."""

from __future__ import annotations

import builtins
import json
from typing import Any

import networkx as nx
import numpy as np
import pytest
from _figures import assert_figure
from scipy.stats import binomtest

from qiskit_astar import PLANNERS, astar, build_graph, generate_scenario, plan
from qiskit_astar.backends import ExactBackend
from qiskit_astar.cli import main
from qiskit_astar.exceptions import InputError
from qiskit_astar.experiments import ReproductionSettings, reproduce
from qiskit_astar.experiments.report import compare_controls, markdown_report, summarize
from qiskit_astar.heuristics import AffineHeuristic, CQRWHeuristic, QAOAHeuristic, find_parameters
from qiskit_astar.models import CQRWConfig, CQRWModel, QAOAConfig, QAOAModel

CONTROLS = ReproductionSettings(
    scenarios=("20-17", "20-30"), seeds=(0, 1), planners=("qaoa", "cqrw"), backend="exact", controls=True
)


@pytest.fixture(scope="module")
def control_cells():
    return reproduce(CONTROLS)


def test_controls_are_rows_of_every_cell(control_cells):
    assert CONTROLS.labels() == ("qaoa", "weighted", "qaoa-gamma0", "cqrw", "cqrw-flat")
    for cell in control_cells:
        assert list(cell.planners) == list(CONTROLS.labels())
        for r in cell.planners.values():
            assert r.optimal_length == cell.planners["qaoa"].optimal_length  # one graph per cell


def test_weighted_control_is_weighted_astar_with_the_mean_h_over_d(control_cells):
    cell = control_cells[0]
    w = cell.planners["weighted"].control_value
    assert 1 <= w <= 1 + 8 * 0.1
    g = build_graph(generate_scenario(cell.scenario, seed=cell.seed))
    goal = g.points[g.goal]

    def h(u, _v):  # networkx's A* with the same weighted heuristic: the oracle
        return 0.0 if u == g.goal else w * float(np.hypot(*(g.points[u] - goal)))

    expected = nx.astar_path_length(g.to_networkx(), g.start, g.goal, heuristic=h, weight="weight")
    assert cell.planners["weighted"].length == pytest.approx(expected)


def test_mean_h_over_d_is_over_the_evaluated_nodes():
    """The weighted control's weight: the mean h / d over exactly the nodes the search asked
    the heuristic for (the goal excluded), whatever the planner."""
    g = build_graph(generate_scenario("20-17", seed=0))
    model = QAOAModel(g, QAOAConfig())
    params, _ = find_parameters(model, ExactBackend(model))
    seen: dict[int, float] = {}

    class Recording(QAOAHeuristic):
        def evaluate(self, nodes):
            values = super().evaluate(nodes)
            seen.update(zip((int(v) for v in nodes), values.tolist(), strict=True))
            return values

    r = astar(g, Recording(model, ExactBackend(model), params), schedule="lazy")
    ratios = [h / g.distances_to_goal([v])[0] for v, h in seen.items() if v != g.goal]
    assert len(ratios) == r.stats.heuristic_evaluations - (g.goal in seen)
    assert r.mean_h_over_d(g) == pytest.approx(np.mean(ratios), rel=1e-12)
    lazy = plan(generate_scenario("20-17", seed=0), planner="qaoa", backend="exact", schedule="lazy")
    assert lazy.mean_h_over_d == (pytest.approx(np.mean(ratios), rel=1e-12))


def test_gamma0_control_optimises_beta_only():
    g = build_graph(generate_scenario("20-17", seed=0))
    model = QAOAModel(g, QAOAConfig(cost_layer=False))
    params, _ = find_parameters(model, ExactBackend(model))
    assert params.gamma == (0.0,)
    start = np.array([g.start])
    grid = np.linspace(0, 2 * np.pi, 721)  # the oracle: the energy on a fine beta grid at gamma = 0
    probs = ExactBackend(model).probabilities(
        model.template, np.vstack([model.rows(start, [0.0], [b]) for b in grid])
    )
    energies = model.energy(probs.values, np.repeat(start, len(grid)))
    assert params.energy <= energies.min() + 1e-3
    assert QAOAConfig(cost_layer=False).to_dict()["cost_layer"] is False


def test_cqrw_flat_replaces_p_goal_by_its_mean():
    g = build_graph(generate_scenario("20-17", seed=0))
    model = CQRWModel(g, CQRWConfig())
    h = CQRWHeuristic(model, ExactBackend(model))
    nodes = np.array([g.start, 12, 60])
    values = h.evaluate(nodes)
    d = g.distances_to_goal(nodes)
    p_goal = 0.2 / (values - 0.8 * d)  # eq of Alg. 2 line 28, solved for p_goal
    assert h.mean_p_goal() == pytest.approx(p_goal.mean())
    flat = AffineHeuristic(g, weight=0.8, offset=0.2 / p_goal.mean())
    assert flat.evaluate(nodes) == pytest.approx(0.2 / p_goal.mean() + 0.8 * d)
    assert flat.evaluate([g.goal])[0] == 0.0


def test_comparisons_are_paired_per_cell(control_cells):
    comps = compare_controls(control_cells, CONTROLS)
    (c,) = [x for x in comps if x.control == "weighted" and x.measure == "expansions" and x.scenario == "all"]
    diff = np.array(
        [cl.planners["qaoa"].expansions - cl.planners["weighted"].expansions for cl in control_cells]
    )
    assert (c.wins, c.ties, c.losses) == (
        int((diff < 0).sum()),
        int((diff == 0).sum()),
        int((diff > 0).sum()),
    )
    assert c.difference_mean == pytest.approx(diff.mean())
    ws = [cl.planners["weighted"].control_value for cl in control_cells]
    assert c.control_values == (min(ws), max(ws))
    decided = c.wins + c.losses
    assert c.p_value == pytest.approx(binomtest(c.wins, decided).pvalue if decided else 1.0)
    md = markdown_report(summarize(control_cells, CONTROLS.labels()), CONTROLS, control_cells)
    assert "against their controls" in md and "control: weighted A*" in md


def test_grid_runs_every_combination_as_rows():
    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("euclidean", "qaoa"),
        backend="exact",
        grid={"alpha": (0.05, 0.2), "p": (1, 2)},
    )
    labels = settings.labels()
    assert labels == (
        "euclidean",
        "qaoa[alpha=0.05,p=1]",
        "qaoa[alpha=0.05,p=2]",
        "qaoa[alpha=0.2,p=1]",
        "qaoa[alpha=0.2,p=2]",
    )
    (cell,) = reproduce(settings)
    env = generate_scenario("20-17", seed=0)
    for alpha in (0.05, 0.2):
        r = plan(env, planner="qaoa", config={"alpha": alpha, "p": 2}, backend="exact")
        got = cell.planners[f"qaoa[alpha={alpha},p=2]"]
        assert (got.length, got.expansions) == (pytest.approx(r.length), r.expansions)
        assert cell.produced_by["planners"][f"qaoa[alpha={alpha},p=2]"]["config"]["alpha"] == alpha


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (
            dict(planners=("euclidean",), grid={"alpha": (0.1,)}),
            "grid applies to quantum planners, not to euclidean",
        ),
        (dict(planners=("qaoa",), grid={"qubits": (2,)}), "no setting of qaoa; theirs are"),
        (dict(planners=("qaoa",), grid={"p": (1, 99)}), r"grid p must be an integer in \[1, 16\], got 99"),
        (dict(planners=("qaoa",), grid={"shots": (100,)}), "grid shots applies to sampling backends"),
        (dict(planners=("qaoa",), grid={"alpha": (0.1, 0.1)}), "distinct values"),
        (dict(planners=("qaoa",), grid={"alpha": "0.1"}), "a string is not read one character at a time"),
        (dict(planners=("qaoa",), grid={"alpha": ("0.1",)}), "grid alpha must be a number"),
        (
            dict(planners=("euclidean",), controls=True),
            "controls applies to quantum planners, not to euclidean",
        ),
        (dict(planners=("euclidean",), batch_rows=8), "batch_rows applies to the frontier schedule"),
    ],
)
def test_grid_and_controls_refuse_what_does_not_apply(kwargs, match):
    quantum = "qaoa" in kwargs["planners"]
    with pytest.raises((ValueError, TypeError), match=match):
        ReproductionSettings(
            scenarios=("20-17",), seeds=(0,), **({"backend": "exact"} if quantum else {}), **kwargs
        )


def test_cli_grid_and_controls(capsys, tmp_path):
    code = main(
        [
            "reproduce",
            "--planners",
            "qaoa",
            "--grid",
            "alpha=0.05,0.2",
            "--scenarios",
            "20-17",
            "--backend",
            "exact",
            "--json",
            "--out",
            str(tmp_path),
        ]
    )
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and [r["planner"] for r in rows] == ["qaoa[alpha=0.05]", "qaoa[alpha=0.2]"]
    assert_figure(tmp_path / "grid-alpha.png")
    md = (tmp_path / "reproduction.md").read_text()
    assert "Quantum planners' time: none of these rows is work the paper timed, so no ratio." in md
    assert main(["reproduce", "--grid", "colour=1,2"]) == 2
    assert "--grid colour is no setting; choose one of alpha, " in capsys.readouterr().err
    assert main(["reproduce", "--planners", "euclidean", "--grid", "alpha=0.1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--grid applies to quantum planners, not to euclidean" in err
    assert main(["reproduce", "--planners", "euclidean", "--controls"]) == 2
    assert "error: --controls applies to quantum planners, not to euclidean" in capsys.readouterr().err
    for conflict in (["--alpha", "0.3"], ["--noise-scale", "0.5"]):  # one would override the other
        grid = "alpha=0.1,0.2" if conflict[0] == "--alpha" else "noise=0,1"
        argv = [
            "reproduce",
            "--planners",
            "qaoa",
            "--backend",
            "fake:FakeManilaV2",
            *conflict,
            "--grid",
            grid,
        ]
        assert main(argv) == 2
        assert "both set" in capsys.readouterr().err
    assert (
        main(["reproduce", "--planners", "qaoa", "--backend", "fake:FakeManilaV2", "--grid", "noise=0,-0"])
        == 2
    )
    assert "distinct values" in capsys.readouterr().err
    assert main(["reproduce", "--planners", "qaoa", "--grid", "noise=1"]) == 2  # on aer: no noise to scale
    assert "--grid noise applies to fake devices" in capsys.readouterr().err


def test_dask_local_cluster_gives_the_serial_results(tmp_path):
    pytest.importorskip("distributed")
    settings = ReproductionSettings(scenarios=("20-17", "20-30"), seeds=(0, 1), backend="exact")
    serial = reproduce(settings)
    on_dask = reproduce(settings, dask="local", jobs=2, out=tmp_path)
    assert len(list((tmp_path / "cells").glob("*.json"))) == 4  # written by the client as they came
    for a, b in zip(serial, on_dask, strict=True):
        for name in settings.labels():
            assert (a.planners[name].length, a.planners[name].expansions, a.planners[name].path) == (
                b.planners[name].length,
                b.planners[name].expansions,
                b.planners[name].path,
            )
    resumed = reproduce(settings, dask="local", jobs=2, out=tmp_path, resume=True)
    assert [c.to_dict() for c in resumed] == [c.to_dict() for c in on_dask]  # nothing recomputed


def test_dask_without_distributed_names_the_extra(monkeypatch, capsys):
    real = builtins.__import__

    def no_distributed(name, *args, **kwargs):
        if name == "distributed" or name.startswith("distributed."):
            raise ImportError("No module named 'distributed'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_distributed)
    code = main(["reproduce", "--scenarios", "20-17", "--planners", "euclidean", "--dask", "local"])
    assert code == 2 and "qiskit-astar[cluster]" in capsys.readouterr().err


def test_grid_start_runs_each_optimiser_start_and_reports_its_spread(tmp_path):
    settings = ReproductionSettings(
        scenarios=("20-30",),
        seeds=(0, 1),
        planners=("qaoa", "cqrw"),
        backend="exact",
        grid=(("start", (0, 3)),),
    )
    labels = [v.label for v in settings.variants()]
    assert labels == ["qaoa[start=0]", "qaoa[start=3]", "cqrw"]  # cqrw draws no random numbers
    cells = reproduce(settings)
    env = generate_scenario("20-30", seed=1)
    for start in (0, 3):  # each row is plan(seed=start): the optimiser's start
        r = plan(env, planner="qaoa", backend="exact", seed=start, use_cache=False)
        assert cells[1].planners[f"qaoa[start={start}]"].length == pytest.approx(r.length)
    ratios = [[c.planners[f"qaoa[start={s}]"].ratio for c in cells] for s in (0, 3)]
    text = markdown_report(summarize(cells, tuple(labels)), settings, cells)
    row = next(line for line in text.splitlines() if line.startswith("| QAOA-A* | "))
    means = [np.mean(r) for r in ratios]
    assert f"{means[0]:.4f}, {means[1]:.4f}" in row and f"{np.std(means, ddof=1):.4f}" in row
    assert cells[0].produced_by["planners"]["qaoa[start=3]"]["start"] == 3


def test_grid_start_is_refused_without_a_seeded_planner():
    with pytest.raises(ValueError, match="grid start is no setting of cqrw"):
        ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("cqrw",), grid=(("start", (0, 1)),))


def _grid_cases() -> list[tuple[str, Any]]:
    """Every grid key of every quantum planner, with every value its declarations refuse."""
    specs = [PLANNERS[n] for n in PLANNERS if PLANNERS[n].quantum]
    keys = sorted({k for spec in specs for k in ReproductionSettings.grid_keys(spec)})
    return [
        (key, value)
        for key in keys
        for param in ReproductionSettings.grid_params(key, specs)
        for value in param.invalid_values()
    ]


@pytest.mark.parametrize(("key", "value"), _grid_cases())
def test_every_grid_key_refuses_what_its_declaration_refuses(key, value):
    planners = tuple(
        n for n in PLANNERS if PLANNERS[n].quantum and key in ReproductionSettings.grid_keys(PLANNERS[n])
    )
    with pytest.raises(InputError, match=rf"grid {key}\b"):
        ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=planners, grid=((key, (value,)),))


def test_the_time_against_the_paper_is_on_the_same_work(capsys, tmp_path):
    """QAOA-A* on 20-17 and 30-35: the paper's tables give 121.66 + 169.69 s for that work (its
    1983.8 s is both quantum planners on all six scenarios)."""
    argv = ["reproduce", "--planners", "euclidean,qaoa", "--scenarios", "20-17,30-35", "--backend", "exact"]
    assert main([*argv, "--json", "--out", str(tmp_path)]) == 0
    rows = json.loads(capsys.readouterr().out)
    ours = sum(r["seconds"] for r in rows if r["planner"] == "qaoa")
    md = (tmp_path / "reproduction.md").read_text()
    assert f"{ours:.1f} s against the paper's 291.35 s ({291.35 / ours:.0f}x)" in md
