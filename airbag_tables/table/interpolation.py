"""The lookup's compiled interpolation: cubic Lagrange along each of five axes, in stages.

A lookup runs three stages per point (:func:`_pipeline_range`): the burst threshold
over (R, S, k), which gives the point's burst coordinate ``eta``; the bounce line over
(R, S, k, eta), which gives its landed-side coordinate ``xi`` (or places it beyond the
line: ``Source.BOUNCES``); the landed side over (xi, R, S, k, eta). Each stage
interpolates 4 points along every axis in the axis's own coordinate (:mod:`.coords`),
shifting a stencil that touches an unusable cell along that axis or falling back to 2
points (``Source.LINEAR``); along k on the landed side the weights are those of the
stretched coordinate of :func:`.coords.k_stretch`. Where a point's (R, S, k, eta)
stencil mixes lines with a bounce line and lines on which every orifice lands, the
landed side is read line by line, each line at the point's own orifice
(:func:`.per_line._per_line`). The sums along the last axis run in float32, as the values
are stored. Parallel forms split the points into chunks over numba's threads, one
parallel region at a time (:mod:`airbag_tables.core.threads`).
"""

from __future__ import annotations

import enum
import math

import numpy as np
from numba import njit, prange

from ..core.model import burst_pressure_ratio, retardation
from ..core.threads import serialised
from .coords import (
    LOOKUP_VARS,
    burst_cap,
    eta_of,
    from_smooth_row,
    k_stretch,
    log_q_of,
    shift_smooth_row,
    xi_of,
)
from .per_line import _per_line
from .schema import GRADE_MAX, GRADE_SCALE, GRADE_UNCHECKED
from .stencil import _K_AXIS, _ON_NODE, _interval, _lagrange_k
from .surplus import correction, work_arrays


class Source(enum.IntEnum):
    """Where a looked-up value came from."""

    CUBIC = 0
    LINEAR = 1
    ROUGH = 2
    SOLVED = 3
    INVALID = 4
    BOUNCES = 5

    @property
    def message(self) -> str:
        """Meaning of the code."""
        return {
            Source.CUBIC: "interpolated (cubic) on the landed side of the bounce line",
            Source.LINEAR: (
                "interpolated, linear along an axis next to cells with no landing; lower accuracy"
            ),
            Source.ROUGH: (
                "interpolated in a cell whose checked error is above half the lookup "
                "tolerance; solved directly unless refine=False (airbag lookup --no-refine)"
            ),
            Source.SOLVED: "solved directly",
            Source.INVALID: "not available",
            Source.BOUNCES: (
                "not available: beyond the bounce line (the load comes to rest and "
                "rebounds before it lands) or next to a patch that never bursts; "
                "solve directly (direct=True, airbag lookup --direct)"
            ),
        }[self]


# the codes as plain integers, for the compiled pipeline and for numpy to compare with
# (an enum member it probes for ``__array__`` and the like first: 9.5 us against 2.2 us
# for an array of 10, 13 us against 0.5 us for a scalar, measured)
_CUBIC, _LINEAR, _ROUGH = int(Source.CUBIC), int(Source.LINEAR), int(Source.ROUGH)
_SOLVED, _INVALID, _BOUNCES = int(Source.SOLVED), int(Source.INVALID), int(Source.BOUNCES)


#: Cells graded above this (half the tolerance) are ``Source.ROUGH``. The grade a lookup
#: goes by, ``lookup_grade``, is the interpolation's error at the cell's check points
#: (before the surplus that makes the table exact there, :mod:`.surplus`) or, in a cell
#: it is rough in, the corrected table's at its re-check points (:mod:`.check`).
#: Measured over 2,000 random useful bags on the interpolation's grade alone, this kept
#: the 99th percentile inside the tolerance with a margin of about a third; 0.7 of the
#: tolerance solved fewer but let a larger largest error through (docs/measurements.md,
#: "Lookup accuracy and speed").
ROUGH_GRADE: int = GRADE_SCALE // 2


@njit(cache=True)
def rough_grade(g):
    """True for a cell grade whose points a lookup solves directly (``Source.ROUGH``):
    checked, and graded above :data:`ROUGH_GRADE` (half the tolerance)."""
    return g > ROUGH_GRADE and g != GRADE_UNCHECKED


