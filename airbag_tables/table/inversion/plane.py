"""Inverse design: plane."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numba import njit

from ...core.model import burst_pressure_ratio, retardation
from ...solver import Solution, Status
from ...solver.trusted import bag_solver, solve_many_trusted
from ..coords import axis_coordinate, log_q_of
from ..grid import AXES
from ..interpolation import Source
from .results import _XI_STEP

if TYPE_CHECKING:
    from ..lookup import Tables


#: A row's side of the contour (plane._row_crossings).
_IN, _LEFT, _RIGHT, _NONE = 0, 1, 2, 3
# the Source codes as plain integers, for the compiled loops
_LINEAR, _ROUGH, _INVALID = int(Source.LINEAR), int(Source.ROUGH), int(Source.INVALID)


@dataclass(frozen=True)
class _Bag:
    S: float
    k: float
    burst_psi: float

    def solve(self, lq: float, lr: float) -> Solution:
        return self._solver(math.exp(lq), math.exp(lr))

    @functools.cached_property
    def _solver(self) -> Callable[[float, float], Solution]:
        # the bag's own unchecked solver (found once: the inner loops make hundreds of
        # calls); a cached_property writes the instance's dict, which a frozen
        # dataclass allows
        return bag_solver(self.S, self.k, self.burst_psi)

    def solve_many(self, lq: np.ndarray, lr: np.ndarray) -> Any:
        return solve_many_trusted(np.exp(lq), np.exp(lr), self.S, self.k, self.burst_psi)

    @property
    def N_burst(self) -> float:
        """Retardation at the patch burst, a floor on N [g] (-1 for no patch)."""
        if self.burst_psi == 0.0:
            return -1.0
        return float(retardation(burst_pressure_ratio(self.burst_psi), self.S, self.k))

    def where(self) -> str:
        return f"at S = {self.S:g}, k = {self.k:g}, burst = {self.burst_psi:g} psi"


def _one_stroke(s: Solution) -> bool:
    return s.status == Status.LANDED


@dataclass(frozen=True)
class _Plane:
    """The table on the landed side of one (S, k, burst) plane.

    Rows are the table's R nodes; along each row the samples run from the table's
    bounce line, or its smallest Q where that is larger (``xi = 0``), to its largest Q
    (``xi = 1``), on every :data:`_XI_STEP`-th node of the table's xi. Values are table-only
    lookups, NaN where the table has none; ``rough`` marks the samples in cells whose
    checked error is above half the lookup tolerance (or interpolated linearly).
    """

    R: np.ndarray  # (m,): the table's R nodes
    lr: np.ndarray  # (m,): their logarithms
    xi: np.ndarray  # (m, n): each sample's fraction of its row's span (_table_only)
    lq: np.ndarray  # (m, n)
    N: np.ndarray
    sigma: np.ndarray
    T1: np.ndarray
    rough: np.ndarray
    lq_range: tuple[float, float]
    lr_range: tuple[float, float]
    lookup: Any  # the table-only lookup at (xi, R) arrays on this plane: _table_only


@dataclass(frozen=True)
class _Frame:
    """What every plane of a table shares: its R rows, the samples' xi along them,
    the first two columns of their lookup's points (:func:`_points`), the Q range."""

    R: np.ndarray
    lr: np.ndarray
    xi: np.ndarray  # (m, n)
    U: np.ndarray  # (m * n, 5): xi and R's axis coordinate filled
    lq_range: tuple[float, float]
    lr_range: tuple[float, float]


@functools.lru_cache(maxsize=4)
def _frame(tables: Tables) -> _Frame:
    R = tables.grid.axis("R").array
    xi = np.asarray(tables.grid.xi)[::_XI_STEP]
    if xi[-1] != 1.0:
        xi = np.append(xi, 1.0)
    # just inside the bounce line: Q_b itself can round to its far side in the lookup
    xi[0] = 1e-9
    xi = np.ascontiguousarray(np.broadcast_to(xi, (R.size, xi.size)))
    U = _points(tables, xi, np.broadcast_to(R[:, None], xi.shape))
    lr = np.log(R)
    for a in (R, lr, xi, U):  # shared by every plane of the table
        a.flags.writeable = False
    q_lo, q_hi = tables.range("Q")
    lr_range = (math.log(R[0]), math.log(R[-1]))
    return _Frame(R, lr, xi, U, (math.log(q_lo), math.log(q_hi)), lr_range)


@functools.lru_cache(maxsize=64)
def _plane(tables: Tables, S: float, k: float, burst_psi: float) -> _Plane:
    f = _frame(tables)
    U = f.U.copy()
    out, source, log_qb = _table_only_at(tables, U, f.xi.shape, S, k, burst_psi)
    q_lo, q_hi = f.lq_range
    lq, values, rough = _plane_arrays(out, source, log_qb[:, 0], f.xi, q_lo, q_hi)
    return _Plane(
        R=f.R,
        lr=f.lr,
        xi=f.xi,
        lq=lq,
        N=values[0],
        sigma=values[1],
        T1=values[2],
        rough=rough,
        lq_range=f.lq_range,
        lr_range=f.lr_range,
        lookup=functools.partial(_table_only, tables, S=S, k=k, burst_psi=burst_psi),
    )


