"""Suite-wide options and fixtures (tests, doctests and the example notebooks)."""

from __future__ import annotations

import os
import tempfile

import pytest


collect_ignore_glob = ["tests/plugins/*", "tests/ibm_service/client.py"]
"""Not collected (for their doctests): the plugin distributions, which a test puts on the path
only while it runs (collected, their folder would stay on ``sys.path`` and every later reload
of the registry would find them), and the fake IBM service's command-line client script."""


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--runslow`` runs the tests marked slow."""
    parser.addoption("--runslow", action="store_true", default=False, help="run slow tests")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip slow tests unless ``--runslow``."""
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


def pytest_configure(config: pytest.Config) -> None:
    """Keep the suite's transpile and parameter caches out of the user's cache folder (each
    test gets a folder of its own below; the notebook kernels inherit this one).
    """
    config._qiskit_astar_cache = tempfile.TemporaryDirectory(prefix="qiskit-astar-tests-")
    config._qiskit_astar_old_cache = os.environ.get("QISKIT_ASTAR_CACHE_DIR")
    os.environ["QISKIT_ASTAR_CACHE_DIR"] = config._qiskit_astar_cache.name


@pytest.fixture(autouse=True)
def _own_cache_folder(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each test (and doctest) its own cache folder: no test reads what another one wrote."""
    monkeypatch.setenv("QISKIT_ASTAR_CACHE_DIR", str(tmp_path_factory.mktemp("cache")))


def pytest_unconfigure(config: pytest.Config) -> None:
    """Restore the cache variable and remove the temporary cache."""
    old = getattr(config, "_qiskit_astar_old_cache", None)
    if old is None:
        os.environ.pop("QISKIT_ASTAR_CACHE_DIR", None)
    else:
        os.environ["QISKIT_ASTAR_CACHE_DIR"] = old
    cache = getattr(config, "_qiskit_astar_cache", None)
    if cache is not None:
        cache.cleanup()
