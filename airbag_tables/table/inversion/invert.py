"""Inverse design: invert."""

from __future__ import annotations

import functools
import itertools
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ...core.limits import LOOKUP_TOLERANCE, USEFUL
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
from .plane import _Bag, _one_stroke, _Plane, _plane, _Run, _runs
from .results import N_TOL, SIGMA_TOL, Inversion, Unreachable, UnreachableTarget
from .roots import _along, _last_on, _roots
from .scalar import _brentq

if TYPE_CHECKING:
    from ..lookup import Tables


def _newton(f, jac, z0: tuple[float, float]) -> tuple[np.ndarray, float, float] | None:
    """A root of ``f`` (a scaled residual in (log Q, log R)) by Newton's method from
    ``z0``, with Broyden's updates of the Jacobian between steps (``jac`` afresh where
    the residual falls less than twofold), each step at most 0.25 in log Q and log R;
    (root, the Jacobian's determinant and squared norm) once the residual is below
    1e-5 (N within 1e-7 g, sigma within 1e-8: ten times or more inside the test of a
    converged root in :func:`_hybr`) or the step below 1e-10, else None. The 2 x 2
    algebra is written out in floats (numpy's solver costs more than a direct solve
    here)."""
    q, r = float(z0[0]), float(z0[1])
    a, b = f(np.array([q, r]))
    J, last = None, math.inf

    def end() -> tuple[np.ndarray, float, float]:
        det = J[0] * J[3] - J[1] * J[2]
        return np.array([q, r]), det, J[0] ** 2 + J[1] ** 2 + J[2] ** 2 + J[3] ** 2

    for _ in range(12):
        size = max(abs(a), abs(b))
        if size >= 1e3:
            return None  # rebounds or leaves the table: the hybrid method decides
        if size < 1e-5 and J is not None:
            return end()
        if J is None or size > 0.5 * last:
            J = [float(x) for x in jac(np.array([q, r])).ravel()]  # row-major 2 x 2
        last = size
        det = J[0] * J[3] - J[1] * J[2]
        if det == 0.0:
            return None
        dq = (-a * J[3] + b * J[1]) / det
        dr = (-b * J[0] + a * J[2]) / det
        step = max(abs(dq), abs(dr))
        if not math.isfinite(step):
            return None
        if step > 0.25:
            dq, dr = dq * (0.25 / step), dr * (0.25 / step)
        a_new, b_new = f(np.array([q + dq, r + dr]))
        dd = dq * dq + dr * dr
        if dd > 0:  # Broyden's update: the secant condition along the step
            y1 = (a_new - a - (J[0] * dq + J[1] * dr)) / dd
            y2 = (b_new - b - (J[2] * dq + J[3] * dr)) / dd
            J = [J[0] + y1 * dq, J[1] + y1 * dr, J[2] + y2 * dq, J[3] + y2 * dr]
        q, r, a, b = q + dq, r + dr, a_new, b_new
        if step < 1e-10:
            return end()
    return None