@njit(cache=True)
def _rough_flat(grade, out):
    for i in range(grade.size):
        out[i] = rough_grade(grade[i])


def is_rough(grade: np.ndarray) -> np.ndarray:
    """:func:`rough_grade` of every cell.

    Parameters
    ----------
    grade : ndarray of uint8
        ``lookup_grade`` or ``interpolation_grade`` values.

    Returns
    -------
    ndarray of bool
    """
    grade = np.ascontiguousarray(grade, dtype=np.uint8)
    out = np.empty(grade.size, dtype=np.bool_)
    _rough_flat(grade.ravel(), out)
    return out.reshape(grade.shape)


def is_rechecked(interpolation_grade: np.ndarray) -> np.ndarray:
    """The cells the cell check solves again at their re-check points
    (:func:`.check.recheck_points`): rough by the interpolation alone, with a measured
    error (a cell that fails at its midpoint stays failed).

    Parameters
    ----------
    interpolation_grade : ndarray of uint8
        ``interpolation_grade`` values.

    Returns
    -------
    ndarray of bool
    """
    g = np.asarray(interpolation_grade)
    return is_rough(g) & (g <= GRADE_MAX)


@njit(cache=True)
def _line_ok(ok, lo, axis, start, m):
    """Usable cells on the ``m`` nodes from ``start`` along ``axis``, through every corner
    of the query's 2x2x2x2x2 box (the other axes at ``lo`` or ``lo + 1``)."""
    idx = lo.copy()
    for corner in range(16):
        bit = 0
        for ax in range(5):
            if ax == axis:
                continue
            step = (corner >> bit) & 1
            bit += 1
            idx[ax] = min(lo[ax] + step, ok.shape[ax] - 1)
        for j in range(m):
            idx[axis] = start + j
            if not ok[idx[0], idx[1], idx[2], idx[3], idx[4]]:
                return False
    return True


@njit(cache=True, fastmath={"contract", "reassoc", "arcp"})
def _accumulate(values, ok, first, cnt, w, acc, w32):
    """Weighted sum over the stencil; False when a stencil cell is not usable.

    Unusable cells hold NaN in every quantity (see :meth:`Tables.__init__`), so a
    stencil that touches one gives a NaN sum: one test at the end replaces a test per
    cell. (fastmath here keeps NaN semantics: no ``nnan`` flag.) The sums are kept in
    four scalars, which the compiler holds in registers (at most four quantities).
    The sums along the last axis are float32, as the values are: measured, they move
    useful bags' N, sigma and T1 by at most 5e-7 and save a tenth of the time.
    """
    nq = values.shape[5]
    s0 = s1 = s2 = s3 = 0.0
    for e in range(cnt[4]):
        w32[e] = w[4, e]
    for a in range(cnt[0]):
        ia = first[0] + a
        for b in range(cnt[1]):
            ib = first[1] + b
            wab = w[0, a] * w[1, b]
            for c in range(cnt[2]):
                ic = first[2] + c
                wabc = wab * w[2, c]
                for d in range(cnt[3]):
                    id_ = first[3] + d
                    wabcd = wabc * w[3, d]
                    t0 = t1 = t2 = t3 = np.float32(0.0)
                    for e in range(cnt[4]):
                        we = w32[e]
                        row = values[ia, ib, ic, id_, first[4] + e]
                        t0 += we * row[0]
                        if nq > 1:
                            t1 += we * row[1]
                            t2 += we * row[2]
                            t3 += we * row[3]
                    s0 += wabcd * t0
                    s1 += wabcd * t1
                    s2 += wabcd * t2
                    s3 += wabcd * t3
    acc[0] = s0
    if nq > 1:
        acc[1] = s1
        acc[2] = s2
        acc[3] = s3
    for q in range(nq):  # noqa: SIM110 (a loop: numba compiles no generators here)
        if not np.isfinite(acc[q]):
            return False
    return True


