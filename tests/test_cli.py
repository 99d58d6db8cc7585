from __future__ import annotations

import json
import subprocess
import sys

import networkx as nx
import pytest
from _contract import PLAN_JSON_KEYS
from _figures import assert_figure

from qiskit_astar import GraphConfig, build_graph, generate_scenario, load_movingai_map
from qiskit_astar.cli import main


def dijkstra(env, **graph):
    """networkx's optimum on our graph of ``env``: the oracle of the planners' lengths."""
    g = build_graph(env, GraphConfig(**graph))
    return nx.dijkstra_path_length(g.to_networkx(), g.start, g.goal)


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_plan_json(capsys, tmp_path):
    png = tmp_path / "p.png"
    code, out, _ = run(
        capsys,
        "plan",
        "--scenario",
        "20-30",
        "--seed",
        "2",
        "--json",
        "--plot",
        str(png),
        "--save-env",
        str(tmp_path / "e.geojson"),
    )
    assert code == 0
    assert_figure(png)
    d = json.loads(out)
    assert set(PLAN_JSON_KEYS) <= set(d)
    assert d["length"] == pytest.approx(d["optimal_length"])
    code, out2, _ = run(capsys, "plan", "--env", str(tmp_path / "e.geojson"), "--json")
    assert json.loads(out2)["length"] == pytest.approx(d["length"])


def test_plan_several_planners_table(capsys):
    code, out, _ = run(
        capsys,
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        "euclidean,influence",
        "--graph",
        "grid8",
        "--lazy",
    )
    rows = {line.split()[0]: line.split() for line in out.splitlines()[3:]}
    best = dijkstra(generate_scenario("20-17"), kind="grid8")
    assert code == 0 and float(rows["euclidean"][1]) == pytest.approx(best, abs=1e-3)
    assert float(rows["influence"][1]) >= best - 1e-3 and float(rows["influence"][2]) == pytest.approx(
        best, abs=1e-3
    )


def test_plan_map(capsys, movingai):
    code, out, _ = run(
        capsys,
        "plan",
        "--map",
        str(movingai / "arena.map"),
        "--graph",
        "grid8",
        "--planner",
        "octile",
        "--start",
        "3,3",
        "--goal",
        "40,40",
        "--json",
    )
    env = load_movingai_map(movingai / "arena.map", start=(3, 3), goal=(40, 40))
    assert code == 0 and json.loads(out)["length"] == pytest.approx(dijkstra(env, kind="grid8"))


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["plan", "--scenario", "20-30", "--start", "5,-3"],
            "start (5.0, -3.0) is outside the domain",
        ),
        (
            ["plan", "--scenario", "99-1"],
            "--scenario must be one of 20-17, 20-30, 20-35, 30-17, 30-30, 30-35, got '99-1'",
        ),
        (
            ["plan", "--scenario", "20-30", "--planner", "cqrw", "--backend", "aer-shots", "--shots", "0"],
            "--shots must be an integer in [1, 1000000], got 0",
        ),
        (
            ["plan", "--scenario", "20-30", "--shots", "10"],
            "--shots applies to quantum planners, not to euclidean",
        ),
        (
            ["plan", "--scenario", "20-30", "--seed", "-1"],
            "--seed must be an integer in [0, 4294967295], got -1",
        ),
        (["plan", "--scenario", "20-30", "--bound", "nan"], "--bound must be in [1, 1e+12], got nan"),
        (
            ["plan", "--scenario", "20-30", "--planner", "euclidean,euclidean"],
            "(one is given twice)",
        ),
        (
            ["plan", "--scenario", "20-30", "--p", "2"],
            "--p applies to qaoa, not to euclidean",
        ),
        (
            ["plan", "--scenario", "20-30", "--planner", "cqrw", "--p", "2"],
            "--p applies to qaoa, not to cqrw",
        ),
        (
            ["plan", "--scenario", "20-30", "--planner", "nope"],
            "--planner must be one of zero, euclidean, octile, influence, qaoa, cqrw, got 'nope'",
        ),
        (["plan", "--scenario", "20-30", "--resolution", "0"], "--resolution must be in (0, 1e+06], got 0.0"),
        (["plan", "--scenario", "20-30", "--k", "0"], "--k must be an integer in [1, 4096], got 0"),
        (["plan", "--scenario", "20-30", "--resolution", "0.001"], "exceeds the limit"),
        (
            ["plan", "--scenario", "20-30", "--graph", "hex"],
            "--graph must be one of knn, grid8, vertices, got 'hex'",
        ),
        (["plan", "--env", "/nonexistent.geojson"], "cannot read /nonexistent.geojson"),
    ],
)
def test_bad_input_one_line(capsys, argv, message):
    code, _, err = run(capsys, *argv)
    assert code == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_start_inside_obstacle(capsys, tmp_path):
    run(capsys, "plan", "--scenario", "20-35", "--save-env", str(tmp_path / "e.geojson"))
    env = json.loads((tmp_path / "e.geojson").read_text())
    ring = env["features"][0]["geometry"]["coordinates"][0]
    cx = sum(p[0] for p in ring[:-1]) / (len(ring) - 1)
    cy = sum(p[1] for p in ring[:-1]) / (len(ring) - 1)
    code, _, err = run(capsys, "plan", "--env", str(tmp_path / "e.geojson"), "--start", f"{cx},{cy}")
    assert code == 2 and "is inside or on an obstacle" in err


