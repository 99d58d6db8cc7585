from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.image import imread  # noqa: E402

from qiskit_astar import generate_scenario, plan  # noqa: E402
from qiskit_astar.experiments import ReproductionSettings, reproduce, summarize  # noqa: E402
from qiskit_astar.plotting import plot_plan, plot_summary, save_figure, write_figures  # noqa: E402


def test_plan_figure_draws_each_path(tmp_path):
    env = generate_scenario("20-17", seed=0)
    results = [plan(env, planner=n) for n in ("euclidean", "influence")]
    fig = plot_plan(env, results)
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    for r in results:
        (label,) = [k for k in lines if k.startswith(r.planner)]
        np.testing.assert_allclose(np.column_stack(lines[label].get_data()), np.asarray(r.path))
    save_figure(fig, tmp_path / "p.png")
    assert imread(tmp_path / "p.png").ndim == 3


def test_summary_bars_are_the_ratios(tmp_path):
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "influence"))
    cells = reproduce(settings)
    rows = summarize(cells, settings.planners)
    fig = plot_summary(rows)
    heights = [p.get_height() for p in fig.axes[0].patches]
    assert heights == pytest.approx([r.length_mean / r.optimal_length for r in rows])
    written = write_figures(cells, settings, tmp_path)
    assert [p.name for p in written] == ["scenario-20-17.png", "summary.png"]
