"""The check points' correction of the landed-side table (a hierarchical surplus).

The build's cell check (:mod:`.check`) solves every landed-side cell a lookup reads at
its midpoint, in the lookup's own coordinates (xi, log R, log S, k, eta), and a cell
on the k = 0 or no-patch face also at that face's midpoint (and at their common edge's).
Besides grading the cell, each of those solves gives the interpolation's error there,
its *surplus* ``s = u(solve) - u(table)`` in the interpolation coordinates
``u = log(N + 1), sigma^2, log(T1), E_res`` (:func:`.coords.to_smooth`) of the values
the table returns. The lookup adds a correction built from them to those values
(:func:`.coords.shift_smooth_row`).

The interpolation error is close to a sum of one bubble ``b(t) = 4 t (1 - t)`` per axis,
``t`` the point's place in its cell along that axis (the bubble is 1 at the cell's
middle, ``t = 0.5``, and 0 at its nodes). So each cell's surplus is split into a share
per axis (the forms below; :func:`_add_cell` applies them):

* a cell with its midpoint alone: a fifth of ``s_mid`` to each axis (which axis
  carries how much is not known);
* a cell on the k = 0 face: the face's surplus ``s_k`` is the error of the other four
  axes (a quarter each), ``s_mid - s_k`` the error along k; the same with eta on the
  no-patch face;
* a cell on both, with the edge's surplus ``s_e``: a third of ``s_e`` to xi, R and S,
  ``s_eta_face - s_e`` to k, ``s_k_face - s_e`` to eta, and the rest,
  ``s_mid - s_k - s_eta + s_e``, to the product ``b_k b_eta``.

The correction is the sum over the axes of ``b(t_ax) A_ax``, where ``A_ax`` is the
axis's share interpolated multilinearly between the middles of the cells around the
point (a cell without a surplus counts as 0). So:

* at every check point of a cell whose check points all have a surplus, the lookup
  returns the check's direct solve (to the surplus's stored precision); where one of
  them has none (no landing there), the forms fall back to the others;
* at the table's nodes (all five coordinates on nodes) every bubble is 0 and the
  correction too; on a node of fewer axes it is not (the other axes' shares remain);
* the correction is continuous: across a cell face the shares are continuous and the
  bubble of the axis crossed is 0. (Each cell's own shares applied in that cell
  alone stepped across the faces; what was measured, and the figures of the
  correction: docs/measurements.md, "Lookup accuracy and speed".)

The stored array, ``lookup_surplus``, is over (xi_cell, R_cell, S_line_cell, k_check,
eta_check, quantity): ``k_check`` 0 is the k = 0 face and ``1 + i`` the midpoint of k
cell ``i`` (the same along eta), NaN where the check has no landing to compare.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .coords import LOOKUP_VARS, to_smooth
from .schema import SURPLUS_QUANTITIES
from .stencil import _ETA_AXIS, _K_AXIS

assert len(SURPLUS_QUANTITIES) == len(LOOKUP_VARS)  # the file's labels, one a quantity

#: Significant bits of the stored surplus (float32 keeps 24): a correction needs few
#: digits, and rounded ones compress (measured on the default table: 19.2 MB at full
#: precision, 12.1 MB at 14 bits, the surplus moved by at most 6.1e-5 of itself).
SURPLUS_BITS: int = 14
#: Axes of the landed-side table that have a face check point at their first node (k
#: and eta: :data:`.check.FACE_AXES`), in the order of ``lookup_surplus``'s check dims.
_K, _ETA = _K_AXIS, _ETA_AXIS


def surplus_shape(cell_shape: tuple[int, ...]) -> tuple[int, ...]:
    """Shape of ``lookup_surplus`` for a landed side of ``cell_shape`` (xi, R, S_line, k,
    eta cells): the check points along k and eta, the face and each cell's midpoint."""
    return (*cell_shape[:3], cell_shape[3] + 1, cell_shape[4] + 1, len(LOOKUP_VARS))


