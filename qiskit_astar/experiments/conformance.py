"""The Moving AI conformance check: our optimal lengths against the published ones.

:func:`check_scen` builds the map's graph once and searches it between each problem's cells,
in this process or in ``jobs`` worker processes (each builds the graph once). With ``out`` it
writes each problem's row to a JSON-lines file as the problem completes: the first line says
what produced the rows (map and ``.scen`` contents, graph, planner, backend, schedule, package
version), and ``resume`` reuses the rows of a file whose first line matches this run, so an
interrupted run of a whole benchmark continues where it stopped.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import backends
from .._io import LineAppender, atomic_write_text, read_bytes, read_text
from .._schema import POINT, AnyJSON, Number, Record, parse_json
from .._version import __version__
from ..backends.config import BackendConfig
from ..exceptions import (
    EnvironmentError_,
    FileAccessError,
    FileFormatError,
    GraphError,
    InvalidValue,
    NoPathError,
)
from ..graph import Graph, GraphConfig, GraphKind, build_graph
from ..io.movingai import ScenarioProblem, load_movingai_map, load_movingai_scen
from ..params import Context, Param, Scope, fields_dict, given_arguments, refuse_inapplicable, register_owner
from ..planner import PLAN_PARAMS, admissible_planner, get_planner, plan
from ..result import References
from ._pool import stop_workers, worker_pool
from .progress import StudyProgress, within_study
from .run_folder import store_params

_PLAN = {p.name: p for p in PLAN_PARAMS}

__all__ = ["ScenReport", "ScenRow", "check_scen"]

CHUNK = 16
"""Problems per task handed to a worker process (one round trip each)."""


@dataclass(frozen=True, kw_only=True)
class ScenRow:
    """One problem's result (a line of the ``out`` file)."""

    line: int
    """The problem's line in the ``.scen`` file."""
    bucket: int
    """Its difficulty bucket."""
    start: tuple[float, float]
    """Start cell."""
    goal: tuple[float, float]
    """Goal cell."""
    published: float
    """The published optimal length."""
    length: float | None
    """Our path's length; None when our graph has no path (a mismatch)."""
    expansions: int
    """A* expansions."""
    heuristic_evaluations: int
    """Nodes evaluated (a quantum planner's rows)."""
    jobs: int
    """Primitive jobs."""
    seconds: float
    """Wall time of the plan."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Any, problem: ScenarioProblem, where: str = "row:") -> ScenRow:
        """A stored row, checked against :data:`ROW_SCHEMA` and against the problem of its line.

        Raises:
            FileFormatError: a field is missing, unknown, of the wrong type or out of range, or
                the row disagrees with ``problem``.

        """
        row = cls(
            **{**(d := ROW_SCHEMA.check(data, where)), "start": tuple(d["start"]), "goal": tuple(d["goal"])}
        )
        if (row.line, row.bucket, row.start, row.goal, row.published) != (
            problem.line,
            problem.bucket,
            problem.start,
            problem.goal,
            problem.optimal_length,
        ):
            raise FileFormatError(f"{where} its problem differs from line {problem.line} of the .scen file.")
        if row.length is not None and row.length < row.published * (1 - 1e-9) - 1e-3:
            raise FileFormatError(
                f"{where} length {row.length} is below the published optimum {row.published}."
            )
        if row.length is None and (row.expansions, row.heuristic_evaluations, row.jobs) != (0, 0, 0):
            raise FileFormatError(f"{where} has no path but counts work: a row of another kind.")
        return row


_COUNT = Number(low=0, high=2**63 - 1, integer=True)

ROW_SCHEMA = Record(
    {
        "line": Number(low=1, high=2**63 - 1, integer=True),
        "bucket": _COUNT,
        "start": POINT,
        "goal": POINT,
        "published": Number(low=0, high=1e300),
        "length": Number(low=0, high=1e300, optional=True),
        "expansions": _COUNT,
        "heuristic_evaluations": _COUNT,
        "jobs": _COUNT,
        "seconds": Number(low=0, high=1e9),
    }
)
"""One problem's row of a ``scen --out FILE.jsonl`` file (:class:`ScenRow`)."""

HEADER_SCHEMA = Record({"produced_by": AnyJSON()})
"""The first line of a ``scen --out`` file: what produced its rows."""


