"""How a template becomes the circuit an executor runs: a runner's compiler.

- :class:`AerCompiler`: Aer's statevector basis (what Aer and the Statevector primitives
  run: high-level gates such as ``PauliEvolutionGate`` synthesised), no layout.
- :class:`TargetCompiler`: ISA circuits for a device's ``Target`` with the preset pass
  manager at an optimisation level; where the Target has error rates, the best of several
  seeds by estimated success.
- :class:`NoCompiler`: a model's numpy reference runs no circuit.

A compiler transpiles; the one :class:`~qiskit_astar.backends.cache.TranspileCache` keeps what
it made, keyed on the compiler's :meth:`key` (what the circuit depends on besides the
template: the Target's content, the level, the seed).
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import Any

from qiskit import QuantumCircuit
from qiskit.providers import BackendV2
from qiskit.transpiler import PassManager, generate_preset_pass_manager

from ..exceptions import BackendError, first_line
from .provenance import backend_options, provenance, target_fingerprint
from .resources import estimated_success

__all__ = ["AER_OPTIONS", "SUCCESS_SEEDS", "AerCompiler", "NoCompiler", "TargetCompiler", "aer_pass_manager"]

SUCCESS_SEEDS = 16
"""Transpiler seeds tried where the Target has error rates: the ISA circuit with the highest
estimated success is kept (seed, seed + 1, ...). On FakeFez, QAOA-A*'s hardware circuit of
20-17 and 30-35 at level 2: 166 two-qubit gates and success 0.534 as the best of 4 seeds, 160
and 0.547 as the best of 16 (``qiskit-astar circuits --backend fake:FakeFez --json``); once per
template and Target (cached)."""

AER_OPTIONS = {"runtime_parameter_bind_enable": True, "fusion_enable": False}
"""Small parametric circuits: bind at run time and skip gate fusion (20x faster)."""


@functools.cache
def aer_pass_manager(device: str = "CPU") -> PassManager:
    """Level 1 for Aer's statevector Target (no connectivity, so no layout or routing), made
    once per process from Qiskit's own stages: the passes of
    ``generate_preset_pass_manager(optimization_level=1, backend=sim, seed_transpiler=0)``
    (``tests/backends/test_compile.py`` holds their circuits equal), without its plugin
    discovery, which imports every installed transpiler plugin (qiskit-ibm-runtime's among
    them: about 2 s of a first plan on a fresh machine) to pick stages that are built in.
    """
    from qiskit.passmanager.flow_controllers import ConditionalController, DoWhileController
    from qiskit.transpiler import PassManagerConfig, StagedPassManager
    from qiskit.transpiler.passes import (
        ContractIdleWiresInControlFlow,
        Depth,
        FixedPoint,
        GatesInBasis,
        InverseCancellation,
        Optimize1qGatesDecomposition,
        Size,
    )
    from qiskit.transpiler.preset_passmanagers import builtin_plugins, common
    from qiskit_aer import AerSimulator  # Aer only where its basis is asked for

    target = AerSimulator(method="statevector", device=device, **AER_OPTIONS).target
    basis = list(target.operation_names)
    config = PassManagerConfig(basis_gates=basis, target=target, seed_transpiler=0, approximation_degree=1.0)
    translation = builtin_plugins.DefaultTranslationPassManager().pass_manager(config, optimization_level=1)
    fixed_point = [Size(recurse=True), Depth(recurse=True), FixedPoint("size"), FixedPoint("depth")]
    optimization = PassManager(fixed_point)
    optimization.append(
        DoWhileController(
            [
                Optimize1qGatesDecomposition(basis=basis, target=target),
                InverseCancellation(),
                ContractIdleWiresInControlFlow(),
                GatesInBasis(basis, target=target),
                ConditionalController(
                    translation.to_flow_controller(), condition=lambda ps: not ps["all_gates_in_basis"]
                ),
                *fixed_point,
            ],
            do_while=lambda ps: not (ps["depth_fixed_point"] and ps["size_fixed_point"]),
        )
    )
    methods = ("layout", "routing", "translation", "optimization", "scheduling")
    return StagedPassManager(
        pre_init=common.generate_control_flow_options_check(
            **{f"{stage}_method": "default" for stage in methods}, basis_gates=basis, target=target
        ),
        init=builtin_plugins.DefaultInitPassManager().pass_manager(config, optimization_level=1),
        translation=translation,
        optimization=optimization,
        scheduling=builtin_plugins.DefaultSchedulingPassManager().pass_manager(config, optimization_level=1),
    )


class NoCompiler:
    """A model's numpy reference: no circuit is run, none is transpiled."""

    target = None

    def key(self) -> dict[str, Any]:
        raise BackendError("the exact backend runs no circuits, so it transpiles none.")

    def transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        raise BackendError("the exact backend runs no circuits, so it transpiles none.")

    def check_width(self, template: QuantumCircuit) -> None:
        """Any width: the reference is the model's."""

    def describe(self) -> dict[str, Any]:
        return {}


