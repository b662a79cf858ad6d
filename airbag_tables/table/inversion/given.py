"""Inverse design: given."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...core.limits import USEFUL
from ...core.validation import check_scalar
from ...solver import Solution
from .contour import (
    _candidates,
    _check_plane,
    _Contour,
    _Found,
    _inside,
    _level,
    _meets,
    _table_level,
)
from .invert import _fmt_beyond
from .plane import _Bag, _one_stroke, _Plane, _plane, _Run, _runs
from .results import N_TOL, SIGMA_TOL, Candidate, Unreachable, UnreachableTarget
from .roots import _roots
from .scalar import _brentq

if TYPE_CHECKING:
    from ..lookup import Tables


def _check_target(name: str, value: float) -> float:
    return check_scalar(name, value, low=-1.0, low_open=True)


def _check_axis(tables: Tables, name: str, value: float) -> float:
    v = check_scalar(name, value, low=0.0, low_open=True)
    lo, hi = tables.range(name)
    if not (lo * (1 - 1e-9) <= v <= hi * (1 + 1e-9)):
        msg = f"`{name}` = {v:g} is outside the table's range {lo:g} to {hi:g}"
        raise ValueError(msg)
    return v


def _guess_lq(p: _Plane, runs: list[_Run], lr: float) -> float:
    """The table contour's orifice (log) at a height: from the run that spans it (or
    ends within 0.2 of it in log R), else the middle of the table's range."""
    for run in runs:
        if run.lr[0] - 0.2 <= lr <= run.lr[-1] + 0.2:
            return float(np.interp(lr, run.lr, run.lq))
    return 0.5 * sum(p.lq_range)


def orifice_for(
    tables: Tables, R: float, N: float, S: float, k: float = 0.0, burst_psi: float = 0.0
) -> list[Candidate]:
    """The orifice Q in the table's range that gives peak retardation ``N`` in one
    stroke with bag height ``R``.

    N falls as the orifice grows at a fixed height, so there is at most one; where N
    is the patch's burst floor every larger orifice gives it too, and the smallest is
    returned (``Branch.PATCH_LIMITED``).

    Parameters
    ----------
    tables : Tables
        An opened chart database.
    R : float
        Height parameter [-].
    N : float
        Target peak retardation [g].
    S, k, burst_psi : float
        Loading [-], fabric stretch [-], patch burst pressure [psi].

    Returns
    -------
    list of Candidate
        The orifice, checked by a direct solve to :data:`N_TOL`; empty when no orifice
        of the table's range lands in one stroke with that N.
    """
    bag = _check_plane(tables, S, k, burst_psi)
    lr = math.log(_check_axis(tables, "R", R))
    N_t = _check_target("N", N)
    p = _plane(tables, bag.S, bag.k, bag.burst_psi)
    level = _level(bag, N_t)
    if level is None:
        return []
    N_c, patch = level
    contour = _Contour(bag, N_c, p, edge=patch)
    c = contour.at(lr, _guess_lq(p, _runs(p, _table_level(bag, N_c)), lr))
    found = _Found()
    if c is not None and _meets(c[1], N_t, None):
        found.add(c[0], lr, c[1], patch)
    return _candidates(bag, found)


