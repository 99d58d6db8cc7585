"""The CQRW model of CQRW-A* (paper 3.6): settings, local subgraphs, walk
Hamiltonians, parameter rows, and two numpy references.

For a node ``n`` the walk runs on its local subgraph: the ``m = 2**q`` nodes nearest to ``n``
by hop count (ties by Euclidean distance), local node ``j`` on basis state ``|j>`` and ``n``
itself on ``|0>``. The weighted adjacency (eq 29) is symmetric, so ``H = -gamma L`` is
Hermitian::

    A_ij = 1/|vi - vj| * (1 + beta |d(vi,g) - d(vj,g)| / |vi - vj|)
                       / (1 + lambda (I(vi) + I(vj)) / 2)          for edges (vi, vj) of G

with I the obstacle influence of eq 12, and L = D - A.

:meth:`CQRWModel.reference_probabilities` is the ideal walk by exact diagonalisation (the
paper says "sparse matrix exponentiation"; the tests check it against scipy's
``expm_multiply``): the ``exact`` backend's values.
:meth:`CQRWModel.product_formula_probabilities` is what the template
(:func:`qiskit_astar.circuits.cqrw.cqrw_template`) computes. Circuit error and Trotter error are
thus told apart.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, cached_property
from typing import TYPE_CHECKING

import numpy as np

from .. import circuits
from ..circuits.shape import Formula, Rotations, product_formula_schedule
from ..graph import Graph, check_influence_defined
from ..params import check_fields, fields_dict, setting

if TYPE_CHECKING:
    from qiskit import QuantumCircuit
    from qiskit.circuit import Parameter
    from qiskit.quantum_info import Pauli

__all__ = ["MAX_QUBITS", "MAX_STEPS", "CQRWConfig", "CQRWModel"]


@cache
def _template(qubits: int, steps: int, formula: Formula, rotations: Rotations) -> QuantumCircuit:
    """The template, memoised: one circuit object per settings in a process (Qiskit is
    imported here, at the first template, not with the settings).
    """
    return circuits.cqrw_template(qubits, steps, formula, rotations)


MAX_QUBITS = 6
"""Largest q: 64 local nodes, 2,080 Pauli terms (q = 8 would hold 17 GB of Pauli matrices)."""

MAX_STEPS = 64
"""Largest number of product-formula steps (64 steps of the q = 4 walk: 17,000 rotations)."""


@dataclass(frozen=True, kw_only=True)
class CQRWConfig:
    """Settings of the CQRW heuristic. The defaults keep the Trotter error (total
    variation distance between the circuit's and the ideal walk's distribution) below 0.01 on
    the paper's six scenarios (tests/test_cqrw.py measures it).
    """

    qubits: int = setting(4, low=1, high=MAX_QUBITS, help="2**Q local nodes")
    """q: the local subgraph has 2**q nodes; in [1, 6]."""
    gamma: float = setting(
        0.25, low=0, low_open=True, high=1e6, cli=False, help="coupling constant of H = -gamma L"
    )
    """Coupling constant of H = -gamma L (eq 30); > 0."""
    time: float = setting(1.0, low=0, low_open=True, high=1e6, help="walk time T")
    """Total evolution time T; > 0."""
    steps: int = setting(3, low=1, high=MAX_STEPS, help="Trotter steps N")
    """Product-formula steps N (eq 31); in [1, 64]."""
    formula: Formula = setting(Formula.SUZUKI2, help="product formula: lie or suzuki2")
    """Product formula."""
    beta: float = setting(1.0, low=0, high=1e6, cli=False, help="goal-bias weight of the adjacency")
    """Goal-bias weight in the adjacency; >= 0."""
    lam: float = setting(1.0, low=0, high=1e6, cli=False, help="obstacle-penalty weight of the adjacency")
    """Obstacle-penalty weight lambda in the adjacency; >= 0."""
    alpha: float = setting(0.2, low=0, high=1, help="weight of the quantum term")
    """Weight of ``1/p_goal`` in ``h = alpha/p_goal + (1 - alpha) d(n, g)``; in [0, 1]."""
    rotations: Rotations = setting(Rotations.PPR, help="Pauli rotations as ppr or ladder")
    """How each Pauli rotation is written: ``ppr`` (default: 1,774 instead of 3,258 two-qubit
    gates on FakeFez for the default walk) or ``ladder`` (smaller for the hardware preset: 7
    instead of 8); the same unitary either way."""

    def __post_init__(self) -> None:
        check_fields(self)

    def to_dict(self) -> dict[str, object]:
        """Every setting, for reports and cache keys."""
        return fields_dict(self)


class CQRWModel:
    """The CQRW model of one graph: local subgraphs, Hamiltonians, rows and numpy references."""

    def __init__(self, graph: Graph, config: CQRWConfig) -> None:
        check_influence_defined(graph, "CQRW-A*")
        self.graph = graph
        self.config = config
        self.size = 1 << config.qubits
        self._dgoal = graph.distances_to_goal()
        self._local: dict[int, np.ndarray] = {}

    @property
    def template(self) -> QuantumCircuit:
        """The one parametric circuit for these settings: built once per process and shared by
        every model (and plan) with them, so backends reuse its transpiled form; treat it as
        read-only (``copy()`` to change it).
        """
        return _template(self.config.qubits, self.config.steps, self.config.formula, self.config.rotations)

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """The template parameters of :meth:`rows`' columns: Qiskit's order of them."""
        return tuple(self.template.parameters)

    @cached_property
    def paulis(self) -> list[Pauli]:
        """The Pauli terms, in the order of ``theta``."""
        return circuits.even_y_paulis(self.config.qubits)

    @cached_property
    def _pauli_matrices(self) -> np.ndarray:
        return np.array([p.to_matrix().real for p in self.paulis])  # even Y count: real

    # ---------------------------------------------------------------- local subgraph
    def local_nodes(self, node: int) -> np.ndarray:
        """The ``2**q`` nodes nearest to ``node`` by hops (ties by distance); ``node`` first.

        Fewer when the component is smaller; the remaining basis states are isolated.
        """
        if node not in self._local:
            self._local[node] = self._nearest_by_hops(node)
        return self._local[node]

    def _nearest_by_hops(self, node: int) -> np.ndarray:
        a = self.graph.adjacency
        hops = {node: 0}
        queue = deque([node])
        limit = None  # the hop level past which no candidate can be among the m nearest
        while queue:
            u = queue.popleft()
            if limit is not None and hops[u] >= limit:
                break
            for v in a.indices[a.indptr[u] : a.indptr[u + 1]].tolist():
                if v not in hops:
                    hops[v] = hops[u] + 1
                    queue.append(v)
            if limit is None and len(hops) >= self.size:
                limit = hops[u] + 1
        cand = np.fromiter(hops, dtype=np.intp)
        h = np.array([hops[c] for c in cand])
        d = np.hypot(*(self.graph.local[cand] - self.graph.local[node]).T)
        order = np.lexsort((d, h))
        return cand[order][: self.size]

    def hamiltonians(self, nodes: Sequence[int] | np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
        """``(N, m, m)`` matrices ``H = -gamma L`` (eq 29-30) and each node's local nodes."""
        cfg, g, m = self.config, self.graph, self.size
        locals_ = [self.local_nodes(int(n)) for n in nodes]
        local = np.zeros((len(locals_), m), dtype=np.intp)
        valid = np.zeros((len(locals_), m), dtype=bool)
        for r, loc in enumerate(locals_):
            local[r, : len(loc)], valid[r, : len(loc)] = loc, True
        # every (i, j) pair of every subgraph at once: the edge length |vi - vj|, 0 off the graph
        rows = np.broadcast_to(local[:, :, None], (len(local), m, m)).ravel()
        cols = np.broadcast_to(local[:, None, :], (len(local), m, m)).ravel()
        dist = np.asarray(g.adjacency[rows, cols]).reshape(len(local), m, m)
        edge = (dist > 0) & valid[:, :, None] & valid[:, None, :]
        dgoal = self._dgoal[local]
        near = g.influence_of(local.ravel()).reshape(local.shape)
        safe = np.where(edge, dist, 1.0)
        bias = 1 + cfg.beta * np.abs(dgoal[:, :, None] - dgoal[:, None, :]) / safe
        penalty = 1 / (1 + cfg.lam * (near[:, :, None] + near[:, None, :]) / 2)
        adj = np.where(edge, bias * penalty / safe, 0.0)
        degree = adj.sum(axis=2)
        out = -cfg.gamma * (np.einsum("ni,ij->nij", degree, np.eye(m)) - adj)  # H = -gamma (D - A)
        return out, locals_

    def rows(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Parameter rows ``(N, P)``: ``theta[k] = c_k T / N`` with ``c_k = Tr(P_k H) / m``."""
        hams, _ = self.hamiltonians(nodes)
        coeffs = np.einsum("kij,nji->nk", self._pauli_matrices, hams) / self.size
        # the template's parameters are theta[0..K-1], which qiskit orders by index: the rows'
        # columns are the Pauli terms in order, and the exact path never builds the circuit
        return coeffs * (self.config.time / self.config.steps)

    # ---------------------------------------------------------------- numpy references
    def reference_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, m)`` probabilities of the ideal walk ``exp(-i H T)|0>``, H rebuilt from the rows
        (the exact backend's values).

        H is real symmetric, so ``exp(-i H T) = V exp(-i Lambda T) V^T`` from numpy's batched
        ``eigh``: equal to scipy's ``expm`` within 5e-15 on 30-35, and steadier than it when
        another process holds a core. The tests check it against ``expm_multiply``.
        """
        coeffs = rows * (self.config.steps / self.config.time)
        hams = np.einsum("nk,kij->nij", coeffs, self._pauli_matrices)
        w, v = np.linalg.eigh(hams)
        phases = np.exp(-1j * self.config.time * w)
        amp = np.einsum("nij,nj,nj->ni", v, phases, v[:, 0, :])  # V e^{-i w T} V^T |0>
        return np.abs(amp) ** 2

    def circuit_diagnostics(self) -> dict[str, float]:
        """What the template's numbers leave out: the Trotter error (max TVD over all nodes)."""
        rows = self.rows(np.arange(self.graph.num_nodes))
        return {"trotter_error": float(self.trotter_errors(rows).max())}

    def trotter_errors(self, rows: np.ndarray) -> np.ndarray:
        """Per row, the total variation distance between the product formula's distribution
        (what the circuit computes) and the ideal walk's.
        """
        ideal = self.reference_probabilities(rows)
        return 0.5 * np.abs(self.product_formula_probabilities(rows) - ideal).sum(axis=1)

    def product_formula_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, m)`` probabilities of the template's product formula, computed in numpy."""
        theta = np.asarray(rows, dtype=float)
        idx = np.arange(self.size)
        perms, phases = [], []
        for p in self.paulis:  # P|i> = phase(i) |i ^ xmask>, so (P psi)[j] = phase(j ^ x) psi[j ^ x]
            xmask = int(np.dot(p.x, 1 << np.arange(p.num_qubits)))
            zmask = int(np.dot(p.z, 1 << np.arange(p.num_qubits)))
            ny = int(np.sum(p.x & p.z))
            sign = (-1.0) ** (np.bitwise_count(idx & zmask) & 1).astype(float)
            perms.append(idx ^ xmask)
            phases.append((sign * 1j**ny)[idx ^ xmask][:, None])  # P = i^{n_Y} X^x Z^z
        schedule = product_formula_schedule(len(self.paulis), self.config.formula)
        ks = np.array([k for k, _ in schedule])
        angles = np.array([frac for _, frac in schedule])[:, None] * theta[:, ks].T  # (S, N)
        cos, isin = np.cos(angles), 1j * np.sin(angles)
        psi = np.zeros((self.size, len(theta)), dtype=complex)  # amplitudes x rows: rows gather fast
        psi[0] = 1
        for _ in range(self.config.steps):
            for s, k in enumerate(ks):
                psi = cos[s] * psi - isin[s] * (phases[k] * psi[perms[k]])
        return np.abs(psi.T) ** 2
