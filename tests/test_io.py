from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from qiskit_astar import Environment, EnvironmentError_, generate_scenario
from qiskit_astar.exceptions import FileAccessError, FileFormatError, InputError
from qiskit_astar.experiments import check_scen
from qiskit_astar.io import (
    environment_from_geojson,
    environment_to_geojson,
    load_geojson,
    load_movingai_map,
    load_movingai_scen,
    save_geojson,
)


def _env(**kw):
    base = dict(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)], start=(1, 1), goal=(9, 1))
    base.update(kw)
    return Environment(**base)


def _env(**kw):
    base = dict(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)], start=(1, 1), goal=(9, 1))
    base.update(kw)
    return Environment(**base)


def test_geojson_round_trip(tmp_path):
    env = generate_scenario("20-35", seed=3)
    path = tmp_path / "env.geojson"
    save_geojson(env, path)
    back = load_geojson(path)
    assert back.fingerprint() == env.fingerprint()
    assert back.bounds == env.bounds and back.start == env.start and back.goal == env.goal
    assert all(a.equals_exact(b, 0) for a, b in zip(env.obstacles, back.obstacles, strict=True))
    assert back.density == pytest.approx(env.density)


def test_geojson_multipolygon_and_overrides():
    data = environment_to_geojson(_env())
    data["features"][0]["geometry"] = shapely.geometry.mapping(
        shapely.MultiPolygon([box(4, 0, 6, 8), box(7, 7, 8, 8)])
    )
    env = environment_from_geojson(json.loads(json.dumps(data)), start=(2, 2))
    assert env.start == (2.0, 2.0) and env.obstacles[0].geom_type == "MultiPolygon"


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda d: d.update(type="Feature"), "type must be one of 'FeatureCollection', got str 'Feature'"),
        (lambda d: d.pop("bbox"), "GeoJSON: lacks 'bbox'"),
        (lambda d: d.update(colour="red"), "GeoJSON: has unknown keys 'colour'"),
        (lambda d: d["features"][0]["geometry"]["coordinates"][0][0].append(3.0), r"has 3 items"),
        (
            lambda d: d["features"].append(
                {
                    "type": "Feature",
                    "properties": {},
                    "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]},
                }
            ),
            "features\\[3\\].geometry.type must be one of 'Polygon', 'MultiPolygon', 'Point', "
            "got str 'LineString'",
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
            "features\\[3\\].geometry.coordinates must be a list of at least 1 items, got str 'x'",
        ),
        (lambda d: d["features"].pop(), "no goal"),
    ],
)
def test_bad_geojson(mutate, match):
    data = environment_to_geojson(_env())
    mutate(data)
    with pytest.raises(InputError, match=match):
        environment_from_geojson(data)


def test_geojson_file_errors(tmp_path):
    bad = tmp_path / "bad.geojson"
    bad.write_text("{not json")
    with pytest.raises(FileFormatError, match="is not JSON"):
        load_geojson(bad)
    with pytest.raises(FileAccessError, match="cannot read"):
        load_geojson(tmp_path / "missing.geojson")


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
    with pytest.raises(FileFormatError, match=r"x.map:6: unknown map characters \['\?'\]"):
        load_movingai_map(f)
    f.write_text("hello\n")
    with pytest.raises(FileFormatError, match="x.map:1: expected one of 'type octile'"):
        load_movingai_map(f)


def test_deeply_nested_json_is_one_clean_error(tmp_path):
    """Regression: a RecursionError traceback before."""
    deep = tmp_path / "deep.geojson"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(FileFormatError, match="deep.geojson nests JSON too deeply"):
        load_geojson(deep)
    text = json.dumps(environment_to_geojson(_env()))
    nested = '{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": '
    nested += "[" * 5000 + "]" * 5000 + "}}, "
    inner = tmp_path / "inner.geojson"
    inner.write_text(text.replace('"features": [', '"features": [' + nested, 1))
    with pytest.raises(InputError, match="inner.geojson"):
        load_geojson(inner)


def test_file_errors_name_the_file(tmp_path):
    latin = tmp_path / "latin.geojson"
    latin.write_bytes(b'{"name": "caf\xe9"}')
    with pytest.raises(FileFormatError, match="latin.geojson is not UTF-8 text"):
        load_geojson(latin)
    m = tmp_path / "latin.map"
    m.write_bytes(b"type octile\nheight 1\nwidth 1\nmap\n\xe9\n")
    with pytest.raises(FileFormatError, match="latin.map is not UTF-8 text"):
        load_movingai_map(m)
    (tmp_path / "a-file").write_text("")
    with pytest.raises(FileAccessError, match="cannot write .*a-file/env.geojson"):
        save_geojson(_env(), tmp_path / "a-file" / "env.geojson")


