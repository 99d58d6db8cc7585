"""The transpile cache: on disk across processes, in memory within one, corrupt entries."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings

import pytest
from _circuits import random_template

from qiskit_astar.backends import TranspileCache, get_backend

_REUSE = """
import json, sys
sys.path.insert(0, {tests!r})
from _circuits import random_template
from qiskit_astar.backends import get_backend
b = get_backend("fake:FakeManilaV2", cache_dir={cache!r})
b.transpiled(random_template(4, 6))
print(json.dumps(b.usage.to_dict()))
"""


def test_second_process_reuses_disk_cache(tmp_path):
    code = _REUSE.format(tests=os.path.dirname(os.path.dirname(__file__)), cache=str(tmp_path))
    runs = [
        json.loads(
            subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        )
        for _ in range(2)
    ]
    assert runs[0]["transpiles"] == 1 and runs[0]["cache_hits"] == 0
    assert runs[1]["transpiles"] == 0 and runs[1]["cache_hits"] == 1


@pytest.mark.usefixtures("new_process")
def test_truncated_cache_entry_is_rebuilt(tmp_path):
    qc = random_template(4, 6)
    get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path)).transpiled(qc)
    (entry,) = (tmp_path / "transpiled").glob("*.qpy")
    other = tmp_path / "transpiled" / "unrelated.qpy"
    other.write_bytes(b"keep me")
    entry.write_bytes(entry.read_bytes()[: entry.stat().st_size // 2])  # cut mid-write
    TranspileCache.forget()  # as in a new process: the disk cache is read again
    fresh = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    with pytest.warns(RuntimeWarning, match="ignoring corrupt transpile cache entry"):
        isa = fresh.transpiled(qc)
    assert fresh.usage.transpiles == 1 and isa.num_qubits == 5
    assert other.read_bytes() == b"keep me"
    TranspileCache.forget()
    again = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again.transpiled(qc)
    assert again.usage.cache_hits == 1


@pytest.mark.usefixtures("new_process")
def test_a_template_is_transpiled_once_per_process_and_target(tmp_path):
    qc = random_template(4, 6)
    first = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path))
    isa = first.transpiled(qc)
    second = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path / "empty"))  # nothing on disk
    assert second.transpiled(qc) is isa and second.usage.cache_hits == 1 and second.usage.transpiles == 0
    equal = random_template(4, 6)  # an equal circuit built again: the memory is keyed on content
    third = get_backend("fake:FakeManilaV2", cache_dir=str(tmp_path / "empty2"))
    assert third.transpiled(equal) is isa and third.usage.cache_hits == 1
    other = random_template(4, 6, seed=1)  # another circuit: transpiled
    assert third.transpiled(other) is not isa and third.usage.transpiles == 1


def test_cache_key_ignores_parameter_identity():
    cache = TranspileCache(False)
    assert cache.key(random_template(3, 5), {"t": 1}) == cache.key(random_template(3, 5), {"t": 1})
    assert cache.key(random_template(3, 5), {"t": 1}) != cache.key(random_template(3, 5), {"t": 2})
