from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon, box

from qiskit_astar import SCENARIOS, Environment, EnvironmentError_, generate_scenario
from qiskit_astar.environment import load_movingai_map, load_movingai_scen
from qiskit_astar.graph import build_graph


def _env(**kw):
    base = dict(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)], start=(1, 1), goal=(9, 1))
    base.update(kw)
    return Environment(**base)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"start": (5, 5)}, r"start \(5.0, 5.0\) is inside or on an obstacle"),
        ({"goal": (6, 4)}, r"goal \(6.0, 4.0\) is inside or on an obstacle"),  # on the boundary
        ({"goal": (11, 1)}, r"goal \(11.0, 1.0\) is outside the domain"),
        ({"bounds": (0, 0, 0, 10)}, "xmin < xmax"),
        (
            {"obstacles": [Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])]},
            "obstacle 0 is not a valid polygon",
        ),
        ({"obstacles": [LineString([(0, 0), (1, 1)])]}, "obstacle 0 must be a shapely Polygon"),
        ({"start": (float("nan"), 1)}, "start must be finite"),
    ],
)
def test_bad_environment(kwargs, match):
    with pytest.raises(EnvironmentError_, match=match):
        _env(**kwargs)


def test_geojson_round_trip(tmp_path):
    env = generate_scenario("20-35", seed=3)
    path = tmp_path / "env.geojson"
    env.save_geojson(path)
    back = Environment.load_geojson(path)
    assert back.fingerprint() == env.fingerprint()
    assert back.bounds == env.bounds and back.start == env.start and back.goal == env.goal
    assert all(a.equals_exact(b, 0) for a, b in zip(env.obstacles, back.obstacles, strict=True))
    assert back.density == pytest.approx(env.density)


def test_geojson_multipolygon_and_overrides():
    data = _env().to_geojson()
    data["features"][0]["geometry"] = shapely.geometry.mapping(
        shapely.MultiPolygon([box(4, 0, 6, 8), box(7, 7, 8, 8)])
    )
    env = Environment.from_geojson(json.loads(json.dumps(data)), start=(2, 2))
    assert env.start == (2.0, 2.0) and env.obstacles[0].geom_type == "MultiPolygon"


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda d: d.update(type="Feature"), "must be a FeatureCollection, got 'Feature'"),
        (lambda d: d.pop("bbox"), "needs a top-level 'bbox'"),
        (
            lambda d: d["features"].append(
                {
                    "type": "Feature",
                    "properties": {},
                    "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]},
                }
            ),
            "feature 3 has geometry 'LineString'",
        ),
        (
            lambda d: d["features"].append(
                {
                    "type": "Feature",
                    "properties": {},
                    "geometry": {
                        "type": "Polygon",
                        "coordinates": [[[0, 0], [2, 2], [2, 0], [0, 2], [0, 0]]],
                    },
                }
            ),
            "feature 3 is not a valid polygon: Self-intersection",
        ),
        (
            lambda d: d["features"].append(
                {
                    "type": "Feature",
                    "properties": {},
                    "geometry": {"type": "Polygon", "coordinates": "x"},
                }
            ),
            "feature 3 \\(Polygon\\) is malformed",
        ),
        (lambda d: d["features"].pop(), "no goal"),
    ],
)
def test_bad_geojson(mutate, match):
    data = _env().to_geojson()
    mutate(data)
    with pytest.raises(EnvironmentError_, match=match):
        Environment.from_geojson(data)


def test_geojson_file_errors(tmp_path):
    bad = tmp_path / "bad.geojson"
    bad.write_text("{not json")
    with pytest.raises(EnvironmentError_, match="is not JSON"):
        Environment.load_geojson(bad)
    with pytest.raises(EnvironmentError_, match="cannot read"):
        Environment.load_geojson(tmp_path / "missing.geojson")


@pytest.mark.parametrize("name", sorted(SCENARIOS))
@pytest.mark.parametrize("seed", [0, 7])
def test_scenarios_follow_the_protocol(name, seed):
    sc = SCENARIOS[name]
    env = generate_scenario(name, seed=seed)
    assert abs(env.density - sc.density) <= 0.01
    assert len(env.obstacles) == sc.obstacles
    assert env.start == sc.start and env.goal == sc.goal
    assert env.is_free(env.start) and env.is_free(env.goal)
    assert build_graph(env).connected()
    assert all(o.is_valid and o.geom_type == "Polygon" for o in env.obstacles)


def test_scenarios_are_reproducible_and_seeded():
    a, b, c = (generate_scenario("20-30", seed=s) for s in (5, 5, 6))
    assert a.fingerprint() == b.fingerprint() != c.fingerprint()


def test_unknown_scenario():
    with pytest.raises(ValueError, match="unknown scenario '40-10'; choose one of 20-17"):
        generate_scenario("40-10")


def test_movingai_map_cells(movingai):
    env = load_movingai_map(movingai / "arena.map")
    rows = (movingai / "arena.map").read_text().splitlines()[4:]
    blocked = np.array([[c in "@OTW" for c in r[:49]] for r in rows[:49]])
    # the area of the obstacles is the number of blocked cells (unit squares, merged runs)
    assert env.union.area == pytest.approx(blocked.sum())
    assert env.bounds == (-0.5, -0.5, 48.5, 48.5) and env.lattice_origin == (0.0, 0.0)
    y, x = np.argwhere(blocked)[0]
    assert not env.is_free((float(x), float(y)))
    problems = load_movingai_scen(movingai / "arena.map.scen")
    assert len(problems) == 160 and problems[0].optimal_length > 0


def test_movingai_bad_file(tmp_path):
    f = tmp_path / "x.map"
    f.write_text("type octile\nheight 2\nwidth 2\nmap\n..\n.?\n")
    with pytest.raises(EnvironmentError_, match=r"unknown map characters \['\?'\]"):
        load_movingai_map(f)
    f.write_text("hello\n")
    with pytest.raises(EnvironmentError_, match="is not a Moving AI map"):
        load_movingai_map(f)