def test_two_start_points_are_refused_with_file_and_feature():
    doc = environment_to_geojson(_env())
    doc["features"].append(dict(doc["features"][-2]))  # a second start
    with pytest.raises(EnvironmentError_, match="x.geojson: feature 3 is a second Point with role 'start'"):
        environment_from_geojson(doc, source="x.geojson")


def test_contradictory_map_header_is_refused_with_file_and_line(tmp_path):
    f = tmp_path / "twice.map"
    f.write_text("type octile\nheight 2\nwidth 2\nheight 3\nmap\n..\n..\n")
    with pytest.raises(FileFormatError, match=r"twice.map:4: 'height' is given twice"):
        load_movingai_map(f)
    f.write_text("type octile\nheight 2\nwidth 2\nheight 2\nmap\n..\n..\n")  # twice, even if equal
    with pytest.raises(FileFormatError, match=r"twice.map:4: 'height' is given twice"):
        load_movingai_map(f)
    f.write_text("type octile\nheight -2\nwidth 2\nmap\n")
    with pytest.raises(
        FileFormatError, match=r"twice.map:2: height must be an integer in \[1, 8192\], got int -2"
    ):
        load_movingai_map(f)
    f.write_text("type octile\nheight 1\nwidth 2\nmap\n...\n")
    with pytest.raises(FileFormatError, match=r"twice.map:5: a row of 3 cells, expected 2"):
        load_movingai_map(f)
    f.write_text("type octile\nheight 1\nwidth 2\nmap\n..\n@@\n")
    with pytest.raises(FileFormatError, match=r"twice.map:6: text after the 1 rows of the map"):
        load_movingai_map(f)


def test_a_scen_file_names_its_map_and_its_size(movingai, tmp_path):
    lines = (movingai / "arena.map.scen").read_text().splitlines()
    arena = movingai / "arena.map"
    for bad, match in (
        (
            lines[1].replace("arena.map", "other.map"),
            "the problem is of map 'maps/dao/other.map', not of 'arena.map'",
        ),
        (lines[1].replace("\t49\t49\t", "\t50\t49\t"), "the problem is of a 50 x 49 map, not 49 x 49"),
        (lines[1].replace("\t1\t11\t", "\t1\tnan\t"), "start y must be an integer in"),
        (lines[1].replace("\t1\t11\t", "\t49\t11\t"), "a cell outside the 49 x 49 map"),
    ):
        scen = tmp_path / "x.scen"
        scen.write_text("\n".join([lines[0], bad]) + "\n")
        with pytest.raises(FileFormatError, match=f"x.scen:2: {match}"):
            check_scen(arena, scen)
    scen.write_text("version 9\n" + "\n".join(lines[1:]) + "\n")
    with pytest.raises(FileFormatError, match="x.scen:1: expected 'version 1'"):
        check_scen(arena, scen)


def test_a_byte_order_mark_before_a_header_is_read_as_windows_editors_write_it(tmp_path, movingai):
    from qiskit_astar.io import load_movingai_map, load_movingai_scen

    for name in ("arena.map", "arena.map.scen"):
        (tmp_path / name).write_bytes(b"\xef\xbb\xbf" + (movingai / name).read_bytes())
    plain = load_movingai_scen(movingai / "arena.map.scen")
    assert load_movingai_scen(tmp_path / "arena.map.scen") == plain and len(plain) > 10
    assert (
        load_movingai_map(tmp_path / "arena.map").obstacles
        == load_movingai_map(movingai / "arena.map").obstacles
    )


def test_a_map_too_large_is_refused_from_its_header(tmp_path):
    from qiskit_astar.io import load_movingai_map
    from qiskit_astar.io.movingai import MAX_CELLS

    path = tmp_path / "huge.map"
    path.write_text("type octile\nheight 8192\nwidth 8192\nmap\n")  # no rows: never read that far
    with pytest.raises(
        FileFormatError, match=f"8192 x 8192 map has 67,108,864 cells, more than the {MAX_CELLS:,}"
    ):
        load_movingai_map(path)


@pytest.mark.parametrize("length", ["1e-320", "0.5"])
def test_an_optimal_length_shorter_than_one_move_is_refused(tmp_path, length):
    from qiskit_astar.io import load_movingai_scen

    path = tmp_path / "x.scen"
    path.write_text(f"version 1\n0\tarena.map\t49\t49\t1\t1\t2\t2\t{length}\n")
    with pytest.raises(FileFormatError, match="optimal length must be 0 or at least 1"):
        load_movingai_scen(path)