def test_no_path_exit_3(tmp_path):
    env = {
        "type": "FeatureCollection",
        "bbox": [0, 0, 10, 10],
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {
                    "type": "Polygon",
                    "coordinates": [[[4, 0], [6, 0], [6, 10], [4, 10], [4, 0]]],
                },
            },
            {
                "type": "Feature",
                "properties": {"role": "start"},
                "geometry": {"type": "Point", "coordinates": [1, 1]},
            },
            {
                "type": "Feature",
                "properties": {"role": "goal"},
                "geometry": {"type": "Point", "coordinates": [9, 1]},
            },
        ],
    }
    path = tmp_path / "wall.geojson"
    path.write_text(json.dumps(env))
    proc = subprocess.run(
        [sys.executable, "-m", "qiskit_astar.cli", "plan", "--env", str(path)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 3
    assert proc.stderr.startswith("qiskit-astar: no path:") and "Traceback" not in proc.stderr


def test_scen_arena_matches_every_published_length(capsys, movingai):
    code, out, _ = run(
        capsys,
        "scen",
        str(movingai / "arena.map"),
        str(movingai / "arena.map.scen"),
        "--graph",
        "grid8",
        "--json",
    )
    d = json.loads(out)
    assert code == 0 and d["problems"] == 160 and d["matched"] == 160
    assert d["worst_difference"] < 1e-3


def test_scen_maze_sample(capsys, movingai):
    maze = movingai / "maze512-32-9.map"
    code, out, _ = run(capsys, "scen", str(maze), f"{maze}.scen", "--limit", "6", "--json")
    d = json.loads(out)
    assert code == 0 and d["matched"] == d["problems"] == 6


@pytest.mark.slow
def test_scen_maze_whole_file(capsys, movingai, tmp_path):
    """All 8,010 problems of maze512-32-9 in two processes, each row written as it completes."""
    maze = movingai / "maze512-32-9.map"
    rows = tmp_path / "rows.jsonl"
    code, out, _ = run(capsys, "scen", str(maze), f"{maze}.scen", "--jobs", "2", "--out", str(rows), "--json")
    d = json.loads(out)
    assert code == 0 and d["matched"] == d["problems"] == 8010 and d["unsolved"] == []
    assert len(rows.read_text().splitlines()) == 8011  # the header and a row per problem


def test_plan_qaoa_json_and_cache(capsys, tmp_path):
    argv = [
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        "qaoa",
        "--backend",
        "aer",
        "--eager",
        "--cache-dir",
        str(tmp_path),
        "--json",
    ]
    code, out, _ = run(capsys, *argv)
    first = json.loads(out)
    assert code == 0 and first["cache"] == "miss" and first["optimizer_evaluations"] > 0
    code, out, _ = run(capsys, *argv)
    second = json.loads(out)
    assert second["cache"] == "hit" and second["optimizer_evaluations"] == 0
    assert second["jobs"] == 1 and second["circuits"] > 0 and second["path"] == first["path"]
    assert second["length"] <= second["bound"] * second["optimal_length"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["plan", "--scenario", "20-17", "--planner", "qaoa", "--p", "0"],
            "--p must be an integer in [1, 16], got 0",
        ),
        (
            ["plan", "--scenario", "20-17", "--planner", "qaoa", "--p", "99"],
            "--p must be an integer in [1, 16]",
        ),
        (
            ["plan", "--scenario", "20-17", "--planner", "qaoa", "--alpha", "12"],
            "--alpha must be in [0, 10], got 12.0",
        ),
        (
            ["plan", "--scenario", "20-17", "--planner", "qaoa", "--backend", "nope"],
            "unknown backend 'nope'",
        ),
    ],
)
def test_plan_qaoa_bad_input(capsys, argv, message):
    code, _, err = run(capsys, *argv)
    assert code == 2 and message in err and "Traceback" not in err


