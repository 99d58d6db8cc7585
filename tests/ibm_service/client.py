"""One ``qiskit-astar`` command in a process of its own, a client of the fake IBM service whose
server is kept at STORE (``server.Server.store``):

    python client.py STORE KILL_AFTER ARG...

KILL_AFTER > 0: the process is killed (``os._exit``) at its first status poll after the
service received that many jobs, as SIGKILL kills it: nothing runs on, nothing is cleaned up.
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import qiskit_ibm_runtime

from ibm_service.server import Server, service
from qiskit_astar.cli import main


def run(store: str, kill_after: int, argv: list[str]) -> int:
    logging.getLogger("qiskit_ibm_runtime").setLevel(logging.ERROR)
    server = Server.load(store)
    if kill_after > 0:
        server.interrupt = (kill_after, None)
    qiskit_ibm_runtime.QiskitRuntimeService = lambda **_: service(server)  # type: ignore[misc]
    os.environ["QISKIT_IBM_TOKEN"] = "not-a-real-token"
    return main(argv)


if __name__ == "__main__":
    sys.exit(run(sys.argv[1], int(sys.argv[2]), sys.argv[3:]))
