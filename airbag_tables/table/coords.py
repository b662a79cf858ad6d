"""The lookup's coordinates, both ways: one place for each map.

* The packed quantities and their interpolation coordinates: N, sigma, T1, E_res <->
  log(N + 1), sigma^2, log(T1), E_res (:func:`to_smooth`, :func:`from_smooth_row`,
  :func:`from_smooth`, :func:`shift_smooth_row`).
* An axis value and its coordinate: log for log-scaled axes (:func:`axis_coordinate`);
  along k on the landed side, the interpolation weights are those of ``log(1 + c k)``,
  ``c = K_LOAD / S`` (:func:`k_stretch`).
* The landed-side orifice coordinate ``xi = log(Q/Q_b) / log(Q_max/Q_b)`` of the bounce
  line ``Q_b``, and back (:func:`xi_of`, :func:`log_q_of`).
* The burst coordinate ``eta = burst / cap`` of the burst threshold ``b*``, the cap
  ``b*`` up to the grid's largest burst pressure ``b_max`` and bending smoothly above
  it, and back (:func:`burst_cap`, :func:`burst_caps`, :func:`eta_of`, :func:`burst_of`,
  and :func:`line_bursts`, the build's form).

The maps use only +, -, *, /, min and sqrt (rounded exactly), so the compiled forms
(called from the lookup kernels) and the same functions called on numpy arrays give the
same bits; the cap is one compiled scalar function, which :func:`burst_caps` applies to
arrays.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

#: Quantities returned by a lookup, in the order of the packed value array (four: the
#: interpolation sums them in four registers).
LOOKUP_VARS: tuple[str, ...] = ("N", "sigma", "T1", "residual_energy")


def to_smooth(v: np.ndarray) -> np.ndarray:
    """Interpolation coordinates of the packed quantities: log(N + 1), sigma^2, log(T1), E_res.

    N + 1 (the peak gauge pressure times S) and T1 are positive and vary roughly as
    powers of Q, R and S, so their logarithms are closer to linear in log Q, log R,
    log S; measured, this halves the lookup error in N and T1 (benchmarks/). sigma is
    interpolated as sigma^2, the impact kinetic energy, which stays smooth where a load
    comes to rest just at the ground (there sigma goes as a square root).

    Parameters
    ----------
    v : ndarray, shape (..., 4)
        N [g], sigma, T1, E_res [-].

    Returns
    -------
    ndarray, shape (..., 4)
    """
    out = v.copy()
    with np.errstate(invalid="ignore", divide="ignore"):
        out[..., 0] = np.log(v[..., 0] + 1.0)
        out[..., 1] = v[..., 1] ** 2
        out[..., 2] = np.log(v[..., 2])
    return out


@njit(cache=True)
def from_smooth_row(u, N_burst, out, p):
    """Inverse of :func:`to_smooth` for one packed row ``u``, written to ``out[p]``.

    The peak retardation is at least the retardation at the instant the patch bursts,
    ``N_burst`` [g], which is known exactly: where that branch is the peak, ``N`` has a
    kink along the burst coordinate that interpolation rounds off from below, and the
    exact branch restores it (measured: the 99th percentile of the N error falls by a
    fifth). Pass ``-inf`` for the plain inverse.
    """
    for q in range(out.shape[1]):
        out[p, q] = u[q]
    out[p, 0] = max(math.exp(u[0]) - 1.0, N_burst)
    out[p, 1] = math.sqrt(max(u[1], 0.0))
    out[p, 2] = math.exp(u[2])


@njit(cache=True)
def shift_smooth_row(out, p, du, N_burst):
    """Move the row ``out[p]`` (N, sigma, T1, E_res) by ``du`` in the interpolation
    coordinates of :func:`to_smooth`, N kept at least ``N_burst`` [g].

    The lookup adds the cell check's surplus (:mod:`.surplus`) this way, to the values
    it returns: at a check point the result is then the direct solve's.
    """
    out[p, 0] = max(math.exp(math.log(out[p, 0] + 1.0) + du[0]) - 1.0, N_burst)
    out[p, 1] = math.sqrt(max(out[p, 1] * out[p, 1] + du[1], 0.0))
    out[p, 2] = out[p, 2] * math.exp(du[2])
    for q in range(3, out.shape[1]):
        out[p, q] += du[q]


@njit(cache=True)
def _from_smooth_rows(u, out):
    for p in range(u.shape[0]):
        from_smooth_row(u[p], -np.inf, out, p)


def from_smooth(u: np.ndarray) -> np.ndarray:
    """Inverse of :func:`to_smooth` for packed rows of any shape (..., 4).

    Parameters
    ----------
    u : ndarray, shape (..., 4)
        log(N + 1), sigma^2, log(T1), E_res.

    Returns
    -------
    ndarray, shape (..., 4), float64
        N [g], sigma, T1, E_res [-].
    """
    flat = np.ascontiguousarray(u, dtype=np.float64).reshape(-1, u.shape[-1])
    out = np.empty_like(flat)
    _from_smooth_rows(flat, out)
    return out.reshape(u.shape)


def landed_values(arrays: Mapping[str, Any], key: Any) -> np.ndarray:
    """The landed-side table at ``key`` (an index into its (xi, R, S_line, k, eta)
    arrays), packed: N, sigma, T1, E_res along a last axis."""
    return np.stack(
        [np.asarray(arrays[f"{v}_landed"][key], dtype=np.float64) for v in LOOKUP_VARS], axis=-1
    )


def axis_coordinate(grid: Any, name: str, x: np.ndarray) -> np.ndarray:
    """The lookup's coordinate of axis ``name``: ``log x`` on a log axis, else ``x``."""
    return np.log(x) if grid.axis(name).scale == "log" else np.asarray(x, dtype=np.float64)