@dataclass(frozen=True, kw_only=True)
class ScenReport:
    """Our optimal lengths against the published ones of a Moving AI ``.scen`` file."""

    map: str
    """Map file name."""
    graph: str
    """Graph kind used."""
    planner: str
    """The planner (octile or euclidean A* by default: admissible, so it must match)."""
    problems: int
    """Problems checked."""
    matched: int
    """Problems whose length is within ``tolerance`` of the published optimum."""
    worst_difference: float
    """Largest absolute difference between our length and the published one."""
    mean_ratio: float | None
    """Mean of length / published optimum (1 for an admissible planner; None: none solved)."""
    worst_ratio: float | None
    """Largest length / published optimum: an inadmissible planner's worst case."""
    tolerance: float
    """Agreement tolerance."""
    expansions: int
    """A* expansions over all problems."""
    heuristic_evaluations: int
    """Nodes evaluated over all problems (the rows of a quantum planner)."""
    jobs: int
    """Primitive jobs over all problems."""
    seconds: float
    """Wall time of this call, graph build included."""
    unsolved: tuple[int, ...] = ()
    """Lines of the problems our graph finds no path for (published as solvable: mismatches)."""
    reused: int = 0
    """Problems whose rows were read back from ``out`` (``resume``) rather than planned."""
    produced_by: dict[str, Any] = field(default_factory=dict)
    """What produced the rows: the map's and the ``.scen`` file's hashes, graph, planner, its
    config, backend, schedule and package version (the ``out`` file's header)."""

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (the ``scen --json`` object)."""
        return asdict(self)


@dataclass(frozen=True)
class _Task:
    """What a worker needs to plan problems on its own copy of the graph."""

    map_path: str
    kind: str
    planner: str
    backend: str | BackendConfig | None
    schedule: str | None
    cache_dir: str | None
    batch_rows: int | None = None


_WORKER_GRAPH: dict[tuple[str, str], Graph] = {}


def _base_graph(map_path: str, kind: str) -> Graph:
    """The map's graph with everything its problems share computed once (one per process)."""
    key = (map_path, kind)
    if key not in _WORKER_GRAPH:
        base = build_graph(load_movingai_map(map_path), GraphConfig(kind=GraphKind(kind)))
        base.csr, base.reachable, base.connected(), base.columns
        base.env.density  # noqa: B018 - the obstacles' union and density, shared by every problem's copy
        _WORKER_GRAPH.clear()
        _WORKER_GRAPH[key] = base
    return _WORKER_GRAPH[key]


def _solve(task: _Task, problems: list[ScenarioProblem], scen_path: str) -> list[ScenRow]:
    """Plan ``problems`` on the map's graph; a row each (length None: no path on our graph), as
    a study's plans (the study reports its progress).
    """
    with within_study():
        return _solved(task, problems, scen_path)


def _solved(task: _Task, problems: list[ScenarioProblem], scen_path: str) -> list[ScenRow]:
    base = _base_graph(task.map_path, task.kind)
    rows = []
    for prob in problems:
        try:
            g = base.with_endpoints(prob.start, prob.goal)
        except (GraphError, EnvironmentError_) as exc:
            raise InvalidValue(f"{scen_path}:{prob.line}: {exc}") from None
        published = References(optimal_length=prob.optimal_length, exact_length=None, seconds=0.0)
        t = time.perf_counter()
        numbers: tuple[float | None, int, int, int]
        try:
            r = plan(
                g.env,
                planner=task.planner,
                graph=g,
                refs=published,
                backend=task.backend,
                schedule=task.schedule,
                cache_dir=task.cache_dir,
                batch_rows=task.batch_rows,
            )
            numbers = (r.length, r.expansions, r.heuristic_evaluations, r.jobs)
        except NoPathError:
            numbers = (None, 0, 0, 0)
        rows.append(
            ScenRow(
                line=prob.line,
                bucket=prob.bucket,
                start=prob.start,
                goal=prob.goal,
                published=prob.optimal_length,
                length=numbers[0],
                expansions=numbers[1],
                heuristic_evaluations=numbers[2],
                jobs=numbers[3],
                seconds=time.perf_counter() - t,
            )
        )
    return rows


