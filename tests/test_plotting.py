from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.image import imread

from qiskit_astar import generate_scenario, plan
from qiskit_astar.experiments import ReproductionSettings, reproduce, summarize
from qiskit_astar.plotting import plot_plan, plot_summary, save_figure, write_figures


def test_plan_figure_draws_each_path(tmp_path):
    env = generate_scenario("20-17", seed=0)
    results = [plan(env, planner=n) for n in ("euclidean", "influence")]
    fig = plot_plan(env, results)
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    for r in results:
        (label,) = [k for k in lines if k.startswith(r.planner)]
        np.testing.assert_allclose(np.column_stack(lines[label].get_data()), np.asarray(r.path))
        assert f"{r.length:.2f}" in label
    save_figure(fig, tmp_path / "p.png")
    assert imread(tmp_path / "p.png").ndim == 3


def test_plan_figure_draws_the_exact_optimum_dashed_and_keeps_coinciding_paths_apart():
    env = generate_scenario("30-35", seed=0)
    results = [plan(env, planner=n) for n in ("euclidean", "zero")]  # both optimal: same length
    assert results[0].length == pytest.approx(results[1].length)
    fig = plot_plan(env, results)
    ax = fig.axes[0]
    (exact,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("exact optimum")]
    xy = np.column_stack(exact.get_data())
    assert np.sum(np.hypot(*np.diff(xy, axis=0).T)) == pytest.approx(results[0].exact_length)
    assert exact.get_linestyle() == "--"
    a, b = (ln for ln in ax.get_lines() if ln.get_label().split(":")[0] in ("euclidean", "zero"))
    assert (a.get_linestyle(), a.get_linewidth()) != (b.get_linestyle(), b.get_linewidth())
    assert b.get_linewidth() < a.get_linewidth()  # the later one is drawn narrower, on top
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= ax.get_window_extent().x1  # beside the map: it hides no obstacle


def test_summary_bars_are_the_ratios(tmp_path):
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "influence"))
    cells = reproduce(settings)
    rows = summarize(cells, settings.planners)
    fig = plot_summary(rows)
    heights = [p.get_height() for p in fig.axes[0].patches]
    assert heights == pytest.approx([r.length_mean / r.optimal_length for r in rows])
    marks = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "_"]
    assert [float(v) for ln in marks for v in ln.get_ydata()] == pytest.approx(
        [r.paper_length / r.optimal_length for r in rows if r.paper_length is not None]
    )
    times = [ln for ln in fig.axes[1].get_lines() if ln.get_marker() == "_"]
    assert [float(v) for ln in times for v in ln.get_ydata()] == pytest.approx(
        [r.paper_seconds for r in rows if r.paper_seconds is not None]
    )
    written = write_figures(cells, settings, tmp_path)
    assert [p.name for p in written] == ["scenario-20-17.png", "summary.png"]


def test_grid_figure_puts_the_device_error_beside_the_exact_spread():
    from qiskit_astar.plotting import plot_grid

    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("cqrw",),
        backend="aer-shots",
        grid={"shots": (32, 512)},
    )
    rows = summarize(reproduce(settings), settings.labels())
    assert [r.planner for r in rows] == ["cqrw[shots=32]", "cqrw[shots=512]"]
    fig = plot_grid(rows, settings, "shots")
    assert len(fig.axes) == 3
    error, spread = fig.axes[2].get_lines()
    assert list(error.get_ydata()) == pytest.approx([r.device_error for r in rows])
    assert list(spread.get_ydata()) == pytest.approx([r.exact_spread for r in rows])
    assert spread.get_linestyle() == "--" and spread.get_label() == "cqrw: exact h/d spread"
    assert all(r.device_error > 0 and r.exact_spread > 0 for r in rows)  # sampled, not exact
