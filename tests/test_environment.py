from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon, box

from qiskit_astar import Environment, EnvironmentError_, generate_scenario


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


def test_density_and_distances_against_shapely():
    obstacles = [box(4, 0, 6, 8), box(5, 5, 9, 6)]
    env = _env(obstacles=obstacles)
    assert env.density == pytest.approx(shapely.union_all(obstacles).area / 100)
    pts = np.array([[1.0, 1.0], [8.0, 9.0]])
    expected = [[shapely.Point(p).distance(o) for o in obstacles] for p in pts]
    np.testing.assert_allclose(env.obstacle_distances(pts), expected)
    assert not env.is_free((6.0, 4.0)) and env.is_free((6.0 + 1e-9, 4.0))  # closed obstacles


def test_fingerprint_ignores_the_label_only():
    a = _env(name="a")
    assert a.fingerprint() == _env(name="b").fingerprint()
    assert a.fingerprint() != _env(goal=(9, 2)).fingerprint()
    assert a.fingerprint() != _env(obstacles=[box(4, 0, 6, 7)]).fingerprint()


def test_replace_validates_again():
    with pytest.raises(EnvironmentError_, match=r"start \(5.0, 5.0\) is inside or on an obstacle"):
        _env().replace(start=(5, 5))


def test_rectangle_distances_equal_shapely_and_influence_is_eq_12(movingai):
    from qiskit_astar import load_movingai_map

    env = load_movingai_map(movingai / "arena.map")
    mixed = env.replace(obstacles=(*env.obstacles[:20], shapely.Point(30, 30).buffer(2)))
    pts = np.random.default_rng(1).uniform(-0.5, 48.5, size=(50, 2))
    obs = np.asarray(mixed.obstacles, dtype=object)
    expected = shapely.distance(shapely.points(pts)[:, None], obs[None, :])
    np.testing.assert_allclose(mixed.obstacle_distances(pts), expected, rtol=1e-12, atol=1e-12)
    with np.errstate(divide="ignore"):  # a point inside an obstacle has infinite influence
        np.testing.assert_allclose(mixed.influence(pts), np.sum(1 / expected**2, axis=1), rtol=1e-12)


def test_wrong_types_in_the_python_api_name_the_argument():
    with pytest.raises(
        TypeError, match="Environment.obstacles must be a sequence of shapely Polygons, got int"
    ):
        _env(obstacles=5)
    with pytest.raises(TypeError, match="generate_scenario\\(\\) name must be one of 20-17, .*got int"):
        generate_scenario(2017)
    with pytest.raises(TypeError, match="generate_scenario\\(\\) seed must be an integer in .*got str"):
        generate_scenario("20-17", seed="0")


@pytest.mark.parametrize("squares", [3, 120])  # the buffer branch and the STR-tree branch
def test_near_xy_holds_every_point_within_the_distance(squares):
    import shapely
    from shapely.geometry import box as _box

    rng = np.random.default_rng(squares)
    corners = rng.uniform(0, 50, (squares, 2)).round()
    env = Environment(
        bounds=(0, 0, 52, 52),
        obstacles=[_box(x, y, x + 1, y + 1) for x, y in corners],
        start=(0, 0),
        goal=(52, 52),
    )
    pts = rng.uniform(0, 52, (4000, 2))
    truth = shapely.dwithin(shapely.points(pts), env.union, 1.5)
    near = env.near_xy(pts, 1.5)
    assert near[truth].all()  # no point within the distance is missed
    assert (near & ~truth).sum() <= 0.02 * truth.sum() + 5  # and few beyond it
    assert (env.blocked_xy(pts) == shapely.intersects(shapely.points(pts), env.union)).all()


def test_fingerprint_text_and_replace_with_new_endpoints(movingai):
    """The fingerprint hashes json.dumps of the whole geometry (the cache keys' text, unchanged);
    replace() with new endpoints shares the geometry's caches and still checks the endpoints."""
    import hashlib
    import json

    from shapely.geometry import mapping

    from qiskit_astar import load_movingai_map

    env = load_movingai_map(movingai / "arena.map")
    union = env.union  # computed before: shared by the environments replace() makes
    moved = env.replace(start=(3.0, 3.0), goal=(45.0, 40.0))
    for e in (env, moved, generate_scenario("30-35", seed=2)):
        data = {
            "bounds": e.bounds,
            "obstacles": [mapping(ob) for ob in e.obstacles],
            "start": e.start,
            "goal": e.goal,
            "origin": e.origin,
        }
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        assert e.fingerprint() == hashlib.sha256(text.encode()).hexdigest()
    assert moved.union is union and moved.density == env.density
    with pytest.raises(EnvironmentError_, match="start .* is inside or on an obstacle"):
        env.replace(start=(0.0, 0.0))


def test_an_obstacle_with_a_subnormal_coordinate_is_refused_naming_it():
    """GEOS's prepared union says (0, 0) touches this box, its plain union that it does not: an
    environment that took it would accept a start that its graphs then drop."""
    sliver = shapely.Polygon([(1, 0), (1, 0.5), (5e-324, 0.5), (5e-324, 0)])
    with pytest.raises(EnvironmentError_, match=r"obstacle 1 has a subnormal coordinate \(4.94066e-324\)"):
        Environment(
            bounds=(0, 0, 6, 6), obstacles=[shapely.box(0, 1, 1, 2), sliver], start=(0, 0), goal=(0, 3)
        )
    Environment(
        bounds=(0, 0, 6, 6),
        obstacles=[shapely.box(0, 1, 1, 2), shapely.box(0.5, 0, 1, 0.5)],
        start=(0, 0),
        goal=(0, 3),
    )


_SUBNORMAL_IN = {  # each coordinate-holding field of Environment, given one subnormal coordinate
    "bounds": {"bounds": (5e-324, 0.0, 5.0, 5.0), "start": (1.0, 1.0)},
    "obstacles": {"obstacles": [shapely.box(1.0, 1e-310, 2.0, 2.0)]},
    "start": {"start": (1e-320, 0.0)},
    "goal": {"goal": (5.0, -1e-315)},
    "origin": {"origin": (2e-310, 0.0)},
}


def test_every_coordinate_field_of_an_environment_has_a_subnormal_case():
    import dataclasses

    coordinates = {f.name for f in dataclasses.fields(Environment) if f.name != "name"}
    assert coordinates == set(_SUBNORMAL_IN)


@pytest.mark.parametrize("field", sorted(_SUBNORMAL_IN))
def test_a_subnormal_coordinate_is_refused_wherever_it_is_given(field):
    """The declared reals' rule (not subnormal) holds for every coordinate an environment takes:
    GEOS's prepared and plain predicates disagree beside one."""
    given = {"bounds": (0.0, 0.0, 5.0, 5.0), "obstacles": (), "start": (0.0, 0.0), "goal": (5.0, 5.0)}
    with pytest.raises(EnvironmentError_, match="subnormal coordinate"):
        Environment(**{**given, **_SUBNORMAL_IN[field]})
    Environment(**given)  # the same without it is taken
