"""The paper's six scenarios (section 4.1) and their seeded generator."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import Point, Polygon, box

from .environment import Environment
from .exceptions import InvalidValue
from .graph import GraphConfig, build_graph
from .params import Param, register_owner

__all__ = ["SCENARIOS", "SCENARIO_PARAMS", "Scenario", "generate_scenario"]


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One of the paper's experimental settings (section 4.1)."""

    name: str
    """Short name, ``"<size>-<density %>"``."""
    size: int
    """The domain is ``[0, size] x [0, size]``."""
    density: float
    """Target fraction of the domain covered by obstacles."""
    obstacles: int
    """Number of obstacles."""
    start: tuple[float, float]
    """Start point."""
    goal: tuple[float, float]
    """Goal point."""


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(name="20-17", size=20, density=0.17, obstacles=4, start=(2, 2), goal=(18, 18)),
        Scenario(name="20-30", size=20, density=0.30, obstacles=8, start=(2, 2), goal=(18, 18)),
        Scenario(name="20-35", size=20, density=0.35, obstacles=13, start=(2, 2), goal=(18, 18)),
        Scenario(name="30-17", size=30, density=0.17, obstacles=7, start=(2, 2), goal=(28, 28)),
        Scenario(name="30-30", size=30, density=0.30, obstacles=10, start=(2, 2), goal=(28, 28)),
        Scenario(name="30-35", size=30, density=0.35, obstacles=32, start=(2, 2), goal=(28, 28)),
    )
}
"""The paper's six scenarios by name."""

SCENARIO_PARAMS = register_owner(
    "generate_scenario()",
    (
        Param(
            name="name",
            kind="choice",
            choices=tuple(SCENARIOS),
            default="30-35",
            help="one of the paper's scenarios: grid size and obstacle density in percent",
        ),
        Param(name="seed", kind="int", low=0, high=2**32 - 1, default=0, help="the scene's seed"),
        Param(
            name="max_attempts",
            effect="run",
            kind="int",
            low=1,
            high=100_000,
            default=500,
            help="layouts tried before giving up",
        ),
    ),
)
"""The declared parameters of :func:`generate_scenario`."""

_DENSITY_TOLERANCE = 0.001  # the generator aims well inside the promised one point


def _star_polygon(rng: np.random.Generator, centre: np.ndarray, radius: float) -> Polygon:
    """A random simple polygon, star-shaped about ``centre`` (sorted angles, random radii)."""
    n = int(rng.integers(5, 10))
    angles = (np.arange(n) + rng.uniform(0, 0.8, n)) * (2 * np.pi / n)  # gaps < pi: simple
    radii = radius * rng.uniform(0.55, 1.0, n)
    xy = centre + np.column_stack((radii * np.cos(angles), radii * np.sin(angles)))
    return Polygon(xy)


def generate_scenario(name: str, *, seed: int = 0, max_attempts: int = 500) -> Environment:
    """Generate one of the paper's scenarios reproducibly from a seed.

    Random simple polygons, as many as the paper says, are placed uniformly and scaled
    together until the union covers the target density (within 0.1 percentage points); a
    layout is kept only if start and goal are free, at least half a unit from any obstacle,
    and joined in the default ``knn`` graph.

    Example:
        >>> env = generate_scenario("20-30", seed=1)
        >>> abs(env.density - 0.30) < 0.01, len(env.obstacles)
        (True, 8)

    Raises:
        InvalidValue: the name is not one of :data:`SCENARIOS`, or no layout was found.

    """
    spec_name, spec_seed, spec_attempts = SCENARIO_PARAMS
    name, seed, max_attempts = spec_name.check(name), spec_seed.check(seed), spec_attempts.check(max_attempts)
    sc = SCENARIOS[name]
    rng = np.random.default_rng([seed, sc.size, round(sc.density * 100), sc.obstacles])
    domain = box(0, 0, sc.size, sc.size)
    area = domain.area
    keep_clear = shapely.union_all([Point(sc.start).buffer(0.5), Point(sc.goal).buffer(0.5)])
    for _ in range(max_attempts):
        centres = rng.uniform(0, sc.size, size=(sc.obstacles, 2))
        base_r = math.sqrt(sc.density * area / sc.obstacles / math.pi)
        shapes = [_star_polygon(rng, c, 1.0) for c in centres]

        def covered(scale: float, shapes: list[Polygon] = shapes, centres: np.ndarray = centres) -> float:
            polys = [
                shapely.affinity.scale(p, scale, scale, origin=(c[0], c[1]))
                for p, c in zip(shapes, centres, strict=True)
            ]
            return shapely.union_all(polys).intersection(domain).area / area

        lo, hi = 0.0, 4.0 * base_r
        if covered(hi) < sc.density:
            continue
        for _ in range(60):
            mid = (lo + hi) / 2
            got = covered(mid)
            if abs(got - sc.density) <= _DENSITY_TOLERANCE:
                break
            lo, hi = (mid, hi) if got < sc.density else (lo, mid)
        else:
            continue
        obstacles = tuple(
            shapely.affinity.scale(p, mid, mid, origin=(c[0], c[1]))
            for p, c in zip(shapes, centres, strict=True)
        )
        if shapely.union_all(obstacles).intersects(keep_clear):
            continue
        env = Environment(
            bounds=(0, 0, sc.size, sc.size),
            obstacles=obstacles,
            start=sc.start,
            goal=sc.goal,
            name=f"{name}/seed{seed}",
        )
        graph = build_graph(env, GraphConfig())
        if graph.connected():
            return env
    raise InvalidValue(f"no layout for scenario {name!r} with seed {seed} in {max_attempts} attempts.")