def check_indices(cells: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, ...]:
    """Where each check point's surplus goes in ``lookup_surplus``.

    Parameters
    ----------
    cells : ndarray of int64, shape (m, 5)
        The check points' cells (:func:`.check.cell_midpoints`).
    faces : ndarray of bool, shape (m, 2)
        Whether each lies on its cell's first-node face along k and along eta
        (:func:`.check.cell_midpoints`).

    Returns
    -------
    tuple of ndarray
        Indices along (xi_cell, R_cell, S_line_cell, k_check, eta_check).
    """
    k_check = np.where(faces[:, 0], 0, cells[:, _K] + 1)
    eta_check = np.where(faces[:, 1], 0, cells[:, _ETA] + 1)
    return cells[:, 0], cells[:, 1], cells[:, 2], k_check, eta_check


def surplus_array(
    cell_shape: tuple[int, ...],
    cells: np.ndarray,
    faces: np.ndarray,
    usable: np.ndarray,
    exact: np.ndarray,
    table: np.ndarray,
) -> np.ndarray:
    """``lookup_surplus`` from the check's direct solves and the table's plain lookups.

    Parameters
    ----------
    cell_shape : tuple of int
        The landed-side table's cells (xi, R, S_line, k, eta).
    cells, faces : ndarray
        As :func:`.check.cell_midpoints` returns them.
    usable : ndarray of int
        The check points where both the solve and the table give a one-stroke landing.
    exact, table : ndarray, shape (len(usable), 4)
        N [g], sigma, T1, E_res [-] there, solved and looked up without a surplus.

    Returns
    -------
    ndarray of float32, shape (xi_cell, R_cell, S_line_cell, k_cell + 1, eta_cell + 1, 4)
        Surplus in log(N + 1), sigma^2, log(T1), E_res; NaN where not measured.
    """
    out = np.full(surplus_shape(cell_shape), np.nan, np.float32)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = to_smooth(np.asarray(exact, dtype=np.float64)) - to_smooth(
            np.asarray(table, dtype=np.float64)
        )
    s[~np.isfinite(s).all(axis=-1)] = np.nan
    at = tuple(i[usable] for i in check_indices(cells, faces))
    out[at] = _rounded(s.astype(np.float32), SURPLUS_BITS)
    return out


def _rounded(x: np.ndarray, bits: int) -> np.ndarray:
    """float32 ``x`` rounded to ``bits`` significant bits (to nearest; NaN kept)."""
    drop = 24 - bits
    u = x.view(np.uint32)
    r = ((u + np.uint32(1 << (drop - 1))) & np.uint32((0xFFFFFFFF >> drop) << drop)).view(
        np.float32
    )
    return np.where(np.isnan(x), x, r)


@njit(cache=True)
def _bubble_sums(beta, active):
    """What the axes that share a cell's ``rest`` (module doc) carry, summed over them:
    the mean bubble of the active axes, of those but k, of those but eta, and of those
    but k and eta (0 where none is left)."""
    total, n = 0.0, 0
    for ax in range(5):
        if active[ax]:
            total += beta[ax]
            n += 1
    nk = n - (1 if active[_K] else 0)
    ne = n - (1 if active[_ETA] else 0)
    nke = nk - (1 if active[_ETA] else 0)
    bk, be = beta[_K], beta[_ETA]
    return (
        total / n if n > 0 else 0.0,
        (total - bk) / nk if nk > 0 else 0.0,
        (total - be) / ne if ne > 0 else 0.0,
        (total - bk - be) / nke if nke > 0 else 0.0,
    )


