"""The continuous-time quantum walk of CQRW-A* (paper 3.6, SPEC 6), as one template. Pure.

For a node ``n`` the walk runs on its local subgraph: the ``m = 2**q`` nodes nearest to ``n``
by hop count (ties by Euclidean distance), local node ``j`` on basis state ``|j>`` and ``n``
itself on ``|0>``. The weighted adjacency (eq 29) is symmetric, so ``H = -gamma L`` is
Hermitian::

    A_ij = 1/|vi - vj| * (1 + beta |d(vi,g) - d(vj,g)| / |vi - vj|)
                       / (1 + lambda (I(vi) + I(vj)) / 2)          for edges (vi, vj) of G

with I the obstacle influence of eq 12, and L = D - A. ``H`` is a real symmetric matrix, so it
is a sum of the Pauli strings with an even number of Y (136 for q = 4); the template applies
``exp(-i H T)`` as ``N`` product-formula steps (Lie-Trotter or second-order Suzuki) of the
Pauli rotations ``exp(-i c_k dt P_k)``. The per-node coefficients ``c_k dt`` are the circuit's
parameters, so a batch of nodes is one PUB of rows for ONE template per ``(q, N, formula)``.

Two numpy references come with it. :meth:`CQRWModel.ideal_probabilities` is the walk itself by
matrix exponentiation (scipy ``expm``; the paper says "sparse matrix exponentiation", and the
tests check it against ``expm_multiply``): the ``exact`` backend's values.
:meth:`CQRWModel.product_formula_probabilities` is what the circuit computes. Circuit error
and Trotter error are thus told apart.
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.quantum_info import Pauli
from scipy.linalg import expm

from .._choices import Choice
from ..graph import Graph

__all__ = ["CQRWConfig", "CQRWModel", "Formula", "cqrw_template", "even_y_paulis"]


class Formula(Choice):
    """Product formulas for ``exp(-i H T)``."""

    LIE = "lie"
    """First order: ``(prod_k e^{-i c_k dt P_k})^N``."""
    SUZUKI2 = "suzuki2"
    """Second order (symmetric): half steps forward, full step on the last term, back."""


@dataclass(frozen=True, kw_only=True)
class CQRWConfig:
    """Settings of the CQRW heuristic (SPEC 6). The defaults keep the Trotter error (total
    variation distance between the circuit's and the ideal walk's distribution) below 0.01 on
    the paper's six scenarios (tests/test_cqrw.py measures it).
    """

    qubits: int = 4
    """q: the local subgraph has 2**q nodes; in [1, 8]."""
    gamma: float = 0.25
    """Coupling constant of H = -gamma L (eq 30); > 0."""
    time: float = 1.0
    """Total evolution time T; > 0."""
    steps: int = 3
    """Product-formula steps N (eq 31); >= 1."""
    formula: Formula = Formula.SUZUKI2
    """Product formula."""
    beta: float = 1.0
    """Goal-bias weight in the adjacency; >= 0."""
    lam: float = 1.0
    """Obstacle-penalty weight lambda in the adjacency; >= 0."""
    alpha: float = 0.2
    """Weight of ``1/p_goal`` in ``h = alpha/p_goal + (1 - alpha) d(n, g)``; in [0, 1]."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "formula", Formula.parse(self.formula, "CQRWConfig.formula"))
        q = self.qubits
        if isinstance(q, bool) or not isinstance(q, int | np.integer) or not 1 <= q <= 8:
            raise ValueError(f"CQRWConfig.qubits must be an integer in [1, 8], got {q!r}.")
        n = self.steps
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ValueError(f"CQRWConfig.steps must be an integer >= 1, got {n!r}.")
        for name in ("gamma", "time"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ValueError(f"CQRWConfig.{name} must be > 0, got {v!r}.")
        for name in ("beta", "lam"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
                raise ValueError(f"CQRWConfig.{name} must be >= 0, got {v!r}.")
        if not (isinstance(self.alpha, int | float) and 0 <= self.alpha <= 1):
            raise ValueError(f"CQRWConfig.alpha must be in [0, 1], got {self.alpha!r}.")

    def to_dict(self) -> dict[str, object]:
        """Settings for reports."""
        return {
            "qubits": int(self.qubits),
            "gamma": float(self.gamma),
            "time": float(self.time),
            "steps": int(self.steps),
            "formula": self.formula.value,
            "beta": float(self.beta),
            "lam": float(self.lam),
            "alpha": float(self.alpha),
        }


def even_y_paulis(qubits: int) -> list[Pauli]:
    """The Pauli strings with an even number of Y on ``qubits`` qubits (a basis of real
    symmetric matrices), identity excluded, in lexicographic label order.
    """
    out = []
    for letters in itertools.product("IXYZ", repeat=qubits):
        label = "".join(letters)
        if label.count("Y") % 2 == 0 and label != "I" * qubits:
            out.append(Pauli(label))
    return out


def _pauli_rotation(qc: QuantumCircuit, pauli: Pauli, angle: object) -> None:
    """Append ``exp(-i angle/2 P)``: basis change, CX parity ladder, RZ(angle), undo."""
    support = [q for q in range(pauli.num_qubits) if pauli.x[q] or pauli.z[q]]
    for q in support:
        if pauli.x[q] and pauli.z[q]:  # Y = S X S^dagger: rotate Y to Z with Sdg then H
            qc.sdg(q)
            qc.h(q)
        elif pauli.x[q]:
            qc.h(q)
    for a, b in itertools.pairwise(support):
        qc.cx(a, b)
    qc.rz(angle, support[-1])
    for a, b in reversed(list(itertools.pairwise(support))):
        qc.cx(a, b)
    for q in support:
        if pauli.x[q] and pauli.z[q]:
            qc.h(q)
            qc.s(q)
        elif pauli.x[q]:
            qc.h(q)


def _schedule(terms: int, formula: Formula) -> list[tuple[int, float]]:
    """One step of the product formula: (term index, fraction of ``c_k dt``)."""
    if formula is Formula.LIE:
        return [(k, 1.0) for k in range(terms)]
    forward = [(k, 0.5) for k in range(terms - 1)]
    return forward + [(terms - 1, 1.0)] + forward[::-1]


def cqrw_template(qubits: int, steps: int, formula: Formula | str) -> QuantumCircuit:
    """The parametric walk circuit: ``steps`` product-formula steps from ``|0>`` (no measurement).

    Parameters ``theta[k] = c_k * T / N`` for the Pauli terms of :func:`even_y_paulis`, where
    ``H = sum_k c_k P_k`` (plus a multiple of the identity: a global phase).

    Example:
        >>> qc = cqrw_template(2, 1, "lie")
        >>> qc.num_qubits, qc.num_parameters
        (2, 9)

    """
    formula = Formula.parse(formula, "formula")
    paulis = even_y_paulis(qubits)
    theta = ParameterVector("theta", len(paulis))
    qc = QuantumCircuit(qubits, name=f"cqrw_q{qubits}_n{steps}_{formula.value}")
    for _ in range(steps):
        for k, frac in _schedule(len(paulis), formula):
            _pauli_rotation(qc, paulis[k], 2 * frac * theta[k])
    return qc


class CQRWModel:
    """The CQRW model of one graph: local subgraphs, Hamiltonians, rows and numpy references."""

    def __init__(self, graph: Graph, config: CQRWConfig) -> None:
        self.graph = graph
        self.config = config
        self.size = 1 << config.qubits
        self._dgoal = graph.distances_to_goal()
        self._local: dict[int, np.ndarray] = {}

    @cached_property
    def template(self) -> QuantumCircuit:
        """The one parametric circuit for these settings."""
        return cqrw_template(self.config.qubits, self.config.steps, self.config.formula)

    @cached_property
    def paulis(self) -> list[Pauli]:
        """The Pauli terms, in the order of ``theta``."""
        return even_y_paulis(self.config.qubits)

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
        d = np.hypot(*(self.graph.points[cand] - self.graph.points[node]).T)
        order = np.lexsort((d, h))
        return cand[order][: self.size]

    def hamiltonians(self, nodes: Sequence[int] | np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
        """``(N, m, m)`` matrices ``H = -gamma L`` (eq 29-30) and each node's local nodes."""
        cfg, g = self.config, self.graph
        indptr, indices, weights = g.adjacency.indptr, g.adjacency.indices, g.adjacency.data
        infl = g.influence
        pos = np.full(g.num_nodes, -1)
        out = np.zeros((len(nodes), self.size, self.size))
        locals_ = []
        for r, n in enumerate(nodes):
            loc = self.local_nodes(int(n))
            locals_.append(loc)
            pos[loc] = np.arange(len(loc))
            spans = [np.arange(indptr[u], indptr[u + 1]) for u in loc]
            at = np.concatenate(spans)
            i = np.repeat(np.arange(len(loc)), [len(sp) for sp in spans])
            j = pos[indices[at]]
            keep = j >= 0  # edges of G inside the subgraph
            i, j, dist = i[keep], j[keep], weights[at][keep]  # dist = |vi - vj|
            bias = 1 + cfg.beta * np.abs(self._dgoal[loc[i]] - self._dgoal[loc[j]]) / dist
            penalty = 1 / (1 + cfg.lam * (infl[loc[i]] + infl[loc[j]]) / 2)
            adj = np.zeros((self.size, self.size))
            adj[i, j] = bias * penalty / dist
            out[r] = -cfg.gamma * (np.diag(adj.sum(axis=1)) - adj)  # H = -gamma (D - A)
            pos[loc] = -1
        return out, locals_

    def rows(self, nodes: Sequence[int] | np.ndarray) -> np.ndarray:
        """Parameter rows ``(N, P)``: ``theta[k] = c_k T / N`` with ``c_k = Tr(P_k H) / m``."""
        hams, _ = self.hamiltonians(nodes)
        coeffs = np.einsum("kij,nji->nk", self._pauli_matrices, hams) / self.size
        # the template's parameters are theta[0..K-1], which qiskit orders by index: the rows'
        # columns are the Pauli terms in order, and the exact path never builds the circuit
        return coeffs * (self.config.time / self.config.steps)

    # ---------------------------------------------------------------- numpy references
    def ideal_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, m)`` probabilities of the ideal walk ``exp(-i H T)|0>`` by matrix
        exponentiation (scipy's batched ``expm``), H rebuilt from the rows (the exact backend).
        """
        coeffs = rows * (self.config.steps / self.config.time)
        hams = np.einsum("nk,kij->nij", coeffs, self._pauli_matrices)
        return np.abs(expm(-1j * self.config.time * hams)[:, :, 0]) ** 2

    def trotter_errors(self, rows: np.ndarray, ideal: np.ndarray | None = None) -> np.ndarray:
        """Per row, the total variation distance between the product formula's distribution
        (what the circuit computes) and the ideal walk's (``ideal``, computed when None).
        """
        ideal = self.ideal_probabilities(rows) if ideal is None else ideal
        return 0.5 * np.abs(self.product_formula_probabilities(rows) - ideal).sum(axis=1)

    def product_formula_probabilities(self, rows: np.ndarray) -> np.ndarray:
        """``(N, m)`` probabilities of the template's product formula, computed in numpy."""
        theta = rows
        n = len(rows)
        psi = np.zeros((n, self.size), dtype=complex)
        psi[:, 0] = 1
        idx = np.arange(self.size)
        perms, phases = [], []
        for p in self.paulis:  # P|i> = phase(i) |i ^ xmask>
            xmask = int(np.dot(p.x, 1 << np.arange(p.num_qubits)))
            zmask = int(np.dot(p.z, 1 << np.arange(p.num_qubits)))
            ny = int(np.sum(p.x & p.z))
            sign = (-1.0) ** (np.bitwise_count(idx & zmask) & 1).astype(float)
            perms.append(idx ^ xmask)
            phases.append(sign * 1j**ny)  # P = i^{n_Y} X^x Z^z
        schedule = _schedule(len(self.paulis), self.config.formula)
        for _ in range(self.config.steps):
            for k, frac in schedule:
                a = frac * theta[:, k : k + 1]
                ppsi = np.empty_like(psi)
                ppsi[:, perms[k]] = psi * phases[k]  # (P psi)[i ^ x] = phase(i) psi[i]
                psi = np.cos(a) * psi - 1j * np.sin(a) * ppsi
        return np.abs(psi) ** 2