@njit(cache=True)
def _plane_arrays(out, source, log_qb, xi, q_lo, q_hi):
    """The plane from its lookup: log Q of each sample, its N, sigma and T1 (NaN where
    the table has none or the row does not land inside the table), and whether it is
    rough (checked above half the tolerance, or interpolated linearly)."""
    m, n = xi.shape
    lq = np.empty((m, n))
    values = np.full((3, m, n), np.nan)
    rough = np.empty((m, n), dtype=np.bool_)
    for r in range(m):
        lands = np.isfinite(log_qb[r]) and log_qb[r] < q_hi
        # the row's samples run from its bounce line, or from the table's smallest Q
        # where the bounce line is below it (interpolated between lines whose
        # orifices all land)
        start = max(log_qb[r], q_lo) if lands else q_hi
        for j in range(n):
            lq[r, j] = min(log_q_of(xi[r, j], start, q_hi), q_hi)
            code = source[r, j]
            rough[r, j] = code in (_ROUGH, _LINEAR)
            if lands and code < _INVALID:
                for q in range(3):
                    values[q, r, j] = out[r, j, q]
    return lq, values, rough


def _table_only(
    tables: Tables, xi: np.ndarray, R: np.ndarray, S: float, k: float, burst_psi: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``tables.lookup(Q, R, S, k, burst_psi, refine=False)`` at points of one plane
    given not by Q but by ``xi``, the fraction (in log Q) of their row's landed span
    inside the table: from the bounce line at their R, or the table's smallest Q where
    that is larger (0), to the table's largest Q (1). Returns the values (shape of
    ``xi`` by N, sigma, T1, E_res), the :class:`Source` codes and log Q of each point's
    bounce line (NaN where its line has none): the same numbers for points inside the
    table, but without the check points' surplus (:mod:`..surplus`: the inversion's
    margins were measured on the interpolation alone) and without the argument
    checks, whose fixed cost is most of a plane's few hundred points."""
    return _table_only_at(tables, _points(tables, xi, R), xi.shape, S, k, burst_psi)