@njit(cache=True)
def _add_cell(cell, kc, ec, w, beta, g, corr):
    """Add weight ``w`` times cell ``cell``'s part of the correction to ``corr``: the
    sum over the axes of its shares (module doc) times the point's bubbles ``beta``,
    gathered as one coefficient per stored check point (``g``: :func:`_bubble_sums`).
    ``cell`` is the cell's ``lookup_surplus[i0, i1, i2]`` (check dims and quantity).
    False where the cell has no surplus."""
    k_face = kc == 0 and not math.isnan(cell[0, ec + 1, 0])
    e_face = ec == 0 and not math.isnan(cell[kc + 1, 0, 0])
    both = k_face and e_face and not math.isnan(cell[0, 0, 0])
    if k_face and e_face and not both:
        e_face = False  # both faces but no edge: the k face alone
    have_mid = not math.isnan(cell[kc + 1, ec + 1, 0])
    if not (have_mid or k_face or e_face):
        return False
    bk, be = beta[_K], beta[_ETA]
    g_all, g_k, g_e, g_ke = g
    # the coefficients of the midpoint's surplus m, the faces' fk and fe and the edge's
    # e; without a midpoint, m is what the faces predict (fk + fe - e, or fk, or fe)
    a_m = a_k = a_e = a_x = 0.0
    if both:  # (fe - e) b_k + (fk - e) b_eta + (m - fk - fe + e) b_k b_eta + e g_ke
        a_m, a_k, a_e = w * bk * be, w * (be - bk * be), w * (bk - bk * be)
        a_x = w * (g_ke - bk - be + bk * be)
        if not have_mid:
            a_k, a_e, a_x, a_m = a_k + a_m, a_e + a_m, a_x - a_m, 0.0
    elif k_face:  # (m - fk) b_k + fk g_k
        a_m, a_k = (w * bk, w * (g_k - bk)) if have_mid else (0.0, w * g_k)
    elif e_face:  # (m - fe) b_eta + fe g_e
        a_m, a_e = (w * be, w * (g_e - be)) if have_mid else (0.0, w * g_e)
    else:  # m g_all
        a_m = w * g_all
    for q in range(corr.shape[0]):
        v = 0.0
        if have_mid:
            v += a_m * cell[kc + 1, ec + 1, q]
        if k_face:
            v += a_k * cell[0, ec + 1, q]
        if e_face:
            v += a_e * cell[kc + 1, 0, q]
        if both:
            v += a_x * cell[0, 0, q]
        corr[q] += v
    return True


@njit(cache=True)
def correction(sur, nodes, lo, V, work, corr):
    """The correction of the point ``V`` (lookup coordinates) in its cell ``lo``, to
    ``corr`` (the module's sum of bubbles times shares interpolated between the cells'
    middles). ``sur``: ``lookup_surplus`` (a table without one has a first axis of
    length 0); ``nodes``: the landed side's axis nodes; ``work``: :func:`work_arrays`.
    Returns False (``corr`` zero) where no cell of the point's neighbourhood has a
    surplus.

    Each of the 32 cells around the point adds its weight times the sum of its shares
    times the point's bubbles (:func:`_add_cell`); the same sum as interpolating each
    share and then summing (measured over 6,000 bags: N, sigma, T1 equal to 2.3e-16
    relative; the correction's part of a lookup 2.4-2.6 -> 1.4-1.6 us;
    docs/measurements.md).
    """
    if sur.shape[0] == 0:
        return False
    beta, low, w_low, active, c = work
    n_cells = sur.shape[:3]
    for ax in range(5):
        nd = nodes[ax]
        active[ax] = nd.shape[0] > 1
        if not active[ax]:
            beta[ax], low[ax], w_low[ax] = 0.0, 0, 1.0
            continue
        t = (V[ax] - nd[lo[ax]]) / (nd[lo[ax] + 1] - nd[lo[ax]])
        t = min(max(t, 0.0), 1.0)
        beta[ax] = 4.0 * t * (1.0 - t)
        # the two cells whose middles bracket the point along this axis
        if t < 0.5:
            low[ax], w_low[ax] = lo[ax] - 1, 0.5 - t
        else:
            low[ax], w_low[ax] = lo[ax], 1.5 - t
    g = _bubble_sums(beta, active)
    corr[:] = 0.0
    found = False
    for corner in range(32):
        w = 1.0
        for ax in range(5):
            up = (corner >> ax) & 1
            if up and not active[ax]:
                w = 0.0
                break
            w *= 1.0 - w_low[ax] if up else w_low[ax]
            n = n_cells[ax] if ax < 3 else sur.shape[ax] - 1
            c[ax] = min(max(low[ax] + up, 0), n - 1)
        if w == 0.0:
            continue
        if _add_cell(sur[c[0], c[1], c[2]], c[3], c[4], w, beta, g, corr):
            found = True
    return found


@njit(cache=True)
def work_arrays():
    """Work arrays of :func:`correction` (per axis: bubbles, cells, weights, ...)."""
    return (
        np.empty(5),
        np.empty(5, dtype=np.int64),
        np.empty(5),
        np.empty(5, dtype=np.bool_),
        np.empty(5, dtype=np.int64),
    )