_QUANTUM = Scope(planner="quantum")

SCEN_PARAMS = register_owner(
    "check_scen()",
    (
        Param(
            name="graph",
            kind="choice",
            choices=("grid8", "knn"),
            default="grid8",
            help="the graph the problems are solved on",
        ),
        Param(
            name="limit",
            kind="int",
            low=1,
            high=10_000_000,
            optional=True,
            help="check N problems spread over the file",
        ),
        Param(
            name="tolerance",
            kind="real",
            low=0,
            high=1e6,
            default=1e-3,
            help="largest difference from the published length that counts as a match",
        ),
        Param(
            name="planner",
            kind="text",
            optional=True,
            help="plan each problem with this planner (default: octile A*, admissible)",
        ),
        Param(
            name="backend",
            kind="object",
            optional=True,
            applies=_QUANTUM,
            help="where a quantum planner's circuits run (default exact)",
        ),
        _PLAN["schedule"],
        _PLAN["batch_rows"],
        Param(
            name="cache_dir",
            effect="output",
            kind="path",
            optional=True,
            applies=_QUANTUM,
            help="cache folder",
        ),
        Param(name="jobs", effect="run", kind="int", low=1, high=256, default=1, help="parallel processes"),
        Param(
            name="out",
            effect="output",
            kind="path",
            optional=True,
            help="append each problem's row to this file",
        ),
        *store_params("rows"),
        Param(name="progress", effect="run", kind="flag", default=False, help="a progress bar on stderr"),
    ),
)
"""The declared parameters of :func:`check_scen` (besides its two files)."""


def check_scen(  # long: argument checks, the resume store and the pool in one place; to share with reproduce
    map_path: str | Path,
    scen_path: str | Path,
    *,
    graph: str = "grid8",
    limit: int | None = None,
    tolerance: float = 1e-3,
    planner: str | None = None,
    backend: str | BackendConfig | None = None,
    schedule: str | None = None,
    batch_rows: int | None = None,
    cache_dir: str | None = None,
    jobs: int = 1,
    out: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool = False,
    report: Callable[[str], None] | None = None,
) -> ScenReport:
    """Solve the problems of a ``.scen`` file with A* and compare with the published optima.

    The graph is built once; each problem searches it between its own cells. ``limit`` takes
    that many problems evenly spread over the file (all buckets), not the first ones. With
    ``planner`` (e.g. ``qaoa``, on ``backend``) each problem is planned with it: an
    inadmissible heuristic need not match, so read ``mean_ratio`` and ``worst_ratio``.
    ``cache_dir`` holds the QAOA parameters (and a named backend's transpiled templates).

    ``jobs > 1`` plans in that many worker processes (forked ones share this process's graph;
    others build it once each). With
    ``out`` (a file), each problem's row is appended and flushed as it completes; the file's
    first line records what produced the rows. A file that holds an earlier run is refused
    unless ``resume`` (its rows are reused where they belong to this run: same map, ``.scen``
    file, graph, planner, backend, schedule and package version; a row that does not parse or
    disagrees with its problem is planned again, and ``report`` receives one line saying how
    many) or ``overwrite`` (it is replaced). ``progress`` shows a progress bar on stderr.

    A problem whose start or goal is no vertex of the graph is refused as ``FILE:LINE``; one our
    graph finds no path for is reported in ``unsolved`` (a mismatch), and the run goes on.
    """
    t0 = time.perf_counter()
    arguments = {
        "graph": graph,
        "limit": limit,
        "tolerance": tolerance,
        "planner": planner,
        "backend": backend,
        "schedule": schedule,
        "batch_rows": batch_rows,
        "cache_dir": cache_dir,
        "jobs": jobs,
        "out": out,
        "resume": resume,
        "overwrite": overwrite,
        "progress": progress,
    }
    given = given_arguments(SCEN_PARAMS, arguments)
    kind = GraphKind.parse(given.get("graph", "grid8"), "graph")
    name = given.get("planner") or admissible_planner(kind)
    spec = get_planner(name, "check_scen() planner")
    mode = str(given.get("schedule") or spec.default_schedule)
    whose = "given" if schedule is not None else f"{spec.name}'s default"
    context = Context(
        planners={spec.name: spec.properties},
        schedules=frozenset({mode}),
        schedule_text=f"{mode} ({whose})",
        given=frozenset(given),
    )
    refuse_inapplicable(SCEN_PARAMS, context)
    jobs = given.get("jobs", 1)
    tolerance = given.get("tolerance", 1e-3)
    backend = (backend if backend is not None else "exact") if spec.quantum else None
    # built first: a bad map fails with its own message before any problem, and forked workers
    # inherit the graph instead of building their own
    bounds = _base_graph(str(map_path), kind.value).env.bounds
    size = (round(bounds[2] + 0.5), round(bounds[3] + 0.5))  # cells are unit squares at integer points
    problems = every = load_movingai_scen(scen_path, map_path=map_path, size=size)
    if not problems:
        raise InvalidValue(f"{scen_path} holds no problems.")
    if limit is not None:
        if limit < len(problems):
            pick = np.unique(np.linspace(0, len(problems) - 1, limit).round().astype(int))
            problems = [problems[i] for i in pick]
    task = _Task(str(map_path), kind.value, name, backend, schedule, cache_dir, batch_rows)
    produced_by = {
        "map_sha256": _sha256(map_path),
        "scen_sha256": _sha256(scen_path),
        "graph": kind.value,
        "planner": name,
        "config": fields_dict(spec.make_config("default")) if spec.quantum else None,
        "backend": _backend_record(backend) if backend is not None else None,
        "schedule": None if schedule is None else str(schedule),
        "batch_rows": batch_rows,
        "version": __version__,
    }
    rows: dict[int, ScenRow] = {}
    sink = _RowFile(Path(out), produced_by, every, resume, overwrite, report) if out is not None else None
    if sink is not None:  # rows of the file's other problems (another limit) are kept, not used
        rows.update(sink.stored)
    reused = sum(p.line in rows for p in problems)
    todo = [p for p in problems if p.line not in rows]
    try:
        with StudyProgress(len(todo), "problem", bar=progress, report=report) as bar:
            for batch in _run(task, todo, str(scen_path), jobs):
                for row in batch:
                    rows[row.line] = row
                    if sink is not None:
                        sink.append(row)
                bar.update(len(batch))
    finally:
        if sink is not None:
            sink.close()
    summary = _summary(map_path, kind, name, problems, rows, tolerance, reused, time.perf_counter() - t0)
    return dataclasses.replace(summary, produced_by=produced_by)


