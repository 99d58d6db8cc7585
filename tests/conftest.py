from __future__ import annotations

from pathlib import Path

import pytest

MOVINGAI = Path(__file__).resolve().parents[1].parent / "shared" / "conformance" / "movingai"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", default=False, help="run slow tests")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def movingai() -> Path:
    if not (MOVINGAI / "arena.map").exists():
        pytest.skip(f"Moving AI files not found in {MOVINGAI}")
    return MOVINGAI


@pytest.fixture(autouse=True, scope="session")
def _private_cache_dir(tmp_path_factory: pytest.TempPathFactory):
    """Keep the suite's transpile and parameter caches out of the user's cache folder."""
    import os

    old = os.environ.get("QISKIT_ASTAR_CACHE_DIR")
    os.environ["QISKIT_ASTAR_CACHE_DIR"] = str(tmp_path_factory.mktemp("cache"))
    yield
    if old is None:
        os.environ.pop("QISKIT_ASTAR_CACHE_DIR", None)
    else:
        os.environ["QISKIT_ASTAR_CACHE_DIR"] = old
