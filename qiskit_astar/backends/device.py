"""Any ``qiskit.providers.BackendV2`` as a runner: ISA circuits for its ``Target``, sampled.

A device runner is the common parts around one sampler: a
:class:`~qiskit_astar.backends.compile.TargetCompiler` (the preset pass manager for the
device's Target, the best of several seeds by estimated success, once per template and
Target content), the runner's mitigation and accounting, and the sampler that fits the device:

- a qiskit-ibm-runtime fake device: :class:`~qiskit_astar.backends.compact.CompactSampler`,
  the noisy simulation on the circuit's own qubits (the distribution of the runtime's local
  testing mode; with twirling or dynamical decoupling, the runtime's own ``Sampler`` on them);
- an IBM device: qiskit-ibm-runtime's client-side ``Sampler``, in the mode the caller gives (a
  Batch or Session on hardware);
- any other provider's backend (Aer, ``GenericBackendV2``, IonQ, IQM, AQT, Braket ...):
  Qiskit's ``BackendSamplerV2``.

I/Z expectation values come from the same bitstrings. The device is the caller's: it runs with
the options the caller set on it (our seed only where the caller set no ``seed_simulator``),
and those options are part of the runner's description.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from qiskit.primitives import BackendSamplerV2

from ..exceptions import InvalidValue
from .base import Runner
from .compact import CompactSampler
from .compile import TargetCompiler
from .mitigation import Mitigation
from .names import kind_of
from .primitives import SamplerExecutor, ServiceJobs
from .runtime import runtime_sampler

__all__ = ["device_executor", "device_runner"]


def device_executor(
    compiler: TargetCompiler,
    *,
    name: str,
    kind: str,
    shots: int,
    twirling: bool = False,
    dd: str | None = None,
    noise_scale: float = 1.0,
    mode: Callable[[], Any] | None = None,
    close: Callable[[], None] | None = None,
    described: dict[str, Any] | None = None,
    jobs: ServiceJobs | None = None,
) -> SamplerExecutor:
    """The sampler that fits the compiler's device, of ``kind`` (``fake``, ``ibm`` or
    ``backend``), made per job with the job's seed where the device is simulated and the caller
    set no seed of its own. ``mode`` gives what the runtime's sampler runs in (an IBM Batch or
    Session; None: the device); ``close`` is what closing the runner releases; ``described``
    joins the executor's description; ``jobs`` records an IBM runner's jobs by id.
    """
    extra = dict(described or {})
    applied = {k: v for k, v in {"twirling": twirling, "dd": dd}.items() if v}
    if kind == "fake":
        fast = CompactSampler(
            compiler.device, default_shots=shots, noise_scale=noise_scale, twirling=twirling, dd=dd
        )
        return SamplerExecutor(
            name=name,
            make=lambda job_seed: fast if job_seed is None else fast.reseeded(job_seed),
            description={
                "sampler": "CompactSampler",
                "noise_scale": noise_scale,
                "mitigation": applied,
                **extra,
            },
            twirled=twirling,
        )
    if kind == "ibm":

        def sampler(job_seed: int | None) -> Any:
            simulated = kind_of(compiler.device) == "fake"  # a fake on the IBM path, as in the tests
            where = compiler.device if mode is None else mode()
            return runtime_sampler(where, twirling=twirling, dd=dd, seed=job_seed if simulated else None)

        return SamplerExecutor(
            name=name,
            make=sampler,
            description={"sampler": "qiskit-ibm-runtime Sampler", "mitigation": applied, **extra},
            close=close,
            jobs=jobs,
            twirled=twirling,
        )
    if twirling or dd:
        raise InvalidValue(
            f"twirling and dd are qiskit-ibm-runtime options; {compiler.device.name} "
            f"({type(compiler.device).__name__}) runs through BackendSamplerV2, which has neither."
        )
    device = compiler.device
    own_seed = dict(device.options.items()).get("seed_simulator") is not None

    def backend_sampler(job_seed: int | None) -> BackendSamplerV2:
        seed = None if own_seed else job_seed  # the caller's seed_simulator stays
        return BackendSamplerV2(backend=device, options={"default_shots": shots, "seed_simulator": seed})

    return SamplerExecutor(
        name=name,
        make=backend_sampler,
        description={"sampler": "BackendSamplerV2", "seeded_by": "device" if own_seed else "runner", **extra},
    )


def device_runner(
    device: Any,
    *,
    name: str,
    kind: str,
    shots: int,
    seed: int | None = 0,
    optimization_level: int = 2,
    twirling: bool = False,
    dd: str | None = None,
    noise_scale: float = 1.0,
    mitigation: str | Mitigation | None = None,
    **common: Any,
) -> Runner:
    """The runner of ``device`` of the given ``kind``; IBM devices:
    :func:`~qiskit_astar.backends.ibm.ibm_runner`.

    Args:
        device: a ``BackendV2`` (the caller's: it runs with its own options).
        name: how the runner is named.
        kind: ``fake`` (a qiskit-ibm-runtime fake device) or ``backend`` (any other).
        shots: shots per row.
        seed: transpiler seed, and the seed each job's simulation seed is spawned from (where
            the device is simulated and its caller set none).
        optimization_level: the transpiler's, 0-3.
        twirling: gate and measurement twirling (qiskit-ibm-runtime devices only).
        dd: a dynamical decoupling sequence (qiskit-ibm-runtime devices only).
        noise_scale: a fake device's error rates times this (its compacted simulation).
        mitigation: readout, zne, both or None (:mod:`.mitigation`).
        **common: as :class:`~qiskit_astar.backends.base.Runner`.

    """
    compiler = TargetCompiler(device, optimization_level=optimization_level, seed=seed)
    executor = device_executor(
        compiler, name=name, kind=kind, shots=shots, twirling=twirling, dd=dd, noise_scale=noise_scale
    )
    return Runner(
        executor, compiler, shots=shots, seed=seed, mitigation=Mitigation.parse(mitigation), **common
    )