def _run(task: _Task, todo: list[ScenarioProblem], scen_path: str, jobs: int) -> Iterator[list[ScenRow]]:
    """Rows as they complete: here in order, or from ``jobs`` processes in chunks of :data:`CHUNK`."""
    if jobs == 1 or len(todo) <= CHUNK:
        for prob in todo:
            yield _solve(task, [prob], scen_path)
        return
    pool = worker_pool(jobs)
    try:
        chunks = [todo[i : i + CHUNK] for i in range(0, len(todo), CHUNK)]
        futures = [pool.submit(_solve, task, chunk, scen_path) for chunk in chunks]
        for fut in as_completed(futures):
            yield fut.result()
    except BaseException:
        stop_workers(pool)  # the rows written so far stay
        raise
    pool.shutdown(wait=True)


def _summary(
    map_path: str | Path,
    kind: GraphKind,
    name: str,
    problems: Iterable[ScenarioProblem],
    rows: dict[int, ScenRow],
    tolerance: float,
    reused: int,
    seconds: float,
) -> ScenReport:
    mine = [rows[p.line] for p in problems]
    solved = [r for r in mine if r.length is not None]
    diffs = [abs(r.length - r.published) for r in solved]  # type: ignore[operator]
    ratios = [r.length / r.published if r.published > 0 else 1.0 for r in solved]  # type: ignore[operator]
    return ScenReport(
        map=Path(map_path).name,
        graph=kind.value,
        planner=name,
        problems=len(mine),
        matched=sum(d <= tolerance for d in diffs),
        worst_difference=max(diffs, default=0.0),
        mean_ratio=float(np.mean(ratios)) if ratios else None,
        worst_ratio=float(np.max(ratios)) if ratios else None,
        tolerance=tolerance,
        expansions=sum(r.expansions for r in mine),
        heuristic_evaluations=sum(r.heuristic_evaluations for r in mine),
        jobs=sum(r.jobs for r in mine),
        seconds=seconds,
        unsolved=tuple(r.line for r in mine if r.length is None),
        reused=reused,
    )