@njit(cache=True)
def _interp_range(values, ok, nodes, U, out, source, p0, p1, scratch, k_map):
    """Interpolate packed ``values[..., q]`` at transformed points ``U[p0:p1]``.

    Along k the weights are those of the coordinate ``log(1 + c k)`` of
    :func:`.k_stretch` (``k_map`` from :func:`.k_map_of`).

    Per point: the centred 4-point stencil on every axis (one node on an axis where the
    point lies on a node); if it touches an unusable
    cell, each axis takes the first 4-point stencil (centred, shifted up, shifted down)
    whose nodes are usable along the axis through every corner of the box, or its 2-point
    interval; if that product still touches one, plain multilinear; else flagged.
    """
    nq = values.shape[5]
    w, first, cnt, lo, acc, w32 = scratch
    for p in range(p0, p1):
        for ax in range(5):
            nd = nodes[ax]
            n = nd.shape[0]
            lo[ax] = 0 if n == 1 else _interval(U[p, ax], nd)
        c_k = k_stretch(U[p, _K_AXIS - 1], k_map)
        done = False
        for attempt in range(3):
            all_cubic = True
            for ax in range(5):
                nd = nodes[ax]
                n = nd.shape[0]
                if n == 1:
                    first[ax], cnt[ax] = 0, 1
                    w[ax, 0] = 1.0
                    continue
                # on a node (k = 0, no patch, ...) the stencil is that node alone: the
                # other weights are 0 (to rounding), and their cells need not be usable
                at = -1
                near = _ON_NODE * (nd[n - 1] - nd[0])
                if abs(U[p, ax] - nd[lo[ax]]) <= near:
                    at = lo[ax]
                elif abs(U[p, ax] - nd[lo[ax] + 1]) <= near:
                    at = lo[ax] + 1
                if at >= 0:
                    first[ax], cnt[ax] = at, 1
                    w[ax, 0] = 1.0
                    continue
                m = 2
                start = lo[ax]
                if attempt < 2 and n >= 4:
                    centred = max(0, min(lo[ax] - 1, n - 4))
                    if attempt == 0:
                        m, start = 4, centred
                    else:
                        for cand in (centred, lo[ax], lo[ax] - 2):
                            c = max(0, min(cand, n - 4))
                            if c <= lo[ax] and lo[ax] + 1 <= c + 3 and _line_ok(ok, lo, ax, c, 4):
                                m, start = 4, c
                                break
                if m == 2:
                    all_cubic = False
                first[ax], cnt[ax] = start, m
                _lagrange_k(U[p, ax], nd, start, m, w[ax], c_k if ax == _K_AXIS else 0.0)
            if _accumulate(values, ok, first, cnt, w, acc, w32):
                for q in range(nq):
                    out[p, q] = acc[q]
                source[p] = _CUBIC if all_cubic else _LINEAR
                done = True
                break
        if not done:
            for q in range(nq):
                out[p, q] = np.nan
            source[p] = _INVALID


@njit(cache=True)
def _scratch():
    """Work arrays of :func:`_interp_range` (weights, stencil starts and sizes, ...)."""
    return (
        np.zeros((5, 4)),
        np.zeros(5, dtype=np.int64),
        np.zeros(5, dtype=np.int64),
        np.zeros(5, dtype=np.int64),
        np.zeros(len(LOOKUP_VARS)),
        np.zeros(4, dtype=np.float32),
    )


