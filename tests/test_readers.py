"""Fuzz tests generated from each reader's schema: every field of a valid document written by
our own code, replaced by each value its declaration refuses (or removed, or joined by an
unknown key), must be refused by the reader naming the file, or recomputed where the reader
reads back what it wrote (a cell, a row, a cache entry): never used, never a crash.

The mutations come from the schemas (``Spec.mutations``): a field added to a format later is
fuzzed without anyone writing a test for it.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from qiskit_astar import build_graph, generate_scenario
from qiskit_astar._schema import Number, mutated
from qiskit_astar.backends import ExactBackend, JobCheckpoints
from qiskit_astar.backends.checkpoint import ARRAYS
from qiskit_astar.backends.estimate import Estimate
from qiskit_astar.exceptions import FileFormatError, InputError
from qiskit_astar.experiments import ReproductionSettings, check_scen, reproduce
from qiskit_astar.experiments.conformance import HEADER_SCHEMA, ROW_SCHEMA, ScenRow
from qiskit_astar.experiments.reproduction import CELL_SCHEMA, _stored_cell
from qiskit_astar.experiments.run_folder import MANIFEST, MANIFEST_SCHEMA, RunFolder
from qiskit_astar.heuristics import ParameterCache
from qiskit_astar.heuristics.qaoa_parameters import ENTRY_SCHEMA, _key_fields, find_parameters
from qiskit_astar.io import environment_to_geojson
from qiskit_astar.io.geojson import GEOJSON_SCHEMA, environment_from_geojson
from qiskit_astar.io.movingai import MAP_HEADER, SCEN_FIELDS, load_movingai_map, load_movingai_scen
from qiskit_astar.models import QAOAConfig, QAOAModel

MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"


def _cases(schema, document):
    return [(path, value) for path, value in schema.mutations(document)]


def _id(x):
    return repr(x)[:50]


# ---------------------------------------------------------------------- reproduction cells
@pytest.fixture(scope="module")
def cell_run(tmp_path_factory):
    settings = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "zero"))
    out = tmp_path_factory.mktemp("cells")
    reproduce(settings, out=out)
    path = out / "cells" / "20-17_seed0.json"
    return settings, path, json.loads(path.read_text())


_SETTINGS = ReproductionSettings(scenarios=("20-17",), seeds=(0,), planners=("euclidean", "zero"))
_CELL = json.loads(json.dumps(reproduce(_SETTINGS)[0].to_dict()))
CELL_CASES = _cases(CELL_SCHEMA, _CELL)


def test_a_stored_cell_is_reused_as_it_is(cell_run):
    settings, path, _ = cell_run
    cell, why = _stored_cell(path, settings.produced_by("20-17", 0))
    assert why == "" and cell is not None and cell.planners["euclidean"].ratio == 1.0


@pytest.mark.parametrize(("where", "value"), CELL_CASES, ids=_id)
def test_a_cell_with_a_wrong_field_is_recomputed_never_used(cell_run, tmp_path, where, value):
    settings, path, document = cell_run
    damaged = tmp_path / "cells" / path.name
    damaged.parent.mkdir()
    damaged.write_text(json.dumps(mutated(document, where, value), allow_nan=True))
    cell, why = _stored_cell(damaged, settings.produced_by("20-17", 0))
    assert cell is None and why, (where, value)


@pytest.mark.parametrize(
    ("change", "why"),
    [
        (lambda d: d["planners"]["zero"].update(length=d["planners"]["zero"]["length"] + 1), "path is"),
        (lambda d: d["planners"]["zero"].update(ratio=2.0), "ratio is"),
        (
            lambda d: d["planners"]["zero"].update(
                optimal_length=d["planners"]["zero"]["length"] / 1.01, ratio=1.01
            ),
            "other optima",
        ),
        (lambda d: d["planners"]["zero"].update(path=[d["planners"]["zero"]["path"][0]]), "path is"),
        (lambda d: d.update(straight_line=1.0), "straight_line"),
        (lambda d: d.update(perfect_expansions=3), "perfect_expansions"),
    ],
)
def test_a_cell_whose_redundant_fields_disagree_is_recomputed(cell_run, tmp_path, change, why):
    settings, path, document = cell_run
    data = json.loads(json.dumps(document))
    change(data)
    damaged = tmp_path / "cells" / path.name
    damaged.parent.mkdir()
    damaged.write_text(json.dumps(data))
    cell, reason = _stored_cell(damaged, settings.produced_by("20-17", 0))
    assert cell is None and why in reason, reason


def test_a_cell_stored_under_another_name_is_recomputed(cell_run, tmp_path):
    settings, path, document = cell_run
    moved = tmp_path / "cells" / "20-17_seed1.json"
    moved.parent.mkdir()
    moved.write_text(json.dumps(document))
    cell, why = _stored_cell(moved, settings.produced_by("20-17", 1))
    assert cell is None and "stored as 20-17_seed1.json" in why


# ---------------------------------------------------------------------- scen rows
@pytest.fixture(scope="module")
def scen_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("rows") / "rows.jsonl"
    arena = MOVINGAI / "arena.map"
    check_scen(arena, f"{arena}.scen", limit=2, out=out)
    header, *rows = out.read_text().splitlines()
    return json.loads(header), [json.loads(r) for r in rows]


_PROBLEMS = {p.line: p for p in load_movingai_scen(MOVINGAI / "arena.map.scen")}
_ROW = {
    "line": 2, "bucket": 0, "start": [1.0, 11.0], "goal": [1.0, 12.0], "published": 1.0, "length": 1.0,
    "expansions": 1, "heuristic_evaluations": 2, "jobs": 0, "seconds": 0.001,
}  # fmt: skip
ROW_CASES = _cases(ROW_SCHEMA, _ROW)


def test_a_stored_row_parses_back(scen_rows):
    _, rows = scen_rows
    for row in rows:
        assert ScenRow.from_dict(row, _PROBLEMS[row["line"]]).to_dict() == {
            **row, "start": tuple(row["start"]), "goal": tuple(row["goal"])
        }  # fmt: skip


@pytest.mark.parametrize(("where", "value"), ROW_CASES, ids=_id)
def test_a_row_with_a_wrong_field_is_refused(where, value):
    ScenRow.from_dict(_ROW, _PROBLEMS[2])  # the valid one parses
    with pytest.raises(FileFormatError):
        ScenRow.from_dict(mutated(_ROW, where, value), _PROBLEMS[2], "rows.jsonl:3:")


@pytest.mark.parametrize(
    ("where", "value"), _cases(HEADER_SCHEMA, {"produced_by": {"graph": "grid8"}}), ids=_id
)
def test_a_rows_file_whose_header_is_wrong_is_never_replaced(tmp_path, where, value):
    arena = MOVINGAI / "arena.map"
    out = tmp_path / "rows.jsonl"
    check_scen(arena, f"{arena}.scen", limit=1, out=out)
    header, *rows = out.read_text().splitlines()
    bad = mutated(json.loads(header), where, value)
    out.write_text("\n".join([json.dumps(bad), *rows]) + "\n")
    with pytest.raises(InputError):  # never reused
        check_scen(arena, f"{arena}.scen", limit=1, out=out, resume=True)
    if not (isinstance(bad, dict) and isinstance(bad.get("produced_by"), dict) and len(bad) == 1):
        with pytest.raises(InputError, match="not a scen rows file of ours"):  # never replaced
            check_scen(arena, f"{arena}.scen", limit=1, out=out, overwrite=True)


# ---------------------------------------------------------------------- QAOA parameter cache
@pytest.fixture(scope="module")
def qaoa_entry(tmp_path_factory):
    directory = tmp_path_factory.mktemp("cache")
    model = QAOAModel(build_graph(generate_scenario("20-17", seed=0)), QAOAConfig())
    cache = ParameterCache(directory)
    find_parameters(model, ExactBackend(model), cache=cache)
    (entry,) = (directory / "qaoa").glob("*.json")
    return model, directory, entry, json.loads(entry.read_text())


def _entry_cases():
    model = QAOAModel(build_graph(generate_scenario("20-17", seed=0)), QAOAConfig())
    document = {"gamma": [1.0], "beta": [2.0], "energy": 0.9, "evaluations": 40, "key_fields": {"a": 1}}
    del model
    return _cases(ENTRY_SCHEMA, document)


@pytest.mark.parametrize(("where", "value"), _entry_cases(), ids=_id)
def test_a_cache_entry_with_a_wrong_field_is_recomputed_never_used(qaoa_entry, tmp_path, where, value):
    model, _, entry, document = qaoa_entry
    if where and where[0] == "key_fields" and len(where) > 1:
        where = ("key_fields", "unexpected")
    directory = tmp_path / "c"
    (directory / "qaoa").mkdir(parents=True)
    damaged = directory / "qaoa" / entry.name
    damaged.write_text(json.dumps(mutated(document, where, value), allow_nan=True))
    cache = ParameterCache(directory)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        found = cache.load(_key_fields(model, ExactBackend(model), 0, 60), 1)
    assert found is None and any(
        "ignoring corrupt QAOA parameter cache entry" in str(w.message) for w in caught
    )


# ---------------------------------------------------------------------- job checkpoints
def _checkpoint(tmp_path, arrays):
    cp = JobCheckpoints(tmp_path)
    key = "k" * 32
    import io

    buf = io.BytesIO()
    np.savez(buf, **arrays)
    (tmp_path / f"job-{key}.npz").write_bytes(buf.getvalue())
    return cp, key


_GOOD = {
    "key": np.array("k" * 32),
    "values": np.ones((2, 3)),
    "stderr": np.zeros((2, 3)),
    "shots": np.array(8),
}
CHECKPOINT_CASES = [
    *[{k: v for k, v in _GOOD.items() if k != name} for name in ("key", "values")],  # a required array gone
    {**_GOOD, "extra": np.ones(1)},
    *[{**_GOOD, name: np.array(["x"] * 6).reshape(2, 3)} for name in ("values", "stderr")],
    {**_GOOD, "values": np.ones((3, 2))},
    {**_GOOD, "values": np.full((2, 3), np.nan)},
    {**_GOOD, "stderr": -np.ones((2, 3))},
    {**_GOOD, "shots": np.array(0)},
    {**_GOOD, "shots": np.array([1, 2])},
    {**_GOOD, "key": np.array("other")},
]


def test_every_checkpoint_array_is_declared_and_a_good_one_loads(tmp_path):
    assert set(_GOOD) == set(ARRAYS)
    cp, key = _checkpoint(tmp_path, _GOOD)
    est = cp.load(key, (2, 3))
    assert isinstance(est, Estimate) and est.shots == 8 and est.values.tolist() == [[1.0] * 3] * 2


@pytest.mark.parametrize("arrays", CHECKPOINT_CASES, ids=lambda a: ",".join(sorted(a)))
def test_a_damaged_checkpoint_is_run_again_never_used(tmp_path, arrays):
    cp, key = _checkpoint(tmp_path, arrays)
    with pytest.warns(RuntimeWarning, match="ignoring damaged job checkpoint"):
        assert cp.load(key, (2, 3)) is None


# ---------------------------------------------------------------------- GeoJSON
_ENV = generate_scenario("20-17", seed=0)
_GEOJSON = environment_to_geojson(_ENV)
GEOJSON_CASES = _cases(GEOJSON_SCHEMA, _GEOJSON)


def test_the_geojson_schema_reads_what_we_write():
    assert environment_from_geojson(GEOJSON_SCHEMA.check(_GEOJSON, "x:")).fingerprint() == _ENV.fingerprint()


@pytest.mark.parametrize(("where", "value"), GEOJSON_CASES, ids=_id)
def test_a_geojson_with_a_wrong_field_is_refused_naming_the_file(where, value):
    with pytest.raises(InputError, match="scene.geojson"):
        environment_from_geojson(mutated(_GEOJSON, where, value), source="scene.geojson")


# ---------------------------------------------------------------------- run.json
@pytest.mark.parametrize(
    ("where", "value"),
    _cases(MANIFEST_SCHEMA, {"format": 1, "version": "0.1.0", "files": ["a.png"]}),
    ids=_id,
)
def test_a_damaged_run_record_replaces_nothing(tmp_path, where, value):
    (tmp_path / "a.png").write_bytes(b"mine")
    good = {"format": 1, "version": "0.1.0", "files": ["a.png"]}
    (tmp_path / MANIFEST).write_text(json.dumps(mutated(good, where, value), allow_nan=True))
    folder = RunFolder(tmp_path)
    recorded = folder.files == ["a.png"]
    with pytest.raises(InputError, match="a.png"):
        folder.prepare([tmp_path / "a.png"], resume=False, overwrite=False)
    if not recorded:  # damaged: the file is no longer proven ours, so it is kept
        with pytest.raises(InputError, match="no run of ours recorded"):
            folder.prepare([tmp_path / "a.png"], resume=False, overwrite=True)
        assert (tmp_path / "a.png").read_bytes() == b"mine"


# ---------------------------------------------------------------------- .map and .scen
_HEADER = {"type": "octile", "height": 2, "width": 3}


def _map_text(header):
    lines = [f"{k} {v}" for k, v in header.items() if v is not None]
    return "\n".join([*lines, "map", "...", ".@."]) + "\n"


@pytest.mark.parametrize(("where", "value"), _cases(MAP_HEADER, _HEADER), ids=_id)
def test_a_map_header_with_a_wrong_field_is_refused_with_file_and_line(tmp_path, where, value):
    load_movingai_map(_write(tmp_path / "m.map", _map_text(_HEADER)))  # the valid one reads
    doc = mutated(_HEADER, where, value)
    if not isinstance(doc, dict):
        doc = {"type": doc}
    text = "\n".join(f"{k} {v}" for k, v in doc.items()) + "\nmap\n...\n.@.\n"
    with pytest.raises(FileFormatError, match="m.map"):
        load_movingai_map(_write(tmp_path / "m.map", text))


_SCEN_LINE = ["0", "maps/dao/arena.map", "49", "49", "1", "11", "1", "12", "1"]


def _scen_cases():
    """Each field of a problem line written as its declaration refuses it, as text."""
    out = []
    for i, (name, spec) in enumerate(SCEN_FIELDS):
        texts = [""]
        if isinstance(spec, Number):
            texts += ["x", "nan", "inf"] + (["1.5"] if spec.integer else [])
            texts += [str(spec.low - 1)] if spec.low is not None else []
            texts += [str(spec.high + 1)] if spec.high is not None else []
        out += [(i, name, t) for t in texts]
    return out


@pytest.mark.parametrize(("index", "name", "text"), _scen_cases(), ids=_id)
def test_a_scen_field_with_a_wrong_value_is_refused_with_file_and_line(tmp_path, index, name, text):
    line = list(_SCEN_LINE)
    line[index] = text
    path = _write(tmp_path / "x.scen", "version 1\n" + "\t".join(line) + "\n")
    with pytest.raises(InputError, match="x.scen:2"):
        check_scen(MOVINGAI / "arena.map", path)


def _write(path, text):
    path.write_text(text)
    return path


# ---------------------------------------------------------------------- a hardware run's job records
_OPTIONS = {"shots": 256, "twirling": False, "dd": None, "session": False}


def _submitted(tmp_path):
    jobs = JobCheckpoints(tmp_path)
    jobs.record_submission(
        "a" * 32,
        0,
        job_id="d4f1c2a9",
        device="ibm_fez",
        shots=[256],
        circuits=["b" * 64],
        options=_OPTIONS,
    )
    jobs.pin("ibm_fez", "c" * 16)
    path = tmp_path / f"job-{'a' * 32}-0.submitted.json"
    return jobs, path, json.loads(path.read_text())


def _submission_cases():
    from qiskit_astar.backends.checkpoint import SUBMISSION_SCHEMA

    document = {
        "job_id": "d4f1c2a9",
        "device": "ibm_fez",
        "submitted": "2026-12-24T00:00:00Z",
        "shots": [256],
        "circuits": ["b" * 64],
        "options": _OPTIONS,
    }
    return _cases(SUBMISSION_SCHEMA, document)


@pytest.mark.parametrize(("where", "value"), _submission_cases(), ids=_id)
def test_a_job_record_with_a_wrong_field_is_reported_never_used(tmp_path, where, value):
    jobs, path, document = _submitted(tmp_path)
    assert jobs.submission("a" * 32, 0) == document  # as written, read back
    path.write_text(json.dumps(mutated(document, where, value), allow_nan=True))
    with pytest.warns(RuntimeWarning, match="ignoring damaged job record"):
        assert jobs.submission("a" * 32, 0) is None


def _pinned_cases():
    from qiskit_astar.backends.checkpoint import PINNED_SCHEMA

    return _cases(PINNED_SCHEMA, {"device": "ibm_fez", "target": "c" * 16})


@pytest.mark.parametrize(("where", "value"), _pinned_cases(), ids=_id)
def test_a_run_json_with_a_wrong_field_is_refused_naming_the_file(tmp_path, where, value):
    jobs, _, _ = _submitted(tmp_path)
    assert jobs.pinned() == {"device": "ibm_fez", "target": "c" * 16}
    (tmp_path / "run.json").write_text(json.dumps(mutated(jobs.pinned(), where, value), allow_nan=True))
    with pytest.raises(FileFormatError, match="run.json"):
        jobs.pinned()
