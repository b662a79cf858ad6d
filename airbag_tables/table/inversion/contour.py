"""Inverse design: contour."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ...core.limits import LOOKUP_TOLERANCE, USEFUL
from ...core.validation import check_scalar
from ...solver import Solution
from .plane import _Bag, _one_stroke, _Plane, _Run
from .results import _EDGE_XTOL, N_TOL, SIGMA_TOL, Branch, Candidate
from .scalar import _brentq, _secant

if TYPE_CHECKING:
    from ..lookup import Tables


class _Rebounds(Exception):
    """Raised by the secant method's function at an orifice that rebounds."""


class _Contour:
    """Points of the contour ``N = N_c`` (or ``T1 = N_c`` with ``name="T1"``) by direct
    solves, along bag height.

    Both fall as the orifice grows at a fixed height on the landed side (measured on
    dense direct scans), so the contour has one orifice at each height where it
    exists. ``at(lr, lq0)`` is that orifice (log) at height ``exp(lr)`` with its solve,
    or None where the contour does not reach that height on the landed side inside
    the table's Q range; ``lq0`` is a first guess (the points already found give a
    better one). With ``edge`` (``N_c`` the patch's burst floor) it is the smallest
    orifice whose N is within a hair of the floor: where the floor begins.
    """

    def __init__(
        self, bag: _Bag, N_c: float, plane: _Plane, edge: bool = False, name: str = "N"
    ) -> None:
        self.bag = bag
        self.N_c = N_c + (1e-7 if edge else 0.0)
        self.plane = plane
        self.name = name
        self.cache: dict[float, tuple[float, Solution] | None] = {}

    def _f(self, lq: float, lr: float, memo: dict) -> float:
        s = memo.get(lq)
        if s is None:
            s = memo[lq] = self.bag.solve(lq, lr)
        if not _one_stroke(s):
            return 1e3  # rebounds (or never lands): a smaller orifice than the contour's
        return getattr(s, self.name) - self.N_c

    def _f_landed(self, lq: float, lr: float, memo: dict) -> float:
        """:meth:`_f` for the secant method, which stops at an orifice that does not
        land in one stroke (its value there is a flag, not a slope to follow)."""
        v = self._f(lq, lr, memo)
        if not _one_stroke(memo[lq]):
            raise _Rebounds
        return v

    def _bracket(self, memo: dict, lo_lim: float, hi_lim: float) -> tuple[float, float] | None:
        """The tightest bracket of the contour among the orifices solved so far at this
        height: the largest with ``_f >= 0`` (or rebounding) below the smallest with
        ``_f < 0``; None without one on each side."""
        below, above = [], []
        for lq, s in memo.items():
            if not lo_lim <= lq <= hi_lim:
                continue
            v = getattr(s, self.name) - self.N_c if _one_stroke(s) else 1e3
            (below if v >= 0 else above).append(lq)
        if below and above and max(below) < min(above):
            return max(below), min(above)
        return None

    def _guess(self, lr: float, lq0: float) -> tuple[float, float]:
        """A guess of the contour's orifice at ``lr`` and a bracket half-width: from the
        two nearest points found (within 0.15 in log R), else the table's."""
        near = sorted((abs(x - lr), x, c[0]) for x, c in self.cache.items() if c is not None)[:2]
        near = [n for n in near if n[0] < 0.15]
        if len(near) == 2 and near[0][1] != near[1][1]:
            (_, x0, q0), (_, x1, q1) = near
            return q0 + (q1 - q0) * (lr - x0) / (x1 - x0), 0.003
        if near:
            return near[0][2], 0.01
        return lq0, 0.01

    def at(self, lr: float, lq0: float) -> tuple[float, Solution] | None:
        if lr in self.cache:
            return self.cache[lr]
        lo_lim, hi_lim = self.plane.lq_range
        memo: dict[float, Solution] = {}
        lq0, w = self._guess(lr, lq0)
        lq0 = min(max(lq0, lo_lim), hi_lim)
        # the secant method from the guess: a few solves where N is smooth there
        try:
            root = _secant(lambda lq: self._f_landed(lq, lr, memo), lq0, lq0 + 0.3 * w)
        except _Rebounds:
            root = None
        if root is not None and lo_lim <= root <= hi_lim:
            s = memo.get(root) or self.bag.solve(root, lr)
            if _one_stroke(s) and abs(getattr(s, self.name) - self.N_c) <= 1e-7 * max(
                1.0, abs(self.N_c)
            ):
                self.cache[lr] = (root, s)
                return self.cache[lr]
        # bracketing from the secant's solves where they straddle the contour, else
        # from the guess outward
        known = self._bracket(memo, lo_lim, hi_lim)
        lo, hi = known or (max(lq0 - w, lo_lim), min(lq0 + w, hi_lim))
        f_lo, f_hi = self._f(lo, lr, memo), self._f(hi, lr, memo)
        while f_lo < 0 and lo > lo_lim:
            hi, f_hi = lo, f_lo
            w *= 4
            lo = max(lo - w, lo_lim)
            f_lo = self._f(lo, lr, memo)
        while f_hi > 0 and hi < hi_lim:
            lo, f_lo = hi, f_hi
            w *= 4
            hi = min(hi + w, hi_lim)
            f_hi = self._f(hi, lr, memo)
        # a rebounding `lo`: bisect toward the bounce line until a landing above the
        # target appears (the bracket is then continuous) or the contour is absent
        while f_lo >= 0 and not _one_stroke(memo[lo]) and hi - lo > _EDGE_XTOL and f_hi < 0:
            mid = 0.5 * (lo + hi)
            f_mid = self._f(mid, lr, memo)
            if f_mid < 0:
                hi, f_hi = mid, f_mid
            else:
                lo, f_lo = mid, f_mid
        result = None
        if f_lo >= 0 >= f_hi and _one_stroke(memo[lo]):
            x = (
                lo
                if f_lo == 0
                else hi
                if f_hi == 0
                else _brentq(lambda lq: self._f(lq, lr, memo), lo, hi, xtol=1e-9)
            )
            s = memo.get(x) or self.bag.solve(x, lr)
            if _one_stroke(s) and abs(getattr(s, self.name) - self.N_c) <= 1e-4:
                result = (x, s)
        self.cache[lr] = result
        return result

    def value(self, run: _Run, g, lr: float) -> float:
        """``g`` of the direct contour's solve at height ``exp(lr)`` (NaN: no contour)."""
        c = self.at(lr, float(np.interp(lr, run.lr, run.lq)))
        return math.nan if c is None else g(c[1].sigma, c[0])

    def slope(self, run: _Run, g, lr: float) -> float:
        """``d g / d log R`` along the direct contour at a height where it exists
        (finite differences of the solves; NaN where they fail)."""
        c = self.at(lr, float(np.interp(lr, run.lr, run.lq)))
        if c is None:
            return math.nan
        (lq, s), h = c, 1e-4
        sq, sr = self.bag.solve(lq + h, lr), self.bag.solve(lq, lr + h)
        if not (_one_stroke(sq) and _one_stroke(sr)):
            return math.nan
        N_q, N_r = (sq.N - s.N) / h, (sr.N - s.N) / h
        g0 = g(s.sigma, lq)
        g_q, g_r = (g(sq.sigma, lq + h) - g0) / h, (g(sr.sigma, lq) - g0) / h
        return g_r - g_q * N_r / N_q if N_q != 0 else math.nan