def _backend_record(backend: str | BackendConfig) -> dict[str, Any]:
    return backends.backend_record(
        backend if isinstance(backend, BackendConfig) else BackendConfig(name=backend)
    )


def _sha256(path: str | Path) -> str:
    return hashlib.sha256(read_bytes(path)).hexdigest()


class _RowFile:
    """The ``out`` file: a header line (what produced the rows), then one JSON row per problem,
    each appended and flushed as it completes (:class:`~qiskit_astar._io.LineAppender`). An
    interrupted write leaves at most a partial last line, which a resumed run ignores (and
    plans that problem again). A file that is not ours (no header of ours on its first line)
    is never replaced.
    """

    def __init__(
        self,
        path: Path,
        produced_by: dict[str, Any],
        problems: list[ScenarioProblem],
        resume: bool,
        overwrite: bool,
        report: Callable[[str], None] | None,
    ) -> None:
        self.path = path
        self.stored: dict[int, ScenRow] = {}
        if path.is_dir():
            raise FileAccessError(f"{path} is a folder; out= names the file of the rows (FILE.jsonl).")
        if path.exists() and not path.is_file():
            raise FileAccessError(
                f"{path} is not a regular file; out= names the file of the rows (FILE.jsonl)."
            )
        if path.exists():
            lines = read_text(path).split("\n")
            header = self._header(lines[0])
            if not (resume or overwrite):
                raise InvalidValue(
                    f"{path} holds an earlier run's rows; pass resume=True to continue it, overwrite=True "
                    "to replace it, or choose another file."
                )
            if resume:
                self.stored = self._rows(lines, header, produced_by, problems, report)
        text = json.dumps({"produced_by": produced_by}, sort_keys=True) + "\n"
        text += "".join(json.dumps(r.to_dict()) + "\n" for r in self.stored.values())
        atomic_write_text(path, text)  # the valid rows only, then appended to
        self._out = LineAppender(path)

    def _header(self, line: str) -> dict[str, Any]:
        try:
            return dict(parse_json(line, HEADER_SCHEMA, f"{self.path}:1")["produced_by"])
        except FileFormatError:
            raise InvalidValue(
                f"{self.path} is not a scen rows file of ours (its first line is no header), so it is "
                "never replaced: choose another file."
            ) from None

    def _rows(
        self,
        lines: list[str],
        header: dict[str, Any],
        produced_by: dict[str, Any],
        problems: list[ScenarioProblem],
        report: Callable[[str], None] | None,
    ) -> dict[int, ScenRow]:
        if header != json.loads(json.dumps(produced_by)):
            keys = set(header) | set(produced_by)
            differ = sorted(k for k in keys if header.get(k) != produced_by.get(k))
            raise InvalidValue(
                f"{self.path} holds rows of another run (its {', '.join(differ)} differ from this run's); "
                "pass overwrite=True to replace them, or choose another file."
            )
        by_line = {p.line: p for p in problems}
        stored: dict[int, ScenRow] = {}
        bad = 0
        for n, text in enumerate(lines[1:], start=2):
            if not text.strip():
                continue
            where = f"{self.path}:{n}:"
            try:
                data = parse_json(text, AnyJSON(), where[:-1])
                line = data.get("line")
                if not isinstance(line, int) or isinstance(line, bool) or line not in by_line:
                    raise FileFormatError(f"{where} no problem of the .scen file has its line")
                if line in stored:
                    raise FileFormatError(f"{where} a second row for line {line}")
                stored[line] = ScenRow.from_dict(data, by_line[line], where)
            except FileFormatError:
                bad += 1
        if bad and report is not None:
            report(
                f"resume: planning again {bad} stored row(s) that do not parse or disagree with their problem"
            )
        return stored

    def append(self, row: ScenRow) -> None:
        """Append ``row``: flushed at once, synced at most once a second."""
        self._out.append(json.dumps(row.to_dict()))

    def close(self) -> None:
        self._out.close()