#: The lookup's interpolation coordinate along the fabric's extensibility k on the
#: landed side is ``log(1 + c k)`` with ``c = K_LOAD / S`` (:func:`k_stretch`). The fabric law
#: ``g(P) = 1 + k (P - 1)`` (SPEC section 8, eqs. 1g, 2g) acts through ``k (P - 1)``, and
#: the bag's gauge pressure at the peak goes as ``(N + 1) / S``: where a heavy load
#: (small S) bottoms at several atmospheres gauge, N falls steeply over the first
#: tenth of k and a cubic in k itself rings. Measured along k on the table's five k
#: nodes (1,085 random one-stroke landings with 3-25 g, interpolated in k alone), N p99
#: by kind of line: every orifice lands 2.20 -> 0.32 %, a bounce line 0.15 -> 0.15 %,
#: mixed 1.39 -> 0.43 %. In the lookup (4,000 random landings, table only, with the
#: per-line read, every stage stretched): N p99 2.12 -> 1.47 %; K_LOAD 24, 32, 64:
#: 1.52, 1.51, 1.61 %; ``c`` going as S^-0.5, S^-1.4 or S^-2 instead of 1/S: no better
#: (1.48-1.60 %). The burst threshold and bounce line stay in k itself (then 1.62 %):
#: stretched there too, 40 of 2,000 random useful bags were flagged beyond the bounce
#: line instead of 27.
K_LOAD: float = 48.0


def k_map_of(grid: Any) -> np.ndarray:
    """``[K_LOAD, 1 if S is log-scaled]`` for :func:`k_stretch`, or zeros (plain k)
    where the grid's k axis is log-scaled or has one node."""
    k, s = grid.axis("k"), grid.axis("S")
    if k.scale == "log" or len(grid.line_k) < 2:
        return np.zeros(2)
    return np.array([K_LOAD, 1.0 if s.scale == "log" else 0.0])


@njit(cache=True)
def k_stretch(s_coord, k_map):
    """``c = K_LOAD / S`` [-] of a point's k coordinate ``log(1 + c k)`` (0: plain k),
    from its S coordinate ``s_coord`` (log S on a log-scaled S axis) and
    :func:`k_map_of`."""
    if k_map[0] == 0.0:
        return 0.0
    S = math.exp(s_coord) if k_map[1] != 0.0 else s_coord
    return k_map[0] / S


def every_orifice_lands(q_bounce: np.ndarray, q_min: float) -> np.ndarray:
    """Lines on which every orifice of the table lands in one stroke: their bounce line
    search stopped at the table's smallest Q (``Q_bounce`` is ``q_min`` there).

    Parameters
    ----------
    q_bounce : ndarray
        ``Q_bounce`` of each (R, S_line, k, eta) line [-] (NaN: no landing).
    q_min : float
        The table's smallest Q [-].

    Returns
    -------
    ndarray of bool
    """
    with np.errstate(invalid="ignore"):
        return np.asarray(q_bounce) <= q_min * (1.0 + 1e-9)