def _points(tables: Tables, xi: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The lookup's transformed points (n, 5) with their first two columns, ``xi``
    and R's axis coordinate, filled."""
    U = np.empty((xi.size, len(AXES)))
    U[:, 0] = xi.ravel()
    U[:, 1] = axis_coordinate(tables.grid, "R", R.ravel())
    return U


def _table_only_at(
    tables: Tables, U: np.ndarray, shape: tuple, S: float, k: float, burst_psi: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_table_only` at points from :func:`_points` (their last three columns
    are filled here), as arrays of ``shape``."""
    for j, (name, x) in enumerate(zip(AXES[2:], (S, k, burst_psi), strict=True), start=2):
        U[:, j] = axis_coordinate(tables.grid, name, x)
    log_qb = np.empty(U.shape[0])
    out, source = tables._interpolate(U, parallel=False, log_qb=log_qb, span_given=True)
    return out.reshape(*shape, -1), source.reshape(shape), log_qb.reshape(shape)


@dataclass(frozen=True)
class _Run:
    """A stretch of the table's N contour over consecutive R rows.

    ``lr, lq, sigma, T1, rough`` per point; the first and last points may be where the
    contour leaves the landed side between rows (through the bounce line or the
    table's largest Q): ``exit_lo``, ``exit_hi``.
    """

    lr: np.ndarray
    lq: np.ndarray
    sigma: np.ndarray
    T1: np.ndarray
    rough: np.ndarray
    exit_lo: bool
    exit_hi: bool


@njit(cache=True)
def _row_crossings(N, sigma, T1, lq, xi, rough, N_c):
    """Per row of a plane, the first crossing of ``N = N_c`` (from above) between a
    finite sample and the previous finite one: whether there is one, the two samples,
    the chord's lq, sigma, T1 and xi there, whether either sample is rough, and the
    row's side of the contour (:data:`_IN` or, without a crossing, :data:`_LEFT` where
    its first finite sample is below ``N_c``, :data:`_RIGHT` where its last is above,
    else :data:`_NONE`) with its first and last finite samples."""
    m, n = N.shape
    has = np.zeros(m, dtype=np.bool_)
    j0, j1 = np.zeros(m, dtype=np.int64), np.zeros(m, dtype=np.int64)
    chord = np.empty((m, 4))  # lq, sigma, T1, xi
    rough_c = np.zeros(m, dtype=np.bool_)
    side = np.full(m, _NONE, dtype=np.int64)
    first, last = np.zeros(m, dtype=np.int64), np.full(m, n - 1, dtype=np.int64)
    for r in range(m):
        prev, f = -1, -1
        for j in range(n):
            d = N[r, j] - N_c
            if not (np.isfinite(d) and np.isfinite(sigma[r, j])):
                continue
            if f < 0:
                f = j
            last[r] = j
            if not has[r] and prev >= 0 and N[r, prev] - N_c >= 0 and d <= 0:
                has[r], j0[r], j1[r] = True, prev, j
            prev = j
        a, b = j0[r], j1[r]
        d0, d1 = N[r, a] - N_c, N[r, b] - N_c
        t = d0 / (d0 - d1) if has[r] and d0 != d1 else 0.0
        chord[r, 0] = lq[r, a] + t * (lq[r, b] - lq[r, a])
        chord[r, 1] = sigma[r, a] + t * (sigma[r, b] - sigma[r, a])
        chord[r, 2] = T1[r, a] + t * (T1[r, b] - T1[r, a])
        chord[r, 3] = xi[r, a] + t * (xi[r, b] - xi[r, a])
        rough_c[r] = rough[r, a] or rough[r, b]
        if f >= 0:
            first[r] = f
            if N[r, f] - N_c < 0:
                side[r] = _LEFT
            if N[r, last[r]] - N_c > 0:
                side[r] = _RIGHT
        if has[r]:
            side[r] = _IN
    return has, j0, j1, chord, rough_c, side, first, last


@njit(cache=True)
def _secant_steps(rows, out, source, N_c, N, sigma, T1, lq, j0, j1, chord, rough_c):
    """The secant step of each row's chord crossing from the table's values there
    (``out``, ``source``): inside the half of the bracket that holds the contour, onto
    the table's own contour rather than the chord's (``chord``, ``rough_c`` in place)."""
    for i in range(rows.shape[0]):
        r = rows[i]
        dm, s_m, T_m = out[i, 0] - N_c, out[i, 1], out[i, 2]
        jo = j0[r] if dm < 0 else j1[r]  # the bracket end across the crossing
        do = N[r, jo] - N_c
        if not (source[i] < _INVALID and np.isfinite(dm) and np.isfinite(s_m) and do != dm):
            continue
        u = dm / (dm - do)
        chord[r, 0] += u * (lq[r, jo] - chord[r, 0])
        chord[r, 1] = s_m + u * (sigma[r, jo] - s_m)
        chord[r, 2] = T_m + u * (T1[r, jo] - T_m)
        rough_c[r] = rough_c[r] or source[i] >= 1


def _runs(p: _Plane, N_c: float) -> list[_Run]:
    """The table's contour ``N = N_c``: its crossing on each row (between two samples,
    then one more lookup there and a secant step), grouped in runs of consecutive
    rows, each with the points where it leaves the landed side between rows."""
    m = p.N.shape[0]
    d = p.N - N_c
    has, j0, j1, chord, rough_c, side, first, last = _row_crossings(
        p.N, p.sigma, p.T1, p.lq, p.xi, p.rough, N_c
    )
    lq_c, s_c, T_c, xi_c = chord.T
    r = np.arange(m)
    # one more table lookup at each row's crossing, then the secant step inside the
    # half of the bracket that holds it: the table's own contour, not the chord's
    rin = np.flatnonzero(has & (d[r, j0] != d[r, j1]))
    if rin.size:
        out, source, _ = p.lookup(xi_c[rin], p.R[rin])
        _secant_steps(rin, out, source, N_c, p.N, p.sigma, p.T1, p.lq, j0, j1, chord, rough_c)

    def exit_point(j_in: int, j_out: int) -> list[float] | None:
        if side[j_out] not in (_LEFT, _RIGHT):
            return None
        edge = first if side[j_out] == _LEFT else last
        i_in, i_out = edge[j_in], edge[j_out]
        e_in, e_out = d[j_in, i_in], d[j_out, i_out]
        if not (np.isfinite(e_in) and np.isfinite(e_out)):
            return None
        u = min(max(e_in / (e_in - e_out) if e_in != e_out else 0.5, 0.0), 1.0)

        def mix(v: np.ndarray) -> float:
            return float(v[j_in, i_in] + u * (v[j_out, i_out] - v[j_in, i_in]))

        lr = float(p.lr[j_in] + u * (p.lr[j_out] - p.lr[j_in]))
        return [lr, mix(p.lq), mix(p.sigma), mix(p.T1), 1.0]

    out: list[_Run] = []
    edges = np.diff(np.concatenate(([0], has.view(np.int8), [0])))  # +1 up, -1 down
    starts, stops = np.flatnonzero(edges[:-1] == 1), np.flatnonzero(edges[1:] == -1)
    for j, k in zip(starts, stops, strict=True):
        lo = exit_point(j, j - 1) if j > 0 else None
        hi = exit_point(k, k + 1) if k + 1 < m else None
        a = int(lo is not None)
        block = np.empty((k + 1 - j + a + int(hi is not None), 5))  # lr, lq, sigma, T1, rough
        if lo is not None:
            block[0] = lo
        if hi is not None:
            block[-1] = hi
        for c, v in enumerate((p.lr, lq_c, s_c, T_c, rough_c)):
            block[a : a + k + 1 - j, c] = v[j : k + 1]
        lr, lq, sigma, T1, rough = block.T
        out.append(_Run(lr, lq, sigma, T1, rough != 0, lo is not None, hi is not None))
    return out