def _hybr(bag: _Bag, p: _Plane, N_t: float, s_t: float):
    """A seed (lq, lr) refined to both targets by direct solves: Newton's method first
    (the table's seed is close, so a few steps do), MINPACK's hybrid method
    (``scipy.optimize.root``) from the seed where Newton's does not converge; both
    take the Jacobian by forward differences of fixed step, so that log Q near 0 is no
    worse than elsewhere. Only a root that one converges to counts (N within 1e-6
    relative, sigma within 1e-6), so that points merely within the tolerance (a
    patch's floor next to the target) are not taken for roots."""
    h = 1e-5
    memo: dict[tuple[float, float], tuple[np.ndarray, Solution]] = {}
    box = (p.lq_range[0] - 1.0, p.lq_range[1] + 1.0, p.lr_range[0] - 1.0, p.lr_range[1] + 1.0)

    def f(z: np.ndarray) -> np.ndarray:
        key = (float(z[0]), float(z[1]))
        if not (box[0] <= key[0] <= box[1] and box[2] <= key[1] <= box[3]):
            return np.array([1e3, 1e3])  # far outside the table (or NaN): no solve
        if key not in memo:
            s = bag.solve(*key)
            memo[key] = (
                np.array([1e3, 1e3])
                if not _one_stroke(s)
                else np.array([(s.N - N_t) / N_TOL, (s.sigma - s_t) / SIGMA_TOL]),
                s,
            )
        return memo[key][0]

    def jac(z: np.ndarray) -> np.ndarray:
        f0 = f(z)
        return np.column_stack(
            [(f(z + np.array([h, 0.0])) - f0) / h, (f(z + np.array([0.0, h])) - f0) / h]
        )

    def hybr(z0: tuple[float, float]) -> tuple[np.ndarray, float, float]:
        """MINPACK's hybrid method; (its end point, the determinant and squared norm of
        its final Jacobian, from its QR factors)."""
        from scipy.optimize import root  # only here: its import is slow for a cold start

        r = root(
            f,
            np.asarray(z0, dtype=float),
            jac=jac,
            method="hybr",
            options={"xtol": 1e-9, "factor": 0.5, "maxfev": 25},
        )
        r11, r12, r22 = r.r
        return r.x, float(np.linalg.det(r.fjac)) * r11 * r22, r11**2 + r12**2 + r22**2

    def polish(z0: tuple[float, float]):
        for method in (functools.partial(_newton, f, jac), hybr):
            end = method(z0)
            if end is None:
                continue
            lq, lr = float(end[0][0]), float(end[0][1])
            if not _inside(p, lq, lr):
                continue
            s = memo[(lq, lr)][1] if (lq, lr) in memo else bag.solve(lq, lr)
            exact = _one_stroke(s) and abs(s.N - N_t) <= 1e-6 * max(1.0, abs(N_t))
            if not (exact and abs(s.sigma - s_t) <= 1e-6):
                continue
            # the side of the contour from the Jacobian's determinant: sigma rises
            # along the contour where det < 0; kept only where it is well away from 0
            # (else finite differences decide)
            _, det, size = end
            if abs(det) > 0.05 * size:
                polish.rising[(lq, lr)] = bool(det < 0)
            return (lq, lr, s)
        return None

    polish.rising = {}  # (lq, lr) -> sigma rises along the contour there
    return polish


def _patch_stretches(bag: _Bag, p: _Plane, N_b: float, s_t: float, found: _Found) -> None:
    """Where N is the burst floor: the two ends of each stretch of the sigma contour
    over the table's R rows (brentq along Q at the end rows, stepping inward where the
    table was wrong), and where it crosses the table's largest orifice between rows
    (brentq along R); into ``found``."""
    # the table's floor is the larger of its interpolated N and the burst's: within
    # the lookup tolerance of it is taken as the floor (direct solves confirm)
    flat = p.N - N_b <= LOOKUP_TOLERANCE["N"] * max(abs(N_b), 1.0)
    g = p.sigma - s_t
    m = len(p.lr)
    brackets: list[tuple[int, int] | None] = []
    for j in range(m):
        idx = np.flatnonzero(flat[j] & np.isfinite(g[j]))
        pair = next(
            ((a, b) for a, b in itertools.pairwise(idx) if b == a + 1 and g[j, a] * g[j, b] <= 0),
            None,
        )
        brackets.append(pair)

    def root_at(j: int) -> tuple[float, Solution] | None:
        a, b = brackets[j]
        return _row_root(bag, float(p.lr[j]), p.lq[j, a], p.lq[j, b], N_b, s_t)

    j = 0
    while j < m:
        if brackets[j] is None:
            j += 1
            continue
        end = j
        while end + 1 < m and brackets[end + 1] is not None:
            end += 1
        for start, stop, step in ((j, end + 1, 1), (end, j - 1, -1)):
            for i in range(start, stop, step):
                hit = root_at(i)
                if hit is not None:
                    found.add(hit[0], float(p.lr[i]), hit[1], True)
                    break
        j = end + 1
    lq_hi = p.lq_range[1]
    for j in range(m - 1):
        a, b = g[j, -1], g[j + 1, -1]
        if flat[j, -1] and flat[j + 1, -1] and a * b < 0:

            def f(lr: float) -> float:
                s = bag.solve(lq_hi, lr)
                return math.nan if not _one_stroke(s) else s.sigma - s_t

            fa, fb = f(p.lr[j]), f(p.lr[j + 1])
            if np.isfinite(fa) and np.isfinite(fb) and fa * fb <= 0:
                x = _brentq(f, p.lr[j], p.lr[j + 1], xtol=1e-10)
                s = bag.solve(lq_hi, x)
                if _meets(s, N_b, s_t):
                    found.add(lq_hi, x, s, True)