def height_for(
    tables: Tables, Q: float, N: float, S: float, k: float = 0.0, burst_psi: float = 0.0
) -> list[Candidate]:
    """Every height R in the table's range that gives peak retardation ``N`` in one
    stroke with orifice ``Q``.

    Found where the N contour (:func:`orifice_for` at each height) passes the given
    orifice, like :func:`invert` finds sigma's crossings: there may be several. Where N
    is the patch's burst floor the heights form stretches; their ends are returned
    (``Branch.PATCH_LIMITED``).

    Parameters
    ----------
    tables : Tables
        An opened chart database.
    Q : float
        Orifice parameter [-].
    N : float
        Target peak retardation [g].
    S, k, burst_psi : float
        Loading [-], fabric stretch [-], patch burst pressure [psi].

    Returns
    -------
    list of Candidate
        Sorted by R, each checked by a direct solve to :data:`N_TOL`; empty when none.
    """
    bag = _check_plane(tables, S, k, burst_psi)
    lq_g = math.log(_check_axis(tables, "Q", Q))
    N_t = _check_target("N", N)
    p = _plane(tables, bag.S, bag.k, bag.burst_psi)
    level = _level(bag, N_t)
    if level is None:
        return []
    N_c, patch = level
    N_b = bag.N_burst
    found = _Found()

    def g(sig: Any, lq: Any) -> Any:
        return lq - lq_g

    def polish(z0: tuple[float, float]):
        from scipy.optimize import root_scalar  # on use: a slow import for a cold start

        def f(lr: float) -> float:
            if not (p.lr_range[0] - 1.0 <= lr <= p.lr_range[1] + 1.0):
                return math.nan  # far outside the table (or NaN): no solve
            s = bag.solve(lq_g, lr)
            return math.nan if not _one_stroke(s) else s.N - N_c

        r = root_scalar(f, method="secant", x0=z0[1], x1=z0[1] + 0.01, xtol=1e-10, maxiter=12)
        if not (r.converged and _inside(p, lq_g, r.root)):
            return None
        s = bag.solve(lq_g, r.root)
        return (lq_g, float(r.root), s) if _meets(s, N_t, None) else None

    contour = _Contour(bag, N_c, p, edge=patch)
    runs = _runs(p, _table_level(bag, N_c))
    _roots(contour, runs, [r.lq - lq_g for r in runs], g, None if patch else polish, found, patch)
    if patch:  # the stretches' ends at the table's lowest and highest R
        for lr in p.lr_range:
            s = bag.solve(lq_g, lr)
            if _one_stroke(s) and abs(s.N - N_b) <= 1e-9:
                found.add(lq_g, lr, s, True)
    # a contour point found along the way at the given orifice is kept exactly there
    found.items = [
        (lq_g, lr, s, pl)
        for lq, lr, s, pl in found.items
        if abs(lq - lq_g) < 1e-6 and _meets(s, N_t, None)
    ]
    return _candidates(bag, found)


@dataclass(frozen=True)
class _Limits:
    N_max: float
    sigma_max: float
    T1_max: float

    def met(self, s: Solution, slack: float = 0.0) -> bool:
        return (
            _one_stroke(s)
            and s.N <= self.N_max + slack * N_TOL
            and s.sigma <= self.sigma_max + slack * SIGMA_TOL
            and s.T1 <= self.T1_max + slack * 1e-3
        )


