"""The per-line read of the landed side, where a stencil mixes kinds of line.

Where a point's (R, S, k, eta) stencil holds both lines with a bounce line and lines on
which every orifice of the table lands, one common xi is a different orifice on each
kind of line; :func:`_per_line` reads each line at the point's own orifice instead.
:func:`xi_stencils` and :func:`mixed_blocks` are what the opened table precomputes for
it (:class:`.lookup.Tables`); :func:`.interpolation._pipeline_range` calls it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .coords import k_stretch, xi_of
from .stencil import _K_AXIS, _ON_NODE, _interval, _lagrange_k

#: Bins of :func:`xi_stencils`' index of the xi nodes: at least one bin per interval
#: of the default grid's xi nodes (37, clustered as j^2 at the bounce line).
_XI_BINS: int = 4096


def xi_stencils(xi_nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """What :func:`_per_line` needs to place a point on the xi nodes without a search
    or a division: the interval of every bin of [0, 1] (``_XI_BINS`` bins) and the
    inverse denominators of the 4-node Lagrange weights of every stencil start.

    Parameters
    ----------
    xi_nodes : ndarray
        The landed side's xi nodes, increasing from 0 to 1 (with fewer than 4, no
        stencil: :func:`_mixed_stencil` then reads no point line by line).

    Returns
    -------
    index : ndarray of int64, shape (_XI_BINS + 1,)
        The interval ``j`` (``xi_nodes[j] <= b / _XI_BINS``) of each bin's left edge.
    inverse_denominators : ndarray, shape (max(len(xi_nodes) - 3, 0), 4)
        ``1 / prod_{i != j} (x[s + j] - x[s + i])`` for the stencil from node ``s``.
    """
    x = np.asarray(xi_nodes, dtype=np.float64)
    edges = np.arange(_XI_BINS + 1) / _XI_BINS
    index = np.clip(np.searchsorted(x, edges, side="right") - 1, 0, x.size - 2)
    inv = np.empty((max(x.size - 3, 0), 4))  # none below 4 nodes: no per-line read
    for s in range(x.size - 3):
        for j in range(4):
            inv[s, j] = 1.0 / np.prod([x[s + j] - x[s + i] for i in range(4) if i != j])
    return index.astype(np.int64), inv


def mixed_blocks(lines_lqb: np.ndarray, log_q_min: float) -> np.ndarray:
    """True for every block of 4 x 4 x 4 x 4 lines (fewer along an axis of fewer nodes)
    of the (R, S, k, eta) lines that holds both a line with a bounce line and one on
    which every orifice of the table lands (its bounce line at ``log_q_min``): the
    stencils :func:`_per_line` reads line by line lie in such blocks. Indexed by the
    block's first line along each axis.

    Parameters
    ----------
    lines_lqb : ndarray, shape (nR, nS, nk, n_eta)
        log Q of each line's bounce line (NaN: none).
    log_q_min : float
        log Q of the table's smallest orifice.

    Returns
    -------
    ndarray of bool, shape (max(nR - 3, 1), ...)
    """
    floor = lines_lqb <= log_q_min
    bounce = lines_lqb > log_q_min  # NaN is neither
    for ax in range(4):
        m = min(4, floor.shape[ax])
        view = np.lib.stride_tricks.sliding_window_view
        floor = view(floor, m, axis=ax).any(axis=-1)
        bounce = view(bounce, m, axis=ax).any(axis=-1)
    return np.ascontiguousarray(floor & bounce)


@njit(cache=True)
def _mixed_stencil(nodes, lines, log_q_span, V, scratch, k_map):
    """The centred stencil of :func:`_per_line` over (R, S, k, eta) in ``scratch``'s
    weights, starts and counts; True where it mixes kinds of line, every line has a
    bounce line inside the table's span of Q, and the axes read have 4 nodes (xi) or
    the point is on a node (the others)."""
    lines_lqb, mixed, _, _ = lines
    w, first, cnt, lo, _, _ = scratch
    if nodes[0].shape[0] < 4:
        return False
    for ax in range(1, 5):
        nd = nodes[ax]
        lo[ax] = 0 if nd.shape[0] == 1 else _interval(V[0, ax], nd)
        first[ax] = max(0, min(lo[ax] - 1, nd.shape[0] - 4))
    if not mixed[first[1], first[2], first[3], first[4]]:  # most points: one look
        return False
    for ax in range(1, 5):
        nd = nodes[ax]
        n = nd.shape[0]
        u = V[0, ax]
        j = lo[ax]
        near = _ON_NODE * (nd[n - 1] - nd[0])
        if n == 1 or abs(u - nd[j]) <= near:
            first[ax], cnt[ax] = j, 1
            w[ax, 0] = 1.0
        elif abs(u - nd[j + 1]) <= near:
            first[ax], cnt[ax] = j + 1, 1
            w[ax, 0] = 1.0
        elif n < 4:
            return False
        else:
            first[ax], cnt[ax] = max(0, min(j - 1, n - 4)), 4
            c = k_stretch(V[0, _K_AXIS - 1], k_map) if ax == _K_AXIS else 0.0
            _lagrange_k(u, nd, first[ax], 4, w[ax], c)
    floor = bounce = False
    for a in range(cnt[1]):
        for b in range(cnt[2]):
            for c in range(cnt[3]):
                for d in range(cnt[4]):
                    lqb = lines_lqb[first[1] + a, first[2] + b, first[3] + c, first[4] + d]
                    if not (lqb < log_q_span[1]):  # none (NaN), or at the largest Q
                        return False
                    if lqb <= log_q_span[0]:
                        floor = True
                    else:
                        bounce = True
    return floor and bounce


@njit(cache=True)
def _xi_place(xi, xn, xi_index, xi_inv, out):
    """Place ``xi`` on the xi nodes ``xn`` for :func:`_per_line`: the node it lies on
    (``out`` = 1, 0, 0, 0), or the centred 4-node stencil's Lagrange weights in ``out``.
    Returns the stencil's first node."""
    nx = xn.shape[0]
    j = xi_index[int(xi * (xi_index.shape[0] - 1))]
    while j < nx - 2 and xn[j + 1] <= xi:
        j += 1
    if xi - xn[j] <= _ON_NODE or xn[j + 1] - xi <= _ON_NODE:
        out[0], out[1], out[2], out[3] = 1.0, 0.0, 0.0, 0.0
        return j if xi - xn[j] <= _ON_NODE else j + 1
    x0 = max(0, min(j - 1, nx - 4))
    d0, d1 = xi - xn[x0], xi - xn[x0 + 1]
    d2, d3 = xi - xn[x0 + 2], xi - xn[x0 + 3]
    d01, d23 = d0 * d1, d2 * d3
    inv = xi_inv[x0]
    out[0] = d1 * d23 * inv[0]
    out[1] = d0 * d23 * inv[1]
    out[2] = d01 * d3 * inv[2]
    out[3] = d01 * d2 * inv[3]
    return x0