def _table_level(bag: _Bag, N_c: float) -> float:
    """The level at which the table traces the contour ``N = N_c``: at least the
    lookup tolerance above a patch's floor, where the table's N strays above the floor
    by about that much (a contour closer to the floor would break up on the table)."""
    floor = bag.N_burst
    return max(N_c, floor + LOOKUP_TOLERANCE["N"] * max(abs(floor), 1.0)) if floor > -1 else N_c


def _check_plane(tables: Tables, S: float, k: float, burst_psi: float) -> _Bag:
    """The plane's bag after checking the arguments (named errors before any work)."""
    Sv = check_scalar("S", S, low=0.0, low_open=True)
    kv = check_scalar("k", k, low=0.0)
    bv = check_scalar("burst_psi", burst_psi, low=0.0)
    for name, v in (("S", Sv), ("k", kv), ("burst_psi", bv)):
        lo, hi = tables.range(name)
        tol = 1e-9 * max(abs(lo), abs(hi), 1.0)
        if not (lo - tol <= v <= hi + tol):
            msg = (
                f"`{name}` = {v:g} is outside the table's range {lo:g} to {hi:g}; build a "
                "table that covers it (python -m build_tables --grid FILE)"
            )
            raise ValueError(msg)
    return _Bag(Sv, kv, bv)