def test_circuits_report(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("QISKIT_ASTAR_CACHE_DIR", str(tmp_path))
    png = tmp_path / "qaoa.png"
    code, out, _ = run(
        capsys,
        "circuits",
        "--planner",
        "qaoa",
        "--backend",
        "fake:FakeFez",
        "--synthesis",
        "gray",
        "--json",
        "--draw",
        str(png),
    )
    d = json.loads(out)
    assert code == 0 and d["logical"]["qubits"] == 8 and d["logical"]["two_qubit_gates"] == 2**8 - 2
    assert d["transpiled"]["two_qubit_gates"] > 0 and d["transpiled"]["qubits"] == 8
    assert_figure(png)


def test_plan_cqrw_json(capsys):
    code, out, _ = run(
        capsys,
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        "cqrw",
        "--backend",
        "exact",
        "--steps",
        "4",
        "--formula",
        "lie",
        "--json",
    )
    d = json.loads(out)
    assert code == 0 and d["trotter_error"] <= 0.05 and d["cqrw"]["steps"] == 4
    assert d["optimal_length"] == pytest.approx(dijkstra(generate_scenario("20-17")))
    assert (d["jobs"], d["circuits"], d["shots"]) == (0, 0, 0)  # exact: no circuit ran


def test_start_equal_goal_is_strict_json(capsys):
    """Regression: the ratio was printed as NaN."""
    code, out, _ = run(capsys, "plan", "--scenario", "20-17", "--start", "2,2", "--goal", "2,2", "--json")
    d = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert code == 0 and d["length"] == 0 and d["ratio"] == 1.0


def test_circuits_cqrw(capsys):
    code, out, _ = run(capsys, "circuits", "--planner", "cqrw", "--steps", "1", "--json")
    d = json.loads(out)
    assert code == 0 and d["logical"]["qubits"] == 4 and d["logical"]["parameters"] == 135


def test_version_is_the_pyproject_version(capsys):
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "pyproject.toml").read_text()
    expected = re.search(r'^version = "([^"]+)"', text, re.M).group(1)
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"qiskit-astar {expected}"


def _subparsers():
    import argparse

    from qiskit_astar.cli.parser import build_parser

    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return sorted(sub.choices.items())


@pytest.mark.parametrize(("command", "parser"), _subparsers(), ids=[c for c, _ in _subparsers()])
def test_help_says_each_heading_and_each_range_once(command, parser):
    import re

    titles = [g.title for g in parser._action_groups if g._group_actions]
    assert len(titles) == len(set(titles)), titles
    for action in parser._actions:
        ranges = re.findall(r"in [\[(][^\])]*[\])]", action.help or "")
        assert len(ranges) <= 1, (action.option_strings, action.help)
