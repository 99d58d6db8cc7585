"""Fuzz: generated GeoJSON documents, Moving AI maps and scen files, and CLI option
values. Every run either succeeds or exits 2 (3: no path) with one line and no traceback.
"""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from qiskit_astar.cli import main
from qiskit_astar.experiments import ReproductionSettings, reproduce

FUZZ = settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

numbers = st.one_of(
    st.floats(-30, 30),
    st.integers(-5, 40),
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 0, 1e-300]),
)
anything = st.recursive(
    st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=5)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=12,
)
ring = st.lists(st.tuples(st.floats(0, 20), st.floats(0, 20)), min_size=0, max_size=6).map(
    lambda pts: [list(p) for p in pts] + ([list(pts[0])] if pts else [])
)
geometry = st.one_of(
    st.fixed_dictionaries({"type": st.just("Polygon"), "coordinates": st.lists(ring, max_size=2)}),
    st.fixed_dictionaries(
        {"type": st.just("MultiPolygon"), "coordinates": st.lists(st.lists(ring, max_size=2), max_size=2)}
    ),
    st.fixed_dictionaries({"type": st.just("Point"), "coordinates": st.lists(numbers, max_size=3)}),
    st.fixed_dictionaries({"type": st.sampled_from(["LineString", "Circle", ""]), "coordinates": anything}),
    anything,
)
feature = st.fixed_dictionaries(
    {
        "type": st.just("Feature"),
        "properties": st.one_of(
            st.fixed_dictionaries({"role": st.sampled_from(["start", "goal", "other", 3])}), anything
        ),
        "geometry": geometry,
    }
)
documents = st.one_of(
    st.fixed_dictionaries(
        {
            "type": st.sampled_from(["FeatureCollection", "Feature"]),
            "bbox": st.one_of(st.lists(numbers, min_size=4, max_size=4), anything),
            "features": st.one_of(st.lists(feature, max_size=5), anything),
        },
        optional={"origin": st.lists(numbers, max_size=3), "name": anything},
    ),
    anything,
)


def _check(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 2, 3), (argv, code, err)
    assert "Traceback" not in out + err
    if code:
        assert err.count("\n") == 1 and err.startswith("qiskit-astar"), err
    else:
        json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON {c}"))


def _feature(geometry, role=None):
    return {"type": "Feature", "properties": {"role": role} if role else {}, "geometry": geometry}


VALID = {
    "type": "FeatureCollection",
    "bbox": [0, 0, 12, 12],
    "features": [
        _feature({"type": "Polygon", "coordinates": [[[4, 0], [6, 0], [6, 8], [4, 8], [4, 0]]]}),
        _feature({"type": "Point", "coordinates": [1, 1]}, "start"),
        _feature({"type": "Point", "coordinates": [11, 1]}, "goal"),
    ],
}


@st.composite
def mutated(draw):
    """The valid document above with a few of its parts replaced by generated ones."""
    doc = json.loads(json.dumps(VALID))
    for _ in range(draw(st.integers(0, 3))):
        where = draw(st.sampled_from(["bbox", "bbox-item", "feature", "extra", "point", "drop", "origin"]))
        if where == "bbox":
            doc["bbox"] = draw(st.one_of(st.lists(numbers, min_size=4, max_size=4), anything))
        elif where == "bbox-item" and isinstance(doc["bbox"], list) and len(doc["bbox"]) == 4:
            doc["bbox"][draw(st.integers(0, 3))] = draw(numbers)
        elif where in ("feature", "drop") and doc["features"]:
            k = draw(st.integers(0, len(doc["features"]) - 1))
            if where == "feature":
                doc["features"][k] = draw(feature)
            else:
                doc["features"].pop(k)
        elif where == "extra":
            doc["features"].append(draw(feature))
        elif where == "point":
            doc["features"].append(
                {"type": "Feature", "properties": {"role": draw(st.sampled_from(["start", "goal"]))},
                 "geometry": {"type": "Point", "coordinates": draw(st.lists(numbers, max_size=3))}}
            )  # fmt: skip
        elif where == "origin":
            doc["origin"] = draw(st.lists(numbers, max_size=3))
    return doc