def lines_log_bounce(q_bounce: np.ndarray, q_min: float) -> np.ndarray:
    """log Q of each line's bounce line as the per-line read takes it: exactly
    ``log(q_min)`` on the lines of :func:`every_orifice_lands` (so that one comparison
    tells the kinds apart), NaN on lines with no landing.

    Parameters
    ----------
    q_bounce : ndarray
        ``Q_bounce`` of each (R, S_line, k, eta) line [-].
    q_min : float
        The table's smallest Q [-].

    Returns
    -------
    ndarray of float64, contiguous
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        lqb = np.log(np.asarray(q_bounce, dtype=np.float64))
    floor = every_orifice_lands(q_bounce, q_min)
    return np.ascontiguousarray(np.where(floor, math.log(q_min), lqb))


@njit(cache=True)
def xi_of(log_q, log_qb, log_q_max):
    """Landed-side coordinate ``xi = log(Q/Q_b) / log(Q_max/Q_b)`` [-] of ``log Q``."""
    return (log_q - log_qb) / (log_q_max - log_qb)


@njit(cache=True)
def log_q_of(xi, log_qb, log_q_max):
    """``log Q`` at landed-side coordinate ``xi``: the inverse of :func:`xi_of`."""
    return log_qb + xi * (log_q_max - log_qb)


#: Width of the burst cap's bend above ``b_max``, as a fraction of ``b_max``
#: (:func:`burst_cap`): the cap rises from ``b_max`` towards ``(1 + CAP_BEND) b_max``.
#: The table's neighbouring (R, S_line, k) nodes differ by 6-13 % in ``b*`` where it
#: passes 10 psi (the default grid's ``b_max``), so the bend spans a few of them.
CAP_BEND: float = 0.25


@njit(cache=True)
def burst_cap(threshold_psi, b_max):
    """The burst pressure at ``eta = 1`` [psi] on a line whose burst threshold is ``b*``.

    ``b*`` itself up to ``b_max`` (the burst threshold, above which the patch never
    bursts, must lie at ``eta = 1``); above it the cap bends away from ``b*`` and tends
    to ``(1 + CAP_BEND) b_max``: with ``x = b*/b_max`` and ``u = (x - 1) / CAP_BEND``,
    ``cap / b_max = 1 + CAP_BEND u / sqrt(1 + u^2)``. So ``min(b*, b_max) <= cap <= b*``:
    ``eta`` in [0, 1] covers every burst pressure of the table below the threshold,
    and the cap has continuous first and second derivatives in ``b*``.

    Why smooth: the cap was ``min(b*, b_max)``, whose kink where ``b*`` passes ``b_max``
    made ``burst = eta * cap`` at a fixed ``eta``, and with it T1 and N, kink across the
    (R, S, k) lines there; a cubic across the kink rang. Measured (3,000 random useful
    bags, table alone): where 8 <= b* < 12.5 psi, 9.1 % of them were off by more than
    the tolerance (T1 p99 0.026), 0 % with the smooth cap (docs/measurements.md,
    "Lookup accuracy and speed").

    Parameters
    ----------
    threshold_psi : float
        The line's burst threshold ``b*`` [psi].
    b_max : float
        The grid's largest burst pressure [psi]; 0 for a grid without a patch (the cap
        is then 0).

    Returns
    -------
    float
        The cap [psi]; a scalar (many lines: :func:`burst_caps`).
    """
    if not b_max > 0.0:
        return 0.0
    x = threshold_psi / b_max
    if x <= 1.0:
        return threshold_psi
    u = (x - 1.0) / CAP_BEND
    bend = 1.0 if u > 1e150 else u / math.sqrt(1.0 + u * u)
    return (1.0 + CAP_BEND * bend) * b_max


@njit(cache=True)
def _burst_caps(threshold_psi, b_max, out):
    for i in range(threshold_psi.size):
        out[i] = burst_cap(threshold_psi[i], b_max)


def burst_caps(threshold_psi: np.ndarray, b_max: float) -> np.ndarray:
    """:func:`burst_cap` of many lines [psi]: the same compiled arithmetic, the same bits.

    Parameters
    ----------
    threshold_psi : array_like
        Burst thresholds ``b*`` [psi].
    b_max : float
        The grid's largest burst pressure [psi].

    Returns
    -------
    ndarray of float64, the shape of ``threshold_psi``
    """
    t = np.asarray(threshold_psi, dtype=np.float64)
    out = np.empty(t.size)
    _burst_caps(np.ascontiguousarray(t.ravel()), float(b_max), out)
    return out.reshape(t.shape)


@njit(cache=True)
def eta_of(burst_psi, cap):
    """Burst coordinate ``eta = burst / cap`` [-] (0 for no patch; :func:`burst_cap`)."""
    return burst_psi / cap if burst_psi > 0.0 and cap > 0.0 else 0.0


@njit(cache=True)
def burst_of(eta, cap):
    """Burst pressure [psi] at burst coordinate ``eta``: the inverse of :func:`eta_of`."""
    return eta * cap


def line_bursts(eta_b_max: np.ndarray, threshold_psi: np.ndarray, b_max: float) -> np.ndarray:
    """Burst pressures [psi] of the build's lines: ``eta * cap`` (:func:`burst_cap`).

    Written as ``(eta b_max) (cap / b_max)`` from the grid's line points, ``eta b_max``
    (:func:`burst_of` may round differently in the last bit).

    Parameters
    ----------
    eta_b_max : ndarray
        ``eta * b_max`` of each line (the grid's line points) [psi].
    threshold_psi : ndarray
        Burst threshold ``b*`` at each line's (R, S_line, k) [psi].
    b_max : float
        The grid's largest burst pressure [psi].

    Returns
    -------
    ndarray
    """
    scale = burst_caps(threshold_psi, b_max) / b_max if b_max > 0 else 1.0
    return eta_b_max * scale
