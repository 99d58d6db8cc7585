"""The compiled inner loops of :func:`qiskit_astar.search.astar` (numba, cached on disk).

:func:`run` is A* over the graph's CSR arrays with a binary heap of ``(f, counter)`` keys
(ties on ``f`` go to the earlier insertion, as with Python's ``heapq`` on tuples; an
entry's node and path cost are kept apart, indexed by its counter, so the heap moves two
numbers per step) and the
re-opening rule of the search module. It runs until the goal is taken, the open list is
empty, an expanded node has neighbours without heuristic values (NaN in ``h``: it stops with
the expansion pending and their indices in ``missing``) or the heap is full; the caller fills
the values or grows the heap and calls again, and the search resumes where it stopped. So the
heuristic, its batches and its backend stay in Python, and only the loop is compiled.

:func:`lookahead` is the ``frontier`` schedule's batch (see ``search._lookahead``).

State between calls lives in two small arrays: ``istate`` holds :data:`SIZE`, :data:`COUNTER`,
:data:`EXPANSIONS`, :data:`REOPENINGS` and :data:`PENDING` (the node whose expansion waits for
values, or -1), ``fstate[0]`` the pending node's path cost.
"""

from __future__ import annotations

import numpy as np
from numba import njit

FOUND, EXHAUSTED, NEED_VALUES, HEAP_FULL = 0, 1, 2, 3
"""What :func:`run` stopped for."""

SIZE, COUNTER, EXPANSIONS, REOPENINGS, PENDING = 0, 1, 2, 3, 4
"""Slots of ``istate``."""


@njit(cache=True, nogil=True)
def _less2(f1, c1, f2, c2):
    """The open list's key order: ``(f, counter)`` tuples, as Python compares them."""
    return f1 < f2 or (f1 == f2 and c1 < c2)


@njit(cache=True, nogil=True)
def _sift_up(hf, hc, i, f, c):
    """Put key ``(f, c)`` in the hole at ``i``, moving larger parents down."""
    while i > 0:
        p = (i - 1) >> 1
        if _less2(f, c, hf[p], hc[p]):
            hf[i], hc[i] = hf[p], hc[p]
            i = p
        else:
            break
    hf[i], hc[i] = f, c


@njit(cache=True, nogil=True)
def _push(hf, hc, size, f, c):
    _sift_up(hf, hc, size, f, c)
    return size + 1


@njit(cache=True, nogil=True)
def _pop(hf, hc, size):
    """Remove the root (read it before); returns the new size. Bottom-up: the hole goes down
    to a leaf along the smaller children, then the last entry rises from there (fewer
    comparisons than sifting it down, as it usually belongs near the bottom).
    """
    size -= 1
    if size == 0:
        return 0
    i, child = 0, 1
    while child < size:
        right = child + 1
        if right < size and _less2(hf[right], hc[right], hf[child], hc[child]):
            child = right
        hf[i], hc[i] = hf[child], hc[child]
        i, child = child, 2 * child + 1
    _sift_up(hf, hc, i, hf[size], hc[size])
    return size