def _row_root(bag: _Bag, lr: float, lq_a: float, lq_b: float, N_b: float, s_t: float):
    """sigma = target along Q at one height (brentq), as (lq, solve) meeting N = N_b."""

    def f(lq: float) -> float:
        s = bag.solve(lq, lr)
        return math.nan if not _one_stroke(s) else s.sigma - s_t

    fa, fb = f(lq_a), f(lq_b)
    if not (np.isfinite(fa) and np.isfinite(fb)) or fa * fb > 0:
        return None
    x = _brentq(f, lq_a, lq_b, xtol=1e-10)
    s = bag.solve(x, lr)
    return (x, s) if _meets(s, N_b, s_t) else None


def _fmt_beyond(x: float, target: float, up: bool) -> str:
    """``x`` printed with enough digits to stay on its side of ``target``."""
    for digits in range(4, 10):
        text = f"{x:.{digits}g}"
        v = float(text)
        if (v > target) if up else (v < target):
            return text
    return repr(x)


def _contour_extent(contour: _Contour, run: _Run, g) -> list[tuple[float, float]]:
    """Direct values of ``g`` along a run: at every row where the direct contour
    exists, and at its ends where it leaves the landed side (located by bisection)."""
    pts = [(float(x), contour.value(run, g, float(x))) for x in run.lr]
    have = [i for i, (_, v) in enumerate(pts) if np.isfinite(v)]
    if not have:
        return []
    first, last = have[0], have[-1]
    if first > 0:
        x = _last_on(contour, run, g, pts[first][0], pts[first - 1][0])
        pts[first] = (x, contour.value(run, g, x))
    if last < len(pts) - 1:
        x = _last_on(contour, run, g, pts[last][0], pts[last + 1][0])
        pts[last] = (x, contour.value(run, g, x))
    return [(x, v) for x, v in pts[first : last + 1] if np.isfinite(v)]


def _extreme(contour: _Contour, run: _Run, g, pts, i: int, sign: float) -> tuple[float, float]:
    """The least ``sign * g`` along the direct contour around sampled point ``i``
    (bounded minimisation between its neighbours), as (lr, g)."""
    lo, hi = pts[max(i - 1, 0)][0], pts[min(i + 1, len(pts) - 1)][0]
    best = pts[i]
    if hi > lo:

        def obj(lr: float) -> float:
            v = contour.value(run, g, lr)
            return math.inf if not np.isfinite(v) else sign * v

        from scipy.optimize import minimize_scalar  # on use: a slow import for a cold start

        res = minimize_scalar(obj, bounds=(lo, hi), method="bounded", options={"xatol": 1e-5})
        if np.isfinite(res.fun) and sign * res.fun < sign * best[1]:
            best = (float(res.x), sign * float(res.fun))
    return best


