"""The QAOA model of QAOA-A* (paper 3.5): settings, graph -> parameter rows, and the
model's own numpy formulation (a 256-amplitude statevector per node, vectorised over nodes),
the reference of the ``exact`` backend.

For a node ``c``, basis state ``i`` (Qiskit bit order) of ``H_P`` (eq 15-16) stands for the
``i``-th neighbour of ``c`` and carries its cost, scaled to [0, 1] over the neighbours; states
that are no neighbour cost 1. The template is :func:`qiskit_astar.circuits.qaoa.qaoa_template`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, cached_property
from typing import TYPE_CHECKING

import numpy as np

from .. import circuits
from .._choices import Choice
from ..circuits.shape import NUM_QUBITS, Synthesis, index_qubits, phase_terms, uses_flag
from ..exceptions import InvalidValue
from ..graph import Graph, check_influence_defined
from ..params import Param, check_fields, fields_dict, setting

if TYPE_CHECKING:
    from qiskit import QuantumCircuit
    from qiskit.circuit import Parameter
    from qiskit.quantum_info import SparsePauliOp

__all__ = ["MAX_LAYERS", "OptimizeOn", "QAOAConfig", "QAOAModel"]


@cache
def _template(p: int, slots: int, synthesis: Synthesis) -> QuantumCircuit:
    """The template, memoised: one circuit object per settings in a process (Qiskit is
    imported here, at the first template, not with the settings).
    """
    return circuits.qaoa_template(p, slots, synthesis)


class OptimizeOn(Choice):
    """Where the QAOA parameters are optimised."""

    EXACT = "exact"
    """COBYLA on the model's numpy energy (microseconds each): no set-up job on any backend."""
    BACKEND = "backend"
    """Algorithm 1's way: one job per COBYLA step through the plan's backend, with its shots."""


MAX_LAYERS = 16
"""Largest ``p``: 16 layers are already a 4,000-gate template per node."""


@dataclass(frozen=True, kw_only=True)
class QAOAConfig:
    """Settings of the QAOA heuristic."""

    p: int = setting(1, low=1, high=MAX_LAYERS, help="QAOA layers")
    """Number of QAOA layers (eq 14); in [1, 16]."""
    alpha: float = setting(0.1, low=0, high=10, help="weight of the quantum term")
    """Weight of the quantum term in eq 25; in [0, 10]. h <= (1 + 8 alpha) d(n, g)."""
    weights: tuple[float, float, float] = setting(
        (1.0, 1.0, 1.0),
        kind="seq",
        length=3,
        item=Param(name="w", kind="real", low=0, high=1e6),
        cli=False,
        help="(w1, w2, w3) of eq 16: goal distance, obstacle influence, step length",
    )
    """``(w1, w2, w3)`` of eq 16: goal distance, obstacle influence, step length; >= 0, not all 0."""
    optimize_on: OptimizeOn = setting(
        OptimizeOn.EXACT, help="where (gamma, beta) are optimised: exact or backend"
    )
    """Where ``(gamma, beta)`` are optimised: ``exact`` (default) or ``backend``."""
    synthesis: Synthesis = setting(Synthesis.FLAG, help="exp(-i gamma H_P) as flag or gray")
    """How ``exp(-i gamma H_P)`` is built: ``flag`` (default: fewer gates, 7 - m ancillas; a whole
    30-35 plan on Aer takes about as long, gray / flag 0.96-1.12x in benchmarks/bench_synthesis.py;
    on a device, 162 two-qubit gates on FakeFez against 608) or ``gray`` (8 qubits); the
    same unitary on the model qubits, so the same heuristic values."""
    cost_layer: bool = setting(True, cli=False, help="False: gamma = 0 (the qaoa-gamma0 control)")
    """False: gamma = 0, no problem unitary at all, beta still optimised: the ``qaoa-gamma0``
    control of ``reproduce --controls``, which says what the cost layer adds."""

    def __post_init__(self) -> None:
        check_fields(self)
        if sum(self.weights) == 0:
            raise InvalidValue(f"QAOAConfig.weights must not all be 0, got {self.weights!r}.")

    @property
    def bound(self) -> float:
        """The factor ``1 + alpha * n`` that bounds both h / d(n, g) and the path's ratio to optimum."""
        return 1 + self.alpha * NUM_QUBITS

    def to_dict(self) -> dict[str, object]:
        """Every setting, for reports and cache keys."""
        return fields_dict(self)