@njit(cache=True, fastmath={"contract", "reassoc", "arcp"})
def _per_line(values, nodes, lines, lq, log_q_span, V, scratch, k_map):
    """The landed side at log Q ``lq`` read line by line, where the stencil mixes kinds.

    The stencil over (R, S, k, eta) is the centred one of :func:`.interpolation._interp_range` (the
    node alone on a node). When it mixes lines with a bounce line and lines on which
    every orifice of the table lands (their stored bounce line ``lines[0]`` is the
    table's smallest Q; ``lines[1]`` from :func:`mixed_blocks` says at one look where
    the stencil may mix them), one common xi is a different orifice on each kind of line:
    there each line is read at the point's own orifice in its own xi on the centred 4
    xi nodes (placed by ``lines[2:]``, from :func:`xi_stencils`, in :func:`_xi_place`),
    and the lines are summed with the stencil's weights into ``scratch``'s sums.

    Beyond a line's bounce line (its xi < 0: no landing there) N, T1 and E_res are
    taken at the bounce line, and sigma^2, the impact kinetic energy, which falls to 0
    there about linearly in xi, is continued by odd reflection about it:
    ``2 u(0) - u(-xi)`` (``u(1)`` for xi < -1; held at the bounce line where the mirror
    touches an unusable cell). With the table's 33 S nodes, table only: sigma p99
    0.0091 -> 0.0058 on 4,000 random one-stroke landings with 3-25 g, 0.030 -> 0.016
    on 4,000 random useful bags (docs/measurements.md, "Lookup accuracy and speed").

    Returns False (the caller interpolates in the common xi) where
    :func:`_mixed_stencil` says no (one kind of line, a line without a bounce line
    inside the table, fewer than 4 nodes on an axis read) or a cell is not usable.
    Per line, N p99 went 4.9 -> 2.1 % (same points, 25 S nodes). (fastmath: as in
    :func:`.interpolation._accumulate`.)
    """
    lines_lqb, _, xi_index, xi_inv = lines
    w, first, cnt, _, acc, _ = scratch
    if not _mixed_stencil(nodes, lines, log_q_span, V, scratch, k_map):
        return False
    xn = nodes[0]
    lq_max = log_q_span[1]
    wx = w[0]  # the xi weights of each line (the stencil's own xi axis is not read here)
    s0 = s1 = s2 = s3 = 0.0
    for a in range(cnt[1]):
        ia = first[1] + a
        for b in range(cnt[2]):
            ib = first[2] + b
            wab = w[1, a] * w[2, b]
            for c in range(cnt[3]):
                ic = first[3] + c
                wabc = wab * w[3, c]
                for d in range(cnt[4]):
                    id_ = first[4] + d
                    wl = wabc * w[4, d]
                    xi = xi_of(lq, lines_lqb[ia, ib, ic, id_], lq_max)
                    if xi < 0.0:  # beyond the line's bounce line
                        row = values[0, ia, ib, ic, id_]
                        s0 += wl * row[0]
                        s2 += wl * row[2]
                        s3 += wl * row[3]
                        x0 = _xi_place(min(-xi, 1.0), xn, xi_index, xi_inv, wx)
                        mirror = 0.0
                        for e in range(4):
                            if wx[e] != 0.0:
                                mirror += wx[e] * values[x0 + e, ia, ib, ic, id_][1]
                        # (a mirror image on an unusable cell: held at the bounce line)
                        u = 2.0 * row[1] - mirror if np.isfinite(mirror) else row[1]
                        s1 += wl * u
                        continue
                    x0 = _xi_place(min(xi, 1.0), xn, xi_index, xi_inv, wx)
                    for e in range(4):
                        if wx[e] != 0.0:
                            row = values[x0 + e, ia, ib, ic, id_]
                            we = wl * wx[e]
                            s0 += we * row[0]
                            s1 += we * row[1]
                            s2 += we * row[2]
                            s3 += we * row[3]
    acc[0], acc[1], acc[2], acc[3] = s0, s1, s2, s3
    for q in range(4):  # noqa: SIM110 (a loop: numba compiles no generators here)
        if not np.isfinite(acc[q]):
            return False
    return True
