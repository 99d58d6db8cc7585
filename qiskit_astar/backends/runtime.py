"""qiskit-ibm-runtime's client-side ``Sampler``, with the options a runner asks of it."""

from __future__ import annotations

from typing import Any

__all__ = ["runtime_sampler", "twirled_shots"]


def runtime_sampler(mode: Any, *, twirling: bool, dd: str | None, seed: int | None) -> Any:
    """qiskit-ibm-runtime's client-side ``Sampler`` on ``mode`` (a device, an ``AerSimulator``,
    a Batch or a Session) with twirling, dynamical decoupling and, for a simulated device, the
    simulator's seed.
    """
    from qiskit_ibm_runtime.executor_sampler import Sampler  # the runtime: ~1 s to import

    sampler = Sampler(mode=mode)
    opts = sampler.options
    if twirling:
        opts.twirling.enable_gates = True
        opts.twirling.enable_measure = True
    if dd:
        opts.dynamical_decoupling.enable = True
        opts.dynamical_decoupling.sequence_type = dd
    if seed is not None:
        opts.simulator.seed_simulator = seed
    return sampler


def twirled_shots(shots: int) -> tuple[int, int]:
    """``(randomizations, shots per randomization)`` that the runtime's twirling takes for
    ``shots`` (its own rule, ``auto``: whole randomizations, so the shots it returns can be more
    than asked; each randomization is one circuit).
    """
    from qiskit_ibm_runtime.executor.calculate_twirling_shots import calculate_twirling_shots

    randomizations, each = calculate_twirling_shots(shots, "auto", "auto")
    return int(randomizations), int(each)