class AerCompiler:
    """Aer's statevector basis, no layout (what a simulator without a Target runs)."""

    target = None

    def __init__(self, device: str = "CPU") -> None:
        self.aer_device = device

    def key(self) -> dict[str, Any]:
        from qiskit_aer import __version__ as aer  # Aer only where its basis is asked for

        return {"backend": "aer_simulator", "aer": aer, "level": 1}

    def transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        return aer_pass_manager(self.aer_device).run(circuit)

    def check_width(self, template: QuantumCircuit) -> None:
        """Any width that fits in memory (the probabilities' own check says more)."""

    def describe(self) -> dict[str, Any]:
        return {}


class TargetCompiler:
    """ISA circuits for ``device``'s Target at ``optimization_level``: where the Target has
    error rates, the one of :data:`SUCCESS_SEEDS` seeds (``seed`` and on) with the highest
    estimated success; its metadata says which.

    ``device`` is a ``BackendV2``, or a function that returns one when it is first needed (an
    IBM device is looked up on the service only then: constructing a runner opens no
    connection). ``calibration`` pins the Target's fingerprint that keys and descriptions say
    (a resumed hardware run's, recorded at its first submission): circuits and results made
    then are reused after the device was recalibrated, and one warning says the calibration
    moved.
    """

    def __init__(
        self,
        device: BackendV2 | Callable[[], BackendV2],
        *,
        optimization_level: int = 2,
        seed: int | None = 0,
        seeds: int = SUCCESS_SEEDS,
        calibration: str | None = None,
    ) -> None:
        self._device = device
        self.optimization_level = optimization_level
        self.seed = seed
        self.seeds = seeds
        self.calibration = calibration
        self._fingerprint: tuple[int, str] | None = None

    @property
    def device(self) -> BackendV2:
        """The device (looked up now if it was given as a function)."""
        if not isinstance(self._device, BackendV2):
            self._device = self._device()
        return self._device

    @property
    def target(self) -> Any:
        """The device's Target."""
        return self.device.target

    def fingerprint(self) -> str:
        """The fingerprint of the device's Target (computed once per Target object), or the
        pinned ``calibration``.
        """
        target = self.target
        if self._fingerprint is None or self._fingerprint[0] != id(target):
            self._fingerprint = (id(target), target_fingerprint(target))
            if self.calibration is not None and self.calibration != self._fingerprint[1]:
                warnings.warn(
                    f"{self.device.name}'s calibration moved since this run folder's first job "
                    f"(Target {self.calibration} then, {self._fingerprint[1]} now); reusing the "
                    "circuits and results recorded then",
                    RuntimeWarning,
                    stacklevel=2,
                )
        return self.calibration or self._fingerprint[1]

    def key(self) -> dict[str, Any]:
        return {
            "backend": self.device.name,
            "class": provenance(self.device)["class"],
            "target": self.fingerprint(),
            "level": self.optimization_level,
            "seed": self.seed,
            "seeds_tried": self.seeds,
        }

    def check_width(self, template: QuantumCircuit) -> None:
        if template.num_qubits > self.device.num_qubits:
            raise BackendError(
                f"the circuit has {template.num_qubits} qubits but {self.device.name} has "
                f"{self.device.num_qubits}."
            )

    def transpile(self, circuit: QuantumCircuit) -> QuantumCircuit:
        first = self.seed or 0
        best: tuple[float, int, QuantumCircuit] | None = None
        for seed in range(first, first + self.seeds):
            try:
                pm = generate_preset_pass_manager(
                    optimization_level=self.optimization_level, backend=self.device, seed_transpiler=seed
                )
                isa = pm.run(circuit)
            except Exception as exc:  # a Target the circuit cannot be mapped to (a disconnected map)
                raise BackendError(
                    f"cannot transpile {circuit.name!r} for {self.device.name}: {type(exc).__name__}: "
                    f"{first_line(exc)}"
                ) from exc
            success = estimated_success(isa, self.target)
            if success is None:  # no error rates: nothing to choose by
                return isa
            if best is None or success > best[0]:
                best = (success, seed, isa)
        assert best is not None
        isa = best[2]
        isa.metadata = {**(isa.metadata or {}), "transpile_seed": best[1], "seeds_tried": self.seeds}
        return isa

    def describe(self) -> dict[str, Any]:
        options, known = backend_options(self.device)
        return {
            "device_options": options,
            "describable": known,
            "device": self.device.name,
            "num_qubits": self.device.num_qubits,
            "optimization_level": self.optimization_level,
            "provider": provenance(self.device),
            "target": self.fingerprint(),
        }