def _inside(p: _Plane, lq: float, lr: float) -> bool:
    tol = 1e-9
    return (
        p.lq_range[0] - tol <= lq <= p.lq_range[1] + tol
        and p.lr_range[0] - tol <= lr <= p.lr_range[1] + tol
    )


def _meets(s: Solution, N_t: float, s_t: float | None) -> bool:
    return (
        _one_stroke(s)
        and abs(s.N - N_t) <= N_TOL
        and (s_t is None or abs(s.sigma - s_t) <= SIGMA_TOL)
    )


class _Found:
    """The distinct solutions found so far, as (lq, lr, solve, patch-limited)."""

    def __init__(self) -> None:
        self.items: list[tuple[float, float, Solution, bool]] = []

    def near(self, lq: float, lr: float, tol: float = 1e-5) -> bool:
        return any(abs(lq - a) < tol and abs(lr - b) < tol for a, b, _, _ in self.items)

    def within(self, lr_a: float, lr_b: float, inner: float = 0.0) -> bool:
        """A solution lies between the heights (at least ``inner`` of the interval's
        length away from its ends)."""
        lo, hi = min(lr_a, lr_b), max(lr_a, lr_b)
        pad = inner * (hi - lo) - 1e-9
        return any(lo + pad <= b <= hi - pad for _, b, _, _ in self.items)

    def add(self, lq: float, lr: float, s: Solution, patch: bool = False) -> None:
        if not self.near(lq, lr):
            self.items.append((lq, lr, s, patch))


def _candidates(
    bag: _Bag, found: _Found, rising: dict[tuple[float, float], bool] | None = None
) -> list[Candidate]:
    """Candidates of the solutions, sorted by R, each labelled by the slope of sigma
    along its N contour: from ``rising`` where known, else finite differences (one
    batch of solves)."""
    items = sorted(found.items, key=lambda it: (it[1], it[0]))
    if not items:
        return []
    rising = dict(rising or {})
    todo = [i for i, it in enumerate(items) if not it[3] and (it[0], it[1]) not in rising]
    if todo:
        h = 1e-4
        lq = np.array([items[i][0] for i in todo])
        lr = np.array([items[i][1] for i in todo])
        fd = bag.solve_many(np.concatenate([lq + h, lq]), np.concatenate([lr, lr + h]))
        m = len(todo)
        for n, i in enumerate(todo):
            s = items[i][2]
            N_q, N_r = (fd.N[n] - s.N) / h, (fd.N[m + n] - s.N) / h
            s_q, s_r = (fd.sigma[n] - s.sigma) / h, (fd.sigma[m + n] - s.sigma) / h
            # sigma along the contour toward growing R: tangent (N_r, -N_q), as N_q < 0
            rising[(items[i][0], items[i][1])] = bool(s_q * N_r - s_r * N_q > 0)
    out = []
    for q, r, s, patch in items:
        up = rising.get((q, r), False)
        branch = Branch.PATCH_LIMITED if patch else Branch.NEAR_BOUNCE if up else Branch.MAIN
        useful = bool(USEFUL.contains(s.N, s.sigma, s.T1))
        out.append(
            Candidate(
                math.exp(q),
                math.exp(r),
                s.N,
                s.sigma,
                s.T1,
                s.residual_energy,
                s.bounces,
                useful,
                branch,
            )
        )
    return out


def _level(bag: _Bag, N_t: float) -> tuple[float, bool] | None:
    """The contour a target N follows: ``(N_c, on the floor)``; ``N_c`` is the patch's
    floor where the target is within :data:`N_TOL` of it; None below the floor."""
    N_b = bag.N_burst
    if N_t < N_b - N_TOL:
        return None
    patch = abs(N_t - N_b) <= N_TOL
    return (N_b if patch else N_t), patch
