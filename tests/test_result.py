from __future__ import annotations

import json
import math

import pytest
from shapely.geometry import box

from qiskit_astar import Environment, build_graph, plan
from qiskit_astar.result import format_table, references

# One box in the way: the shortest path bends over its two top corners (4, 8) and (6, 8).
ENV = Environment(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)], start=(1, 1), goal=(9, 1))
EXACT = 2 * math.hypot(3, 7) + 2


def test_exact_optimum_is_the_analytic_one():
    refs = references(build_graph(ENV))
    assert refs.exact_length == pytest.approx(EXACT)
    assert refs.optimal_length >= EXACT


def test_ratio_and_strict_json_when_start_is_goal():
    r = plan(ENV.replace(goal=(1, 1)), planner="euclidean")
    assert r.length == 0 and r.optimal_length == 0 and r.ratio == 1.0
    json.dumps(r.to_dict(), allow_nan=False)  # no NaN anywhere


def test_to_dict_flattens_the_planner_numbers():
    r = plan(ENV, planner="cqrw", backend="exact", preset="hardware")
    d = r.to_dict()
    assert d["trotter_error"] == r.stats.trotter_error and "extra" not in d
    assert d["ratio"] == pytest.approx(r.length / r.optimal_length)
    assert d["path"][0] == [1.0, 1.0] and d["path"][-1] == [9.0, 1.0]


def test_table_shows_the_numbers():
    r = plan(ENV, planner="euclidean")
    lines = format_table([r]).splitlines()
    row = lines[2].split()
    assert lines[0].split()[:5] == ["planner", "length", "optimal", "exact", "ratio"]
    assert row[0] == "euclidean" and float(row[1]) == pytest.approx(r.length, abs=1e-3)
    assert float(row[3]) == pytest.approx(EXACT, abs=1e-3) and row[4] == "1.000"


def test_plan_result_carries_typed_stats_and_usage():
    from qiskit_astar import generate_scenario, plan
    from qiskit_astar.heuristics import HeuristicStats, QAOAStats

    r = plan(generate_scenario("20-17", seed=0), planner="qaoa", backend="aer")
    assert isinstance(r.stats, QAOAStats) and list(r.stats.qaoa_gamma) == r.stats.qaoa_gamma
    assert (r.usage.jobs, r.usage.circuits, r.usage.shots) == (r.jobs, r.circuits, r.shots)
    assert r.usage.jobs == r.heuristic_batches  # one job per batch on aer
    d = r.to_dict()
    assert "stats" not in d and "usage" not in d and d["qaoa_gamma"] == list(r.stats.qaoa_gamma)
    c = plan(generate_scenario("20-17", seed=0), planner="euclidean")
    assert type(c.stats) is HeuristicStats and c.usage is None
    from qiskit_astar.planner import get_planner  # the registry says which type each reports

    assert (
        type(r.stats) is get_planner("qaoa").stats_type
        and get_planner("euclidean").stats_type is HeuristicStats
    )


_FIRST_PLANS = """
import json
from qiskit_astar import generate_scenario, plan
env = generate_scenario("20-17", seed=0)
first, second = (plan(env, planner=p) for p in ("euclidean", "influence"))
print(json.dumps([first.seconds.setup, second.seconds.setup, first.seconds.total, second.seconds.total]))
"""


def test_the_processes_one_time_set_up_is_reported_apart_from_each_plan():
    """The first plan of a process loaded the compiled search inside its own time (1.4 s
    against the next planner's 0.013 s on the same graph)."""
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", _FIRST_PLANS], capture_output=True, text=True, check=True)
    setup_first, setup_second, total_first, total_second = json.loads(out.stdout)
    assert setup_first > 0 and setup_second == 0.0
    assert total_first < setup_first  # the load is not in the first plan's time


def test_the_table_says_why_a_statevector_backend_shows_no_shots():
    from qiskit_astar import generate_scenario, plan
    from qiskit_astar.result import format_table

    env = generate_scenario("20-17", seed=0)
    table = format_table([plan(env, planner="cqrw", backend="aer")])
    assert "shots 0 beside circuits: exact expectation values" in table
    assert "shots 0 beside" not in format_table([plan(env, planner="cqrw", backend="aer-shots")])