class _Margin:
    """``phi(lr)``: the least sigma over the orifices at height ``exp(lr)`` that meet
    the N and T1 limits, less the sigma limit (direct solves); negative or zero where
    a bag of that height meets all three. With the bag that attains it.

    N and T1 fall as the orifice grows, so those limits hold from one orifice up (the
    larger of their contours' orifices); sigma along a row rises, or first falls and
    then rises (dense direct scans), so its least value there is at that orifice or
    at the row's minimum beyond it.
    """

    def __init__(self, bag: _Bag, p: _Plane, limits: _Limits) -> None:
        self.bag, self.p, self.limits = bag, p, limits
        self.cN = _Contour(bag, limits.N_max, p)
        self.cT = _Contour(bag, limits.T1_max, p, name="T1")
        self.cache: dict[float, tuple[float, float, Solution] | None] = {}

    def _lower(self, contour: _Contour, lr: float, lq0: float) -> float | None:
        """Smallest log Q meeting the contour's limit at this height (-inf: every
        landed one; None: none in the table's range)."""
        c = contour.at(lr, lq0)
        if c is not None:
            return c[0]
        s = self.bag.solve(self.p.lq_range[1], lr)
        if not _one_stroke(s) or getattr(s, contour.name) > contour.N_c:
            return None
        return -math.inf

    def __call__(self, lr: float, lq0: float) -> tuple[float, float, Solution] | None:
        if lr in self.cache:
            return self.cache[lr]
        out = None
        qa = self._lower(self.cN, lr, lq0)
        qb = None if qa is None else self._lower_T1(lr, lq0, qa)
        if qa is not None and qb is not None:
            q0 = max(qa, qb)
            if math.isfinite(q0):  # a contour's point, solved there already
                known = (c for c in (self.cN.cache.get(lr), self.cT.cache.get(lr)) if c)
                edge = (q0, next((c[1] for c in known if c[0] == q0), None))
            else:
                edge = self._landed_edge(lr)
            out = None if edge is None else self._least_sigma(lr, *edge)
        self.cache[lr] = out
        return out

    def _lower_T1(self, lr: float, lq0: float, qa: float) -> float | None:
        """:meth:`_lower` of the T1 limit, given the N limit's orifice ``qa``: T1 falls
        as the orifice grows, so where the N limit's bag already meets the T1 limit
        every larger orifice does too, and ``qa`` is the answer (the T1 contour then
        lies at smaller orifices, often far off or beyond the bounce line, and is
        costly to trace)."""
        at_qa = self.cN.cache.get(lr) if math.isfinite(qa) else None
        if at_qa is not None and at_qa[1].T1 <= self.cT.N_c:
            return qa
        return self._lower(self.cT, lr, lq0)

    def _landed_edge(self, lr: float) -> tuple[float, Solution] | None:
        """The smallest orifice that lands in one stroke at this height (bisection),
        with its solve."""
        lo, hi = self.p.lq_range
        s_hi = self.bag.solve(hi, lr)
        if not _one_stroke(s_hi):
            return None
        s_lo = self.bag.solve(lo, lr)
        if _one_stroke(s_lo):
            return lo, s_lo
        while hi - lo > 1e-7:
            mid = 0.5 * (lo + hi)
            s_mid = self.bag.solve(mid, lr)
            if _one_stroke(s_mid):
                hi, s_hi = mid, s_mid
            else:
                lo = mid
        return hi, s_hi

    def _least_sigma(
        self, lr: float, q0: float, s0: Solution | None = None
    ) -> tuple[float, float, Solution] | None:
        s0 = self.bag.solve(q0, lr) if s0 is None else s0
        if not _one_stroke(s0):
            return None
        q_hi = self.p.lq_range[1]
        s1 = self.bag.solve(min(q0 + 1e-4, q_hi), lr)
        best = (s0.sigma - self.limits.sigma_max, q0, s0)
        if _one_stroke(s1) and s1.sigma < s0.sigma and q0 < q_hi:

            def obj(lq: float) -> float:
                s = self.bag.solve(lq, lr)
                return s.sigma if _one_stroke(s) else math.inf

            from scipy.optimize import minimize_scalar  # on use: a slow import for a cold start

            res = minimize_scalar(obj, bounds=(q0, q_hi), method="bounded", options={"xatol": 1e-6})
            if np.isfinite(res.fun) and res.fun < s0.sigma:
                q = float(res.x)
                best = (float(res.fun) - self.limits.sigma_max, q, self.bag.solve(q, lr))
        return best


def _table_margin(p: _Plane, limits: _Limits) -> np.ndarray:
    """``phi`` of each table row from the table: the least sigma among the row's
    samples that meet the N and T1 limits, less the sigma limit (NaN: none)."""
    with np.errstate(invalid="ignore"):
        ok = (p.N <= limits.N_max) & (p.T1 <= limits.T1_max) & np.isfinite(p.sigma)
        s = np.where(ok, p.sigma, np.inf).min(axis=1) - limits.sigma_max
    return np.where(np.isfinite(s), s, np.nan)


