from __future__ import annotations

import pytest

from qiskit_astar import SCENARIOS, build_graph, generate_scenario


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
    with pytest.raises(
        ValueError, match="generate_scenario\\(\\) name must be one of 20-17, .*, got '40-10'"
    ):
        generate_scenario("40-10")