def _no_sigma(
    bag: _Bag, contour: _Contour, runs: list[_Run], N_t: float, s_t: float, found: _Found
) -> UnreachableTarget | None:
    """Along the target's N contour (direct solves): sigma's range on each stretch.

    When a stretch's range holds the target after all (a zero between its extremes)
    or comes within the tolerance of it, the bag is put into ``found`` and None is
    returned; else the error, whose ranges and nearest target leave the target out.
    """

    def g(sigma: Any, lq: Any) -> Any:
        return sigma

    ranges = []
    for run in runs:
        pts = _contour_extent(contour, run, g)
        if not pts:
            continue
        vals = [v for _, v in pts]
        lo = _extreme(contour, run, g, pts, int(np.argmin(vals)), 1.0)
        hi = _extreme(contour, run, g, pts, int(np.argmax(vals)), -1.0)
        for x, v in (lo, hi):
            if abs(v - s_t) <= SIGMA_TOL:
                c = contour.at(x, float(np.interp(x, run.lr, run.lq)))
                if c is not None and _meets(c[1], N_t, s_t):
                    found.add(c[0], x, c[1])
                    return None
        if lo[1] < s_t < hi[1]:  # a crossing the seeds missed: between the extremes
            hit = _along(contour, run, lambda s, q: s - s_t, min(lo[0], hi[0]), max(lo[0], hi[0]))
            if hit is not None and _meets(hit[2], N_t, s_t):
                found.add(*hit)
                return None
        ranges.append((lo[1], hi[1]))
    where = bag.where()
    if not ranges:
        msg = (
            f"no bag in the table lands in one stroke with N = {N_t:g} g {where}: the "
            "table's N contour does not reach the landed side"
        )
        return UnreachableTarget(msg, Unreachable.N_OUT_OF_RANGE)
    nearest = min((v for r in ranges for v in r), key=lambda v: abs(v - s_t))
    parts = [f"{_fmt_beyond(a, s_t, a > s_t)} to {_fmt_beyond(b, s_t, b > s_t)}" for a, b in ranges]
    msg = (
        f"no bag in the table gives N = {N_t:g} g with sigma = {s_t:g} {where}: along the "
        f"N = {N_t:g} g contour sigma ranges from {' and from '.join(parts)} (direct "
        f"solves); the nearest reachable target is N = {N_t:g} g with sigma = "
        f"{_fmt_beyond(nearest, s_t, nearest > s_t)}"
    )
    return UnreachableTarget(msg, Unreachable.SIGMA_OUT_OF_RANGE, tuple(ranges), (N_t, nearest))


def _no_N(bag: _Bag, p: _Plane, N_t: float) -> UnreachableTarget:
    """The N contour is absent: N over the plane's landed side, from direct solves at
    the table's extreme samples."""
    finite = np.isfinite(p.N)
    where = bag.where()
    if not finite.any():
        msg = f"no bag in the table's range lands in one stroke {where}"
        return UnreachableTarget(msg, Unreachable.N_OUT_OF_RANGE)
    flat = np.flatnonzero(finite.ravel())
    lq, lr = p.lq.ravel()[flat], np.broadcast_to(p.lr[:, None], p.lq.shape).ravel()[flat]
    order = np.argsort(p.N.ravel()[flat])
    pick = np.r_[order[:3], order[-3:]]
    s = bag.solve_many(lq[pick], lr[pick])
    ok = s.status == 0
    N_all = np.where(ok, s.N, np.nan)
    n_lo, n_hi = np.nanmin(N_all), np.nanmax(N_all)
    if N_t > n_hi:
        i = int(np.nanargmax(N_all))
        nearest = (float(n_hi), float(s.sigma[i]))
        text = f"the largest N found is {_fmt_beyond(n_hi, N_t, False)} g"
    elif N_t < n_lo:
        i = int(np.nanargmin(N_all))
        nearest = (float(n_lo), float(s.sigma[i]))
        text = f"the smallest N found is {_fmt_beyond(n_lo, N_t, True)} g"
    else:
        msg = (
            f"no bag in the table gives N = {N_t:g} g {where}: its contour could not be "
            "traced on the landed side of the table's rows"
        )
        return UnreachableTarget(msg, Unreachable.N_OUT_OF_RANGE)
    msg = (
        f"no bag in the table lands in one stroke with N = {N_t:g} g {where}: {text} "
        f"(Q {math.exp(p.lq_range[0]):g} to {math.exp(p.lq_range[1]):g}, R "
        f"{math.exp(p.lr_range[0]):g} to {math.exp(p.lr_range[1]):g}); the nearest "
        f"reachable target is N = {nearest[0]:.4g} g with sigma = {nearest[1]:.4g}"
    )
    return UnreachableTarget(
        msg, Unreachable.N_OUT_OF_RANGE, ((float(n_lo), float(n_hi)),), nearest
    )


