"""The lookup's one-axis stencil primitives, shared by its stages
(:mod:`.interpolation`) and its per-line read (:mod:`.per_line`): where a coordinate
lies among an axis's nodes, and the Lagrange weights of a stencil, in the axis's own
coordinate or, along k, in the stretched one of :func:`.coords.k_stretch`.
"""

from __future__ import annotations

import math

from numba import njit

#: A coordinate within this fraction of its axis's span from a node is on that node
#: (its stencil along the axis is the node alone). A coordinate recomputed from the
#: bag, as the landed side's ``xi`` from Q and the bounce line, misses the node it was
#: aimed at by rounding; on the node it reads one node along the axis instead of four,
#: and the values move by that rounding only (measured on the inversion's plane, at xi
#: nodes: 1.3 -> 0.84 ms with the per-line stages of :func:`.interpolation._pipeline_range`).
_ON_NODE: float = 1e-12


@njit(cache=True)
def _interval(u, nodes):
    n = nodes.shape[0]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if nodes[mid] <= u:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def _lagrange(u, nodes, start, m, w):
    for j in range(m):
        wj = 1.0
        for i in range(m):
            if i != j:
                wj *= (u - nodes[start + i]) / (nodes[start + j] - nodes[start + i])
        w[j] = wj


@njit(cache=True)
def _lagrange_k(u, nodes, start, m, w, c):
    """:func:`_lagrange` in the coordinate ``log(1 + c u)``: along k, the stretched
    coordinate of :func:`.k_stretch`; ``c = 0`` (plain k, and every other axis) is
    :func:`_lagrange` itself."""
    if c == 0.0:
        _lagrange(u, nodes, start, m, w)
        return
    x = math.log1p(c * u)
    for j in range(m):
        xj = math.log1p(c * nodes[start + j])
        wj = 1.0
        for i in range(m):
            if i != j:
                xi = math.log1p(c * nodes[start + i])
                wj *= (x - xi) / (xj - xi)
        w[j] = wj


#: The k axis of every stage (its S axis is the one before).
_K_AXIS: int = 3
#: The burst coordinate eta's axis of every stage (after k).
_ETA_AXIS: int = 4