@njit(cache=True, nogil=True)
def run(
    indptr, indices, data, h, g, parent, closed, hf, hc, hn, hg, istate, fstate, goal, check, missing, tol
):
    """Search until the goal, an empty open list, missing values or a full heap; see the module."""
    size, counter = istate[SIZE], istate[COUNTER]
    expansions, reopenings, u = istate[EXPANSIONS], istate[REOPENINGS], istate[PENDING]
    gu = fstate[0]
    status, m = EXHAUSTED, 0
    while True:
        if u < 0:
            if size == 0:
                status = EXHAUSTED
                break
            top, gtop = hn[hc[0]], hg[hc[0]]
            size = _pop(hf, hc, size)
            if closed[top] or gtop > g[top]:
                continue
            if top == goal:
                status = FOUND
                break
            closed[top] = 1
            expansions += 1
            u, gu = top, gtop
            if check:
                for k in range(indptr[u], indptr[u + 1]):
                    v = indices[k]
                    if np.isnan(h[v]):
                        missing[m] = v
                        m += 1
                if m:
                    status = NEED_VALUES
                    break
        lo, hi = indptr[u], indptr[u + 1]
        if size + (hi - lo) > len(hf) or counter + (hi - lo) > len(hn):
            status = HEAP_FULL
            break
        for k in range(lo, hi):
            v = indices[k]
            ng = gu + data[k]
            if ng < g[v]:
                if closed[v]:
                    if ng > g[v] - tol * (1.0 + ng):
                        continue  # a rounding-level "improvement" is no reason to re-expand
                    closed[v] = 0
                    reopenings += 1
                g[v] = ng
                parent[v] = u
                size = _push(hf, hc, size, ng + h[v], counter)
                hn[counter], hg[counter] = v, ng
                counter += 1
        u = -1
    istate[SIZE], istate[COUNTER] = size, counter
    istate[EXPANSIONS], istate[REOPENINGS], istate[PENDING] = expansions, reopenings, u
    fstate[0] = gu
    return status, m


@njit(cache=True, nogil=True)
def _less4(a0, a1, a2, a3, b0, b1, b2, b3):
    """Python's tuple order on ``(f, node, g, scale)``."""
    if a0 != b0:
        return a0 < b0
    if a1 != b1:
        return a1 < b1
    if a2 != b2:
        return a2 < b2
    return a3 < b3