def _below_floor(bag: _Bag, N_t: float, N_b: float) -> UnreachableTarget:
    msg = (
        f"no bag gives N = {N_t:g} g {bag.where()}: the patch bursts at a retardation of "
        f"{N_b:.4g} g, a floor on N whatever the orifice; the nearest reachable target "
        f"is N = {N_b:.4g} g (or a weaker patch)"
    )
    return UnreachableTarget(msg, Unreachable.BELOW_PATCH_FLOOR, (), (N_b, math.nan))


def invert(
    tables: Tables, S: float, N: float, sigma: float, k: float = 0.0, burst_psi: float = 0.0
) -> Inversion:
    """Every (Q, R) in the table's range that lands in one stroke with peak
    retardation ``N`` and impact-speed ratio ``sigma``.

    Parameters
    ----------
    tables : Tables
        An opened chart database.
    S : float
        Bag-loading parameter [-].
    N : float
        Target peak retardation [g].
    sigma : float
        Target ground-impact speed over descent speed [-].
    k : float, optional
        Linear fabric stretch [-].
    burst_psi : float, optional
        Patch burst pressure, gauge [psi].

    Returns
    -------
    Inversion
        Every solution found, sorted by R and labelled, each checked by a direct solve
        that meets the targets to :data:`N_TOL` and :data:`SIGMA_TOL`; ``best`` is the
        default answer.

    Raises
    ------
    ValueError
        For bad arguments (before any work); :class:`UnreachableTarget` (a
        ``ValueError``) for targets no bag in the table's range meets at this S, k
        and burst: the message gives the achievable range of sigma along the target's
        N contour (or of N), and the nearest reachable target.

    Examples
    --------
    >>> from airbag_tables import open_tables, solve
    >>> inv = invert(open_tables(), 13.3, 6.0, 0.3)
    >>> s = solve(inv.Q, inv.R, 13.3)
    >>> abs(s.N - 6.0) <= N_TOL and abs(s.sigma - 0.3) <= SIGMA_TOL
    True
    """
    bag = _check_plane(tables, S, k, burst_psi)
    N_t = check_scalar("N", N, low=-1.0, low_open=True)
    s_t = check_scalar("sigma", sigma, low=0.0, high=1.5)
    p = _plane(tables, bag.S, bag.k, bag.burst_psi)
    N_b = bag.N_burst
    level = _level(bag, N_t)
    if level is None:
        raise _below_floor(bag, N_t, N_b)
    patch = level[1]  # the floor meets the target within the tolerance
    found = _Found()

    def g(sig: Any, lq: Any) -> Any:
        return sig - s_t

    contour, runs, rising = None, [], {}
    if patch:  # the floor's stretches on the rows
        _patch_stretches(bag, p, N_b, s_t, found)
    if N_t > N_b + 1e-9:  # the contour N = N_t proper; next to the floor, where the floor
        # already met the target, only its crossings (the table cannot tell it from the
        # floor's edge there, and every check between rows would be costly)
        contour = _Contour(bag, N_t, p)
        runs = _runs(p, _table_level(bag, N_t))
        polish = _hybr(bag, p, N_t, s_t)
        tg = [r.sigma - s_t for r in runs]
        _roots(contour, runs, tg, g, polish, found, crossings_only=bool(found.items))
        rising = polish.rising
    if patch and not found.items:  # the floor's edge, where its stretches show none
        edge = _Contour(bag, N_b, p, edge=True)
        edge_runs = _runs(p, _table_level(bag, N_b))
        tg = [r.sigma - s_t for r in edge_runs]
        _roots(edge, edge_runs, tg, g, None, found, patch=True)
        if contour is None:  # what the message describes: the target's own contour
            contour, runs = edge, edge_runs
    found.items = [it for it in found.items if _meets(it[2], N_t, s_t)]
    if not found.items:
        err = _no_sigma(bag, contour, runs, contour.N_c, s_t, found) if runs else _no_N(bag, p, N_t)
        if err is not None:
            raise err
    cands = _candidates(bag, found, rising)
    good = [c for c in cands if not c.bounced and c.T1 <= USEFUL.T1_max]
    best = min(good, key=lambda c: c.T1) if good else cands[0]
    return Inversion(tuple(cands), best)
