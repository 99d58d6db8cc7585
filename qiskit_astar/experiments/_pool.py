"""Worker processes for the studies (``reproduce --jobs``, ``scen --jobs``): they end with us."""

from __future__ import annotations

import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor

__all__ = ["stop_workers", "worker_pool"]


def _worker_init() -> None:
    """Workers die with the parent: on Linux the kernel signals them when it goes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C and shuts the pool down
    if sys.platform.startswith("linux"):
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
        if os.getppid() == 1:  # the parent died before prctl took effect
            os._exit(1)


def worker_pool(jobs: int) -> ProcessPoolExecutor:
    """A pool of ``jobs`` processes that ignore ^C (the parent handles it) and die with it."""
    return ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init)


def stop_workers(pool: ProcessPoolExecutor) -> None:
    """Stop the pool now, not after the tasks its workers hold (an interrupted study)."""
    workers = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        proc.terminate()