class QAOAModel:
    """The QAOA model of one graph: node data, template, rows, and the numpy formulation.

    Raises:
        ValueError: a node has more neighbours than the 8-qubit register can index (256).

    """

    def __init__(self, graph: Graph, config: QAOAConfig) -> None:
        check_influence_defined(graph, "QAOA-A*")
        self.graph = graph
        self.config = config
        degrees = np.diff(graph.adjacency.indptr)
        self.slots = max(int(degrees.max(initial=1)), 1)
        if self.slots > 1 << NUM_QUBITS:
            worst = int(np.argmax(degrees))
            raise InvalidValue(
                f"node {worst} has {self.slots} neighbours, more than the {1 << NUM_QUBITS} basis "
                f"states of the {NUM_QUBITS}-qubit register can index; use a smaller k."
            )

    @property
    def template(self) -> QuantumCircuit:
        """The one parametric circuit for this graph: built once per process for each
        ``(p, slots, synthesis)`` and shared by every model (and plan) with those settings, so
        backends reuse its transpiled form; treat it as read-only (``copy()`` to change it).
        """
        return _template(self.config.p, self.slots, self.config.synthesis)

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """The template parameters of :meth:`rows`' columns: Qiskit's order of them."""
        return tuple(self.template.parameters)

    @cached_property
    def observables(self) -> list[SparsePauliOp]:
        """The eight ``Z_j`` of the model qubits (identity on the flag synthesis' ancillas)."""
        return circuits.z_observables(self.template.num_qubits)

    @property
    def _flag(self) -> bool:
        return uses_flag(self.config.synthesis, self.slots)

    @property
    def _terms(self) -> int:
        return phase_terms(self.config.synthesis, self.slots)

    def circuit_diagnostics(self) -> dict[str, float]:
        """What the template's numbers leave out: nothing (the QAOA circuit is exact)."""
        return {}

    # ---------------------------------------------------------------- per-node data
    def encoding_angles(self, nodes: np.ndarray) -> np.ndarray:
        """``(N, 8)`` rotation angles of eq 19-21, from values normalised to [0, 1]."""
        g = self.graph
        _, _, xmax, ymax = g.env.local().bounds  # the domain from (0, 0): exact far from the origin
        xmin = ymin = 0.0
        pts = g.local[nodes]
        goal = g.local[g.goal]
        xt = pts[:, 0] / xmax
        yt = pts[:, 1] / ymax
        v = goal - pts
        theta = np.mod(np.arctan2(v[:, 1], v[:, 0]) / (2 * np.pi), 1.0)
        dist = np.hypot(v[:, 0], v[:, 1]) / math.hypot(xmax - xmin, ymax - ymin)
        return np.pi * np.column_stack((xt, xt, yt, yt, theta, theta, dist, dist))

    def costs(self, nodes: np.ndarray) -> np.ndarray:
        """``(N, slots)`` neighbour costs of eq 16, min-max scaled to [0, 1] per node; 1 for empty slots."""
        g = self.graph
        w1, w2, w3 = self.config.weights
        nodes = np.asarray(nodes, dtype=np.intp)
        out = np.ones((len(nodes), self.slots))
        indptr, indices = g.adjacency.indptr, g.adjacency.indices
        counts = indptr[nodes + 1] - indptr[nodes]
        if not counts.sum():
            return out
        # every node's neighbours in one flat array: owner row, slot, neighbour
        owner = np.repeat(np.arange(len(nodes)), counts)
        first = np.cumsum(counts) - counts
        slot = np.arange(len(owner)) - first[owner]
        nb = indices[indptr[nodes][owner] + slot]
        d = g.local[nb] - g.local[nodes[owner]]
        cost = w1 * g.distances_to_goal(nb) + w2 * g.influence_of(nb) + w3 * np.hypot(d[:, 0], d[:, 1])
        has = counts > 0
        lo = np.full(len(nodes), np.inf)
        hi = np.full(len(nodes), -np.inf)
        lo[has] = np.minimum.reduceat(cost, first[has])
        hi[has] = np.maximum.reduceat(cost, first[has])
        span = (hi - lo)[owner]
        with np.errstate(invalid="ignore", divide="ignore"):
            out[owner, slot] = np.where(span > 0, (cost - lo[owner]) / span, 0.0)
        return out

    def cost_diagonals(self, nodes: np.ndarray) -> np.ndarray:
        """``(N, 256)`` diagonals of H_P: scaled neighbour costs, 1 on the other states."""
        diag = np.ones((len(nodes), 1 << NUM_QUBITS))
        diag[:, : self.slots] = self.costs(np.asarray(nodes, dtype=np.intp))
        return diag

    def rows(
        self,
        nodes: Sequence[int] | np.ndarray,
        gamma: Sequence[float] | np.ndarray,
        beta: Sequence[float] | np.ndarray,
    ) -> np.ndarray:
        """Parameter rows ``(N, P)`` in the order of ``template.parameters``.

        Gray: the phase of ``Z_S`` in layer l is ``2 gamma_l h_S`` with ``h = W diag / 256``
        the Walsh-Hadamard transform of the cost diagonal (``h_0``, a global phase, is
        dropped). Flag: with ``d'_A`` the Walsh coefficients of ``D' = 1 - c`` on the m index
        qubits, ``Z_A`` gets ``-gamma_l d'_A`` and ``Z_A Z_flag`` gets ``+gamma_l d'_A``.
        """
        nodes = np.asarray(nodes, dtype=np.intp)
        gamma = np.asarray(gamma, dtype=float).reshape(self.config.p)
        beta = np.asarray(beta, dtype=float).reshape(self.config.p)
        if self._flag:
            m = index_qubits(self.slots)
            dprime = 1 - self.cost_diagonals(nodes)[:, : 1 << m]
            coeff = dprime @ _walsh(m) / (1 << m)  # d'_A, A over the index qubits
            per_layer = np.concatenate((-coeff[:, 1:], coeff), axis=1)  # masks A (A != 0), then A | flag
            phases = np.concatenate([gl * per_layer for gl in gamma], axis=1)
        else:
            h = self.cost_diagonals(nodes) @ _walsh() / (1 << NUM_QUBITS)
            phases = np.concatenate([2 * gl * h[:, 1:] for gl in gamma], axis=1)
        columns = {
            "enc": self.encoding_angles(nodes),
            "phase": phases,
            "beta": np.broadcast_to(beta, (len(nodes), self.config.p)),
        }
        return np.column_stack([columns[p.vector.name][:, p.index] for p in self.template.parameters])

    # ---------------------------------------------------------------- numpy formulation
    def _split(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        names = {(p.vector.name, p.index): k for k, p in enumerate(self.template.parameters)}
        sizes = {"enc": NUM_QUBITS, "phase": self.config.p * self._terms, "beta": self.config.p}
        return {key: rows[:, [names[(key, i)] for i in range(n)]] for key, n in sizes.items()}

    def statevectors(self, rows: np.ndarray) -> np.ndarray:
        """``(N, 256)`` final states of the template's rows, computed directly in numpy."""
        parts = self._split(np.asarray(rows, dtype=float))
        enc, phase, beta = parts["enc"], parts["phase"], parts["beta"]
        n = len(rows)
        half = enc / 2
        c, s = np.cos(half), np.sin(half)
        single = np.empty((n, NUM_QUBITS, 2), dtype=complex)
        for q in range(NUM_QUBITS):
            if q in (0, 2, 4, 6):  # RY|0> = (cos, sin)
                single[:, q] = np.column_stack((c[:, q], s[:, q]))
            elif q in (1, 3):  # RX|0> = (cos, -i sin)
                single[:, q] = np.column_stack((c[:, q], -1j * s[:, q]))
            else:  # RZ|0> = exp(-i a/2) |0>
                single[:, q] = np.column_stack((np.exp(-1j * half[:, q]), np.zeros(n)))
        psi = single[:, NUM_QUBITS - 1]
        for q in range(NUM_QUBITS - 2, -1, -1):  # qubit 0 is the least significant index bit
            psi = (psi[:, :, None] * single[:, q, None, :]).reshape(n, -1)
        walsh, states = self._phase_basis()
        terms = self._terms
        for layer in range(self.config.p):
            angles = phase[:, layer * terms : (layer + 1) * terms]
            psi = psi * np.exp(-0.5j * (angles @ walsh.T)[:, states])  # prod_S exp(-i angle_S / 2 Z_S)
            cb, sb = np.cos(beta[:, layer]), np.sin(beta[:, layer])
            t = psi.reshape((n,) + (2,) * NUM_QUBITS)
            shape = (n,) + (1,) * (NUM_QUBITS - 1)
            cbs, sbs = cb.reshape(shape), sb.reshape(shape)
            for axis in range(1, NUM_QUBITS + 1):  # RX(2 beta) on every qubit
                a0, a1 = np.take(t, 0, axis=axis), np.take(t, 1, axis=axis)
                t = np.stack((cbs * a0 - 1j * sbs * a1, cbs * a1 - 1j * sbs * a0), axis=axis)
            psi = t.reshape(n, -1)
        return psi

    def _phase_basis(self) -> tuple[np.ndarray, np.ndarray]:
        """The Z-string eigenvalues the phases multiply, and for each of the 256 model states
        the basis state of the register they act on (gray: itself; flag: its m index bits and
        the flag, set when q_m..q7 are all 0).
        """
        x = np.arange(1 << NUM_QUBITS)
        if not self._flag:
            return _walsh()[:, 1:], x
        m = index_qubits(self.slots)
        flag = (x >> m) == 0
        return _walsh(m + 1)[:, 1:], (x & ((1 << m) - 1)) | (flag.astype(int) << m)

    def reference_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, 256)`` basis-state probabilities of the template's rows (the exact backend)."""
        return np.abs(self.statevectors(rows)) ** 2

    def exact_z(self, rows: np.ndarray) -> np.ndarray:
        """``(N, 8)`` values ``<Z_j>``, computed in numpy."""
        probs = self.reference_probabilities(rows)
        signs = 1 - 2 * ((np.arange(1 << NUM_QUBITS)[:, None] >> np.arange(NUM_QUBITS)) & 1)
        return probs @ signs

    def energy(self, probs: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """``<H_P>`` per node from basis-state probabilities (eq 22); the flag synthesis'
        ancillas (the high bits) are ``|0>``, so the first 256 states hold all the weight.
        """
        probs = np.asarray(probs)[:, : 1 << NUM_QUBITS]
        return np.sum(probs * self.cost_diagonals(np.asarray(nodes, dtype=np.intp)), axis=1)


def _walsh(bits: int = NUM_QUBITS) -> np.ndarray:
    """``W[i, S] = (-1)^popcount(i & S)``: the eigenvalue of ``Z_S`` on basis state i."""
    idx = np.arange(1 << bits)
    return 1 - 2 * (np.bitwise_count(idx[:, None] & idx[None, :]) & 1).astype(float)