@FUZZ
@given(doc=st.one_of(mutated(), documents), cut=st.booleans())
def test_fuzz_geojson(tmp_path, capsys, doc, cut):
    path = tmp_path / "env.geojson"
    text = json.dumps(doc, allow_nan=True)
    path.write_bytes(text.encode() if not cut else text.encode()[: max(1, len(text) // 2)])
    _check(capsys, ["plan", "--env", str(path), "--json"])


map_text = st.builds(
    lambda h, w, rows, typ, extra: (
        f"type {typ}\nheight {h}\nwidth {w}\n{extra}map\n" + "\n".join(rows) + "\n"
    ),
    st.one_of(st.integers(-2, 6), st.text(max_size=3)),
    st.one_of(st.integers(-2, 6), st.text(max_size=3)),
    st.lists(st.text(alphabet=".@TGSWO?x \t", max_size=7), max_size=7),
    st.sampled_from(["octile", "hex", ""]),
    st.sampled_from(["", "height 3\n", "width 1e9\n", "garbage\n"]),
)


@FUZZ
@given(text=map_text, start=st.sampled_from([None, "0,0", "1,1", "-1,0", "nan,0", "2"]))
def test_fuzz_movingai_map(tmp_path, capsys, text, start):
    path = tmp_path / "m.map"
    path.write_text(text)
    argv = ["plan", "--map", str(path), "--graph", "grid8", "--planner", "octile", "--json"]
    _check(capsys, argv + (["--start", start] if start else []))


scen_line = st.lists(
    st.one_of(numbers.map(str), st.text(alphabet="0123456789.-x", max_size=4)), min_size=7, max_size=10
).map(lambda cells: "\t".join(cells))


@FUZZ
@given(lines=st.lists(scen_line, max_size=4), version=st.sampled_from(["version 1\n", "", "version 9\n"]))
def test_fuzz_scen(tmp_path, capsys, movingai, lines, version):
    path = tmp_path / "s.scen"
    path.write_text(version + "\n".join(lines) + "\n")
    code = main(["scen", str(movingai / "arena.map"), str(path), "--json"])
    out, err = capsys.readouterr()
    assert code in (0, 1, 2), err  # 1: a (fuzzed) published length that our optimum does not match
    assert "Traceback" not in out + err
    if code == 2:
        assert err.count("\n") == 1


BAD = ["", "nan", "inf", "-inf", "1e309", "-1", "0", "x", "0x10", "1,2,3", "-0", "2.5"]
OPTIONS = {  # option -> (planner, backend, values that must be handled as well as BAD)
    "--k": ("euclidean", "exact", ["1", "3", "256", "257"]),
    "--resolution": ("euclidean", "exact", ["0.5", "2", "1e-300", "0.001", "25"]),
    "--seed": ("euclidean", "exact", ["3", "99999999999999999999"]),
    "--bound": ("euclidean", "exact", ["1", "0.99", "1e300"]),
    "--start": ("euclidean", "exact", ["2,3", "0,0", "20,20", "21,0", "nan,1"]),
    "--graph": ("euclidean", "exact", ["grid8", "vertices", "hex"]),
    "--schedule": ("euclidean", "exact", ["lazy", "frontier", "depth"]),
    "--batch-rows": ("euclidean", "exact", ["1", "5", "1000001"]),
    "--alpha": ("qaoa", "exact", ["0", "10", "10.5", "1e-9"]),
    "--p": ("qaoa", "exact", ["2", "16", "17"]),
    "--qubits": ("cqrw", "exact", ["1", "3", "6", "7", "8"]),
    "--steps": ("cqrw", "exact", ["1", "64", "65"]),
    "--time": ("cqrw", "exact", ["1e-9", "1e9"]),
    "--formula": ("cqrw", "exact", ["lie", "rk4"]),
    "--shots": ("cqrw", "aer-shots", ["1", "7", "1000001"]),
    "--backend": ("cqrw", None, ["exact", "aer", "qpu", "fake:", "fake:Nowhere", "ibm:"]),
}


@FUZZ
@given(data=st.data(), option=st.sampled_from(sorted(OPTIONS)))
def test_fuzz_cli_options(capsys, data, option):
    planner, backend, good = OPTIONS[option]
    value = data.draw(st.one_of(st.sampled_from(good + BAD), st.text(max_size=4)))
    argv = [
        "plan",
        "--scenario",
        "20-17",
        "--planner",
        planner,
        "--preset",
        "hardware",
        "--json",
        option,
        value,
    ]
    if backend is not None:
        argv += ["--backend", backend]
    if planner == "euclidean":
        argv.remove("--preset")
        argv.remove("hardware")
    _check(capsys, argv)


def _stored_cell(tmp_path_factory):
    """A reproduction cell on disk, for the inconsistency fuzz below."""
    settings_ = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "zero"))
    out = tmp_path_factory.mktemp("cell")
    reproduce(settings_, out=out)
    return out / "cells" / "20-17_seed0.json", settings_


_FIELDS = ["scenario", "seed", "planners", "produced_by", "environment", "density", "graph_nodes"]
_FIELDS += ["obstacles"]


@FUZZ
@given(
    field=st.sampled_from(_FIELDS),
    replacement=st.one_of(anything, st.just("20-30"), st.just(1), st.just({})),
    drop_row=st.sampled_from([None, "euclidean", "zero"]),
)
def test_fuzz_inconsistent_cells_are_recomputed_never_used(tmp_path_factory, field, replacement, drop_row):
    """A stored cell whose fields disagree with each other or with the run is recomputed (with
    one line saying why), never used and never a crash."""
    path, settings_ = _stored_cell(tmp_path_factory)
    data = json.loads(path.read_text())
    original = json.loads(json.dumps(data))
    data[field] = replacement
    if drop_row is not None and isinstance(data.get("planners"), dict):
        data["planners"].pop(drop_row, None)
    path.write_text(json.dumps(data))
    lines: list[str] = []
    (cell,) = reproduce(settings_, out=path.parent.parent, resume=True, report=lines.append)
    changed = data != original
    assert (len(lines) == 1 and lines[0].startswith("resume: recomputing 1 stored cell(s)")) == changed
    assert set(cell.planners) == {"euclidean", "zero"} and cell.scenario == "20-17" and cell.seed == 0
    assert cell.planners["euclidean"].ratio == pytest.approx(1.0)