@njit(cache=True)
def _pipeline_range(
    bt, qb, land, grade, surplus, lines, skip_rough, per_line, b_max, log_q_span, log_sk, k_map,
    span_given, U, out, source, log_qb, p0, p1,
):  # fmt: skip
    """The three lookup stages for points ``p0:p1`` of ``U`` (log Q, log R, log S, k, burst).

    ``bt``, ``qb``, ``land`` are (values, ok, nodes) of the burst threshold, the bounce
    line and the landed-side table; ``grade`` the landed-side cells' ``lookup_grade``
    (``interpolation_grade`` with ``span_given``, which reads no surplus),
    ``surplus`` their ``lookup_surplus``, from which the point's correction is built
    (:func:`.surplus.correction`, from the cells around it) and added to its values
    (:func:`.coords.shift_smooth_row`), but not with ``span_given``.
    The point's burst coordinate is ``eta = burst / cap`` over the line's burst cap
    (:func:`.coords.burst_cap`, smooth above the grid's largest burst pressure).
    ``lines``: :func:`.coords.lines_log_bounce` of every (R, S, k, eta) line,
    :func:`.per_line.mixed_blocks` and :func:`.per_line.xi_stencils` of the xi nodes.
    With ``per_line`` a point whose stencil mixes kinds of line is read line by line
    (:func:`.per_line._per_line`).
    Not with ``span_given`` (the inversion's plane): its points are placed on the xi
    nodes of the bounce line interpolated to their row and read in that common xi, a
    coarser read on mixed stencils, whose answers the inversion confirms by direct
    solves. ``skip_rough``: leave points in rough cells NaN (they will be solved).
    Codes as :class:`Source`. ``log_qb`` receives log Q of the bounce line at each
    point's (R, S, k, burst) (NaN if none). ``k_map``: as :func:`_interp_range`, for the
    landed side only (the burst threshold and the bounce line are interpolated in k
    itself: :data:`.coords.K_LOAD`). ``log_sk`` says whether the S and k columns
    of ``U`` are logarithms; ``log_q_span`` holds log Q of the table's smallest and
    largest orifices. With ``span_given`` the first column of ``U`` is not log Q but
    the fraction, in log Q, of the way from the line's bounce line (or the table's
    smallest Q where that is larger) to the table's largest Q: the landed-side
    coordinate ``xi`` where the bounce line lies inside the table, so that points can
    be placed on the nodes of xi without knowing the line beforehand (``log_qb`` then
    gives it).
    """
    nq = out.shape[1]
    scratch = _scratch()
    lo = scratch[3]
    V = np.empty((1, 5))
    o1 = np.empty((1, 1))
    s1 = np.empty(1, dtype=np.int8)
    plain_k = np.zeros_like(k_map)  # the burst threshold and bounce line: k itself
    # the landed stage runs once over the points that reach it, after the loop: one
    # call instead of one a point (measured on the inversion's plane of 290 points:
    # 275 -> 190 us, the same numbers)
    n = p1 - p0
    VL = np.empty((n, 5))
    at = np.empty(n, dtype=np.int64)
    codes = np.empty(n, dtype=np.int8)
    rough_at = np.empty(n, dtype=np.bool_)
    N_burst_at = np.empty(n)
    corr_at = np.zeros((n, nq))
    corrected_at = np.zeros(n, dtype=np.bool_)
    corr = np.zeros(nq)
    work = work_arrays()
    m = 0
    line_code, line_beyond, bounce_ok, line_lqb, N_burst = 0, True, False, np.nan, 0.0
    for p in range(p0, p1):
        # the first two stages depend on the point's line (R, S, k, burst) alone: done
        # again only where it differs from the previous point's (a chart's row, a plane)
        new_line = p == p0
        for j in range(1, 5):
            new_line = new_line or U[p, j] != U[p - 1, j]
        if new_line:
            for j in range(5):
                V[0, j] = U[p, j]
            V[0, 0] = 0.0
            V[0, 4] = 0.0
            _interp_range(bt[0], bt[1], bt[2], V, o1, s1, 0, 1, scratch, plain_k)
            line_code = s1[0]
            cap = burst_cap(math.exp(o1[0, 0]), b_max)
            eta = eta_of(U[p, 4], cap)
            line_beyond = line_code == _INVALID or not (eta <= 1.0 + 1e-12)  # never bursts
            bounce_ok = False
            if not line_beyond:
                V[0, 4] = min(max(eta, 0.0), 1.0)
                _interp_range(qb[0], qb[1], qb[2], V, o1, s1, 0, 1, scratch, plain_k)
                line_code = max(line_code, s1[0])
                bounce_ok = s1[0] != _INVALID
                line_lqb = o1[0, 0]
                line_beyond = not bounce_ok
            S = math.exp(U[p, 2]) if log_sk[0] else U[p, 2]
            k = math.exp(U[p, 3]) if log_sk[1] else U[p, 3]
            N_burst = retardation(burst_pressure_ratio(U[p, 4]), S, k)
        log_qb[p] = line_lqb if bounce_ok else np.nan
        beyond = line_beyond
        xi = 0.0
        if not beyond:
            if not span_given:
                xi = xi_of(U[p, 0], line_lqb, log_q_span[1])
            elif line_lqb < log_q_span[0]:  # the span starts at the table's smallest Q
                log_q = log_q_of(U[p, 0], log_q_span[0], log_q_span[1])
                xi = xi_of(log_q, line_lqb, log_q_span[1])
            else:
                xi = U[p, 0]
            beyond = not (xi >= 0.0)  # NaN: no landing on the line
        if beyond:
            for q in range(nq):
                out[p, q] = np.nan
            source[p] = _BOUNCES
            continue
        V[0, 0] = min(max(xi, 0.0), 1.0)
        # the point's cell of the landed-side table, and its checked grade
        for ax in range(5):
            nd = land[2][ax]
            lo[ax] = 0 if nd.shape[0] == 1 else _interval(V[0, ax], nd)
        rough = rough_grade(grade[lo[0], lo[1], lo[2], lo[3], lo[4]])
        if rough and skip_rough:  # to be solved directly: no need to interpolate
            for q in range(nq):
                out[p, q] = np.nan
            source[p] = _ROUGH
            continue
        # not on the inversion's plane: its margins were measured on the interpolation
        # alone, and the surplus lost one of 250 random truths' own answers there
        corrected = not span_given and correction(surplus, land[2], lo, V[0], work, corr)
        if (
            per_line
            and not span_given
            and _per_line(land[0], land[2], lines, U[p, 0], log_q_span, V, scratch, k_map)
        ):
            from_smooth_row(scratch[4], N_burst, out, p)
            if corrected:
                shift_smooth_row(out, p, corr, N_burst)
            source[p] = _ROUGH if rough else max(line_code, _CUBIC)
            continue
        for j in range(5):
            VL[m, j] = V[0, j]
        corrected_at[m] = corrected
        for q in range(nq):
            corr_at[m, q] = corr[q]
        at[m], codes[m], rough_at[m], N_burst_at[m] = p, line_code, rough, N_burst
        m += 1
    o4 = np.empty((m, nq))
    s4 = np.empty(m, dtype=np.int8)
    _interp_range(land[0], land[1], land[2], VL, o4, s4, 0, m, scratch, k_map)
    for i in range(m):
        p = at[i]
        if s4[i] == _INVALID:
            for q in range(nq):
                out[p, q] = np.nan
            source[p] = _BOUNCES
        else:
            from_smooth_row(o4[i], N_burst_at[i], out, p)
            if corrected_at[i]:
                shift_smooth_row(out, p, corr_at[i], N_burst_at[i])
            source[p] = _ROUGH if rough_at[i] else max(codes[i], s4[i])