@njit(cache=True, nogil=True)
def lookahead(  # long: one compiled loop (numba), split only at the cost of a call per node
    indptr,
    indices,
    data,
    dgoal,
    h,
    closed,
    g,
    hf,
    hc,
    hn,
    hg,
    size,
    missing,
    budget,
    ratio,
    stamp,
    seen,
    best,
    mark,
):
    """The frontier batch: ``missing``, then the unevaluated nodes a small best-first search
    reaches from the ``budget`` best open entries, at most ``budget`` nodes in all.

    ``seen``/``mark`` (int64, one per node) and ``best`` (float64) are scratch arrays kept by
    the caller between calls; ``stamp`` (a new value each call) says which entries are current.
    """
    out = np.empty(max(budget, len(missing)), dtype=np.int64)
    count = 0
    for v in missing:
        count = _add_once(out, count, mark, stamp, v)
    if count >= budget:
        return out[:count]
    # The budget best heap entries in (f, counter) order: a best-first walk of the heap tree.
    cand = np.empty(2 * budget + 2, dtype=np.int64)
    ncand = 0
    taken = 0
    local_cap = 4 * budget + 16
    lf = np.empty(local_cap)
    ln = np.empty(local_cap, dtype=np.int64)
    lg = np.empty(local_cap)
    ls = np.empty(local_cap)
    nlocal = 0
    if size:
        cand[0] = 0
        ncand = 1
    while ncand and taken < budget:
        i = cand[0]
        ncand = _index_pop(hf, hc, cand, ncand)
        for child in (2 * i + 1, 2 * i + 2):
            if child < size:
                ncand = _index_push(hf, hc, cand, ncand, child)
        taken += 1
        v, gv = hn[hc[i]], hg[hc[i]]
        if not closed[v] and gv <= g[v] and (seen[v] != stamp or gv < best[v]):
            seen[v], best[v] = stamp, gv
            hv = h[v]
            scale = hv / dgoal[v] if not np.isnan(hv) and dgoal[v] > 0 else ratio
            lf[nlocal], ln[nlocal], lg[nlocal], ls[nlocal] = hf[i], v, gv, scale
            nlocal += 1
    # heapify the local list (tuple order), then the best-first search itself
    for start in range(nlocal // 2 - 1, -1, -1):
        _sift_down4(lf, ln, lg, ls, start, nlocal)
    while nlocal:
        u, gu, scale = ln[0], lg[0], ls[0]
        nlocal -= 1
        lf[0], ln[0], lg[0], ls[0] = lf[nlocal], ln[nlocal], lg[nlocal], ls[nlocal]
        _sift_down4(lf, ln, lg, ls, 0, nlocal)
        if gu > best[u]:
            continue
        for k in range(indptr[u], indptr[u + 1]):
            w = indices[k]
            gw = gu + data[k]
            if closed[w] or (seen[w] == stamp and gw >= best[w]) or gw >= g[w]:
                continue
            hw = h[w]
            if np.isnan(hw):
                count = _add_once(out, count, mark, stamp, w)
                if count >= budget:
                    return out[:count]
                hw, sw = scale * dgoal[w], scale  # the parent's h / d, carried forward
            else:
                sw = hw / dgoal[w] if dgoal[w] > 0 else scale
            seen[w], best[w] = stamp, gw
            if nlocal == len(lf):
                lf, ln, lg, ls = _grow4(lf, ln, lg, ls)
            _push4(lf, ln, lg, ls, nlocal, gw + hw, w, gw, sw)
            nlocal += 1
    return out[:count]


@njit(cache=True, nogil=True)
def _add_once(out, count, mark, stamp, v):
    """Append node ``v`` to the batch ``out[:count]`` unless this call marked it already."""
    if mark[v] != stamp:
        mark[v] = stamp
        out[count] = v
        count += 1
    return count


@njit(cache=True, nogil=True)
def _index_push(hf, hc, cand, n, x):
    """Push heap index ``x`` onto ``cand``, a heap of heap indices by ``(hf, hc)``."""
    i = n
    while i > 0:
        p = (i - 1) >> 1
        q = cand[p]
        if _less2(hf[x], hc[x], hf[q], hc[q]):
            cand[i] = q
            i = p
        else:
            break
    cand[i] = x
    return n + 1


@njit(cache=True, nogil=True)
def _index_pop(hf, hc, cand, n):
    n -= 1
    if n == 0:
        return 0
    x = cand[n]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= n:
            break
        a, b = cand[child], cand[child + 1] if child + 1 < n else -1
        if b >= 0 and _less2(hf[b], hc[b], hf[a], hc[a]):
            child, a = child + 1, b
        if _less2(hf[a], hc[a], hf[x], hc[x]):
            cand[i] = a
            i = child
        else:
            break
    cand[i] = x
    return n


@njit(cache=True, nogil=True)
def _grow4(lf, ln, lg, ls):
    n = len(lf)
    nf, nn, ng, ns = np.empty(2 * n), np.empty(2 * n, dtype=np.int64), np.empty(2 * n), np.empty(2 * n)
    nf[:n], nn[:n], ng[:n], ns[:n] = lf, ln, lg, ls
    return nf, nn, ng, ns


@njit(cache=True, nogil=True)
def _push4(lf, ln, lg, ls, size, a0, a1, a2, a3):
    i = size
    while i > 0:
        p = (i - 1) >> 1
        if _less4(a0, a1, a2, a3, lf[p], ln[p], lg[p], ls[p]):
            lf[i], ln[i], lg[i], ls[i] = lf[p], ln[p], lg[p], ls[p]
            i = p
        else:
            break
    lf[i], ln[i], lg[i], ls[i] = a0, a1, a2, a3


@njit(cache=True, nogil=True)
def _sift_down4(lf, ln, lg, ls, i, size):
    a0, a1, a2, a3 = lf[i], ln[i], lg[i], ls[i]
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and _less4(
            lf[right], ln[right], lg[right], ls[right], lf[child], ln[child], lg[child], ls[child]
        ):
            child = right
        if _less4(lf[child], ln[child], lg[child], ls[child], a0, a1, a2, a3):
            lf[i], ln[i], lg[i], ls[i] = lf[child], ln[child], lg[child], ls[child]
            i = child
        else:
            break
    lf[i], ln[i], lg[i], ls[i] = a0, a1, a2, a3