def shortest_bag(
    tables: Tables,
    S: float,
    N_max: float,
    sigma_max: float,
    k: float = 0.0,
    burst_psi: float = 0.0,
    T1_max: float | None = None,
) -> Candidate:
    """The shortest bag (smallest R) in the table's range that lands in one stroke
    with N <= N_max, sigma <= sigma_max and T1 <= T1_max, with its orifice.

    The table's rows give the lowest height that may meet the limits; direct solves
    decide, row by row upward (the least sigma over the orifices that meet the N and
    T1 limits at each height), and brentq locates the height between the last row
    that does not and the first that does.

    Parameters
    ----------
    tables : Tables
        An opened chart database.
    S : float
        Loading parameter [-].
    N_max : float
        Largest allowed peak retardation [g].
    sigma_max : float
        Largest allowed impact-speed ratio [-].
    k, burst_psi : float
        Fabric stretch [-], patch burst pressure [psi].
    T1_max : float, optional
        Largest compression time ratio; the useful-bag limit (3) by default [-].

    Returns
    -------
    Candidate
        The bag, checked by a direct solve (within :data:`N_TOL` and
        :data:`SIGMA_TOL` of the limits, T1 within 1e-3).

    Raises
    ------
    ValueError
        For bad arguments; :class:`UnreachableTarget` when no bag in the table's range
        meets the limits (the message gives the least sigma found under the N and T1
        limits).
    """
    bag = _check_plane(tables, S, k, burst_psi)
    N_max = check_scalar("N_max", N_max, low=0.0, low_open=True)
    sigma_max = check_scalar("sigma_max", sigma_max, low=0.0, low_open=True)
    T1_max = (
        USEFUL.T1_max if T1_max is None else check_scalar("T1_max", T1_max, low=0.0, low_open=True)
    )
    limits = _Limits(N_max, sigma_max, T1_max)
    p = _plane(tables, bag.S, bag.k, bag.burst_psi)
    phi = _Margin(bag, p, limits)
    runs = _runs(p, _table_level(bag, N_max))

    def guess(lr: float) -> float:
        return _guess_lq(p, runs, lr)

    table = _table_margin(p, limits)
    for run in runs:  # the N limit's contour: the row's least sigma is often there
        on = np.isin(p.lr, run.lr)
        at_row = np.interp(p.lr[on], run.lr, run.sigma) - sigma_max
        T1_ok = np.interp(p.lr[on], run.lr, run.T1) <= T1_max
        table[on] = np.fmin(table[on], np.where(T1_ok, at_row, np.nan))
    lim = 0.02 + 0.05 * p.rough.any(axis=1)
    best_seen: tuple[float, float, Solution] | None = None

    def feasible(j: int) -> tuple[float, float, Solution] | None:
        nonlocal best_seen
        lr = float(p.lr[j])
        here = phi(lr, guess(lr))
        if here is not None and (best_seen is None or here[0] < best_seen[0]):
            best_seen = here
        return here if here is not None and here[0] <= 0 else None

    for j in np.flatnonzero(~(table >= lim)):
        hit = feasible(j)
        if hit is None:
            continue
        while j > 0 and (lower := feasible(j - 1)) is not None:  # the table missed rows
            j, hit = j - 1, lower
        lr_hit = float(p.lr[j])
        if j > 0:
            lr_lo = float(p.lr[j - 1])
            below = phi(lr_lo, guess(lr_lo))
            if below is not None:  # infeasible there: brentq on phi between the rows
                x = _brentq(lambda x: _phi_value(phi, x, guess), lr_lo, lr_hit, xtol=1e-8)
                for step in (0.0, 1e-8, 1e-7, 1e-6, 1e-5):  # brentq's end may be either side
                    xx = min(x + step, lr_hit)
                    got = phi(xx, guess(xx))
                    if got is not None and got[0] <= 0:
                        lr_hit, hit = xx, got
                        break
            else:  # nothing meets N and T1 below: bisect the predicate
                a, b = lr_lo, lr_hit
                while b - a > 1e-6:
                    m = 0.5 * (a + b)
                    got = phi(m, guess(m))
                    if got is not None and got[0] <= 0:
                        b, hit = m, got
                    else:
                        a = m
                lr_hit = b
        q = hit[1]
        s = bag.solve(q, lr_hit)
        if limits.met(s, slack=1.0):
            found = _Found()
            found.add(q, lr_hit, s)
            return _candidates(bag, found)[0]
    where = bag.where()
    text = (
        ""
        if best_seen is None
        else f": the least sigma found with N <= {N_max:g} g and T1 <= {T1_max:g} is "
        f"{_fmt_beyond(best_seen[0] + sigma_max, sigma_max, True)}"
    )
    msg = (
        f"no bag in the table meets N <= {N_max:g} g, sigma <= {sigma_max:g} and "
        f"T1 <= {T1_max:g} {where}{text}"
    )
    nearest = None if best_seen is None else (N_max, best_seen[0] + sigma_max)
    raise UnreachableTarget(msg, Unreachable.NO_LIMITS_MET, (), nearest)


def _phi_value(phi: _Margin, lr: float, guess) -> float:
    got = phi(lr, guess(lr))
    return 1.0 if got is None else got[0]