#: Points per thread chunk of a parallel lookup; below two chunks one thread is used.
_CHUNK = 4096


@serialised  # one parallel region at a time (core.threads)
@njit(cache=True, parallel=True)
def _pipeline_parallel(
    bt_v, bt_ok, b0, b1, b2, b3, b4,
    qb_v, qb_ok, q0, q1, q2, q3, q4,
    la_v, la_ok, l0, l1, l2, l3, l4, grade, surplus, lines_lqb, mixed, xi_index, xi_inv,
    skip_rough, per_line,
    b_max, log_q_span, log_sk, k_map, span_given, U, out, source, log_qb,
):  # fmt: skip
    # arrays one by one: numba's parallel loops take no nested tuples of arrays
    n = U.shape[0]
    n_chunks = (n + _CHUNK - 1) // _CHUNK
    for c in prange(n_chunks):
        _pipeline_range(
            (bt_v, bt_ok, (b0, b1, b2, b3, b4)),
            (qb_v, qb_ok, (q0, q1, q2, q3, q4)),
            (la_v, la_ok, (l0, l1, l2, l3, l4)),
            grade, surplus, (lines_lqb, mixed, xi_index, xi_inv), skip_rough, per_line, b_max,
            log_q_span, log_sk, k_map, span_given, U, out, source, log_qb, c * _CHUNK,
            min(n, (c + 1) * _CHUNK),
        )  # fmt: skip


@serialised  # one parallel region at a time (core.threads)
@njit(cache=True, parallel=True)
def _stage_parallel(values, ok, n0, n1, n2, n3, n4, U, out, source):
    """One interpolation stage at many points, over numba's threads (the burst
    threshold or the bounce line: in k itself)."""
    n = U.shape[0]
    for c in prange((n + _CHUNK - 1) // _CHUNK):
        _interp_range(
            values, ok, (n0, n1, n2, n3, n4), U, out, source, c * _CHUNK,
            min(n, (c + 1) * _CHUNK), _scratch(), np.zeros(2),
        )  # fmt: skip
