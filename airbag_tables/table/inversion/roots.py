"""Inverse design: roots."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .contour import _Contour, _Found, _inside
from .plane import _Bag, _Run
from .results import _END_TOL, _EXIT_REACH, _MARGIN
from .scalar import _brentq


@njit(cache=True)
def _lower_bound(a, fa, da, b, fb, db):
    """Least value on ``[a, b]`` of a convex function with values ``fa, fb`` and slopes
    ``da, db`` at the ends: the lowest point of the upper envelope of its tangents
    there. A missing (NaN) slope bounds nothing on its side (it could be as steep as
    any), so with one tangent the bound is that line's least value on the interval,
    and with none, -inf."""
    have_a, have_b = np.isfinite(da), np.isfinite(db)
    if not (have_a or have_b):
        return -math.inf
    if not have_b:
        return min(fa, fa + da * (b - a))
    if not have_a:
        return min(fb, fb + db * (a - b))
    low = min(max(fa, fb + db * (a - b)), max(fa + da * (b - a), fb))  # at the ends
    if da != db:
        xc = (fb - fa + da * a - db * b) / (da - db)  # where the tangents cross
        if a < xc < b:
            low = min(low, max(fa + da * (xc - a), fb + db * (xc - b)))
    return low


@njit(cache=True)
def _suspect_flags(x, g, rough, margin):
    # _suspects' test on every interval (compiled: a loop of scalars)
    n = len(g)
    out = np.zeros(max(n - 1, 0), dtype=np.bool_)
    for i in range(n - 1):
        if not g[i] * g[i + 1] > 0:
            continue
        sign = 1.0 if g[i] > 0 else -1.0
        lim = margin * (4.0 if rough[i] or rough[i + 1] else 1.0)
        # the slopes of the intervals before and after (NaN: none); for a convex curve
        # their lines through the interval's ends lie below it inside
        da = np.nan
        if i >= 1 and x[i] != x[i - 1]:
            da = (g[i] - g[i - 1]) / (x[i] - x[i - 1])
        db = np.nan
        if i + 2 < n and x[i + 2] != x[i + 1]:
            db = (g[i + 2] - g[i + 1]) / (x[i + 2] - x[i + 1])
        low = _lower_bound(x[i], sign * g[i], sign * da, x[i + 1], sign * g[i + 1], sign * db)
        out[i] = low < lim
    return out


def _suspects(x: np.ndarray, g: np.ndarray, rough: np.ndarray, margin: float) -> list[int]:
    """Intervals ``[x[i], x[i+1]]`` where the table's ``g`` keeps one sign but a pair of
    zeros may hide: the lines of the outer intervals, carried in from the ends, meet
    within the margin of zero (four margins next to rough cells), or an end is that
    close to it."""
    return np.flatnonzero(_suspect_flags(x, g, rough, margin)).tolist()


def _prescreen(
    bag: _Bag, N_c: float, g, suspects: list[tuple[_Run, int]]
) -> list[tuple[_Run, int]]:
    """The suspect intervals that linearised direct solves leave open.

    At each end's table point, batches of solves with their finite-difference
    Jacobian: Newton steps in log Q onto the direct contour (a second batch where the
    table was far off), then ``g`` there and its slope along the contour; the
    tangents' lower bound (:func:`_lower_bound`) clears the interval when it stays
    clearly on one side of zero. An end whose solves do not all land in one stroke,
    or that stays far from the direct contour, leaves it open.
    """
    if not suspects:
        return []
    h = 1e-4
    runs = {id(run): run for run, _ in suspects}
    ends = sorted({(id(run), j) for run, i in suspects for j in (i, i + 1)})
    lq = np.array([runs[r].lq[j] for r, j in ends])
    lr = np.array([runs[r].lr[j] for r, j in ends])
    # an end where the table's contour leaves the landed side moves toward its row
    # while it does not land (the stretch beyond is the run end's own check)
    inner = []
    for r, j in ends:
        run = runs[r]
        last = len(run.lr) - 1
        exit_end = (j == 0 and run.exit_lo) or (j == last and run.exit_hi)
        inner.append(((j == 0 and 1) or last - 1) if exit_end and last >= 1 else -1)
    pairs = list(zip(ends, inner, strict=True))
    in_lq = np.array([runs[r].lq[i] if i >= 0 else np.nan for (r, _), i in pairs])
    in_lr = np.array([runs[r].lr[i] if i >= 0 else np.nan for (r, _), i in pairs])
    m = len(ends)
    todo = np.ones(m, dtype=bool)
    ok = np.zeros(m, dtype=bool)
    value, slope = np.full(m, np.nan), np.full(m, np.nan)
    for _ in range(4):
        idx = np.flatnonzero(todo)
        if not idx.size:
            break
        q, r = lq[idx], lr[idx]
        n = idx.size
        s = bag.solve_many(np.concatenate([q, q + h, q]), np.concatenate([r, r, r + h]))
        land = (s.status[:n] == 0) & (s.status[n : 2 * n] == 0) & (s.status[2 * n :] == 0)
        G = g(s.sigma, np.log(s.Q))
        with np.errstate(invalid="ignore", divide="ignore"):
            N_q = (s.N[n : 2 * n] - s.N[:n]) / h
            N_r = (s.N[2 * n :] - s.N[:n]) / h
            g_q = (G[n : 2 * n] - G[:n]) / h
            g_r = (G[2 * n :] - G[:n]) / h
            step = -(s.N[:n] - N_c) / N_q
            val = G[:n] + g_q * step
            slo = g_r - g_q * N_r / N_q
        good = land & np.isfinite(val) & np.isfinite(slo)
        close = good & (np.abs(step) < 0.005)
        ok[idx[close]] = True
        value[idx[close]], slope[idx[close]] = val[close], slo[close]
        again = good & ~close & (np.abs(step) < 0.5)
        lq[idx[again]] += step[again]
        inward = ~land & np.isfinite(in_lr[idx])
        for arr, to in ((lq, in_lq), (lr, in_lr)):
            arr[idx[inward]] = 0.5 * (arr[idx[inward]] + to[idx[inward]])
        todo[:] = False
        todo[idx[again | inward]] = True
    at = {e: n for n, e in enumerate(ends)}
    out = []
    for run, i in suspects:
        a, b = at[(id(run), i)], at[(id(run), i + 1)]
        if not (ok[a] and ok[b]) or value[a] * value[b] <= 0:
            out.append((run, i))
            continue
        sign = math.copysign(1.0, value[a])
        low = _lower_bound(
            lr[a], sign * value[a], sign * slope[a], lr[b], sign * value[b], sign * slope[b]
        )
        if low < 2e-3:
            out.append((run, i))
    return out


class _Crossed(Exception):
    """Raised inside a minimisation at the first point across zero."""

    def __init__(self, x: float) -> None:
        self.x = x


def _last_on(contour: _Contour, run: _Run, g, lr_in: float, lr_out: float) -> float:
    """The height, between ``lr_in`` (contour there) and ``lr_out`` (not), where the
    direct contour leaves the landed side or the table, to :data:`_END_TOL` in log R
    (bisection)."""
    a, b = lr_in, lr_out
    while abs(b - a) > _END_TOL:
        m = 0.5 * (a + b)
        if np.isfinite(contour.value(run, g, m)):
            a = m
        else:
            b = m
    return a


def _brackets_in(
    contour: _Contour, run: _Run, g, x0: float, x1: float
) -> list[tuple[float, float]]:
    """Brackets of zeros of ``g`` along the direct contour between heights ``x0`` and
    ``x1``, where the table may hide a pair of zeros (or its crossing was not there).

    The direct contour at the interval's ends (where the contour leaves the landed
    side inside it, at its last height instead): a sign change is a bracket. Else the
    ends' tangents along the contour bound a convex curve from below; when that bound
    reaches zero, a bounded minimisation (stopped at the first point across zero)
    gives two brackets, or none.
    """
    xs = [float(x0), float(x1)]
    gs = [contour.value(run, g, x) for x in xs]
    for e in (0, 1):
        if not np.isfinite(gs[e]) and np.isfinite(gs[1 - e]):
            xs[e] = _last_on(contour, run, g, xs[1 - e], xs[e])
            gs[e] = contour.value(run, g, xs[e])
    if not all(np.isfinite(gs)) or xs[0] == xs[1]:
        return []
    if gs[0] * gs[1] <= 0:
        return [(xs[0], xs[1])]
    sign = math.copysign(1.0, gs[0])
    da, db = (sign * contour.slope(run, g, x) for x in xs)
    if _lower_bound(xs[0], sign * gs[0], da, xs[1], sign * gs[1], db) > 0:
        return []

    def obj(lr: float) -> float:
        v = contour.value(run, g, lr)
        if np.isfinite(v) and sign * v <= 0:
            raise _Crossed(lr)
        return 1.0 if not np.isfinite(v) else sign * v

    from scipy.optimize import minimize_scalar  # on use: a slow import for a cold start

    try:
        minimize_scalar(obj, bounds=(xs[0], xs[1]), method="bounded", options={"xatol": 1e-4})
    except _Crossed as hit:
        return [(xs[0], hit.x), (hit.x, xs[1])]
    return []


#: Past a zero found at a run's exit, the search for a second one starts this far on
#: (log R): clear of the first zero's bracket.
_AFTER_STEP = 1e-3


def _heads_to_zero(x: np.ndarray, g: np.ndarray, end: int, margin: float) -> bool:
    """At a run end where the table's contour leaves the landed side: ``g`` there is
    within two margins of zero, or heading through zero within two more rows (the slope
    of the run's last interval of nonzero length: near the bounce line sigma falls
    faster than that toward the contour's end)."""
    if abs(g[end]) < 2 * margin:
        return True
    step_in = 1 if end == 0 else -1
    inner = end + step_in
    while 0 <= inner < len(g) and x[inner] == x[end]:
        inner += step_in
    if not 0 <= inner < len(g):
        return True  # no slope to judge by: check
    if g[end] * g[inner] <= 0:
        return False  # a crossing: seeded already
    dx = x[end] - x[inner]
    slope = (g[end] - g[inner]) / dx
    step = math.copysign(max(abs(dx), 2 * _EXIT_REACH), dx)
    return (g[end] + slope * step) * g[end] <= 0


def _exit_brackets(
    contour: _Contour, run: _Run, g, end: int, after: float | None = None
) -> list[tuple[float, float]]:
    """A bracket of a zero of ``g`` between the last table row of a run (or just past
    a zero already found there, at height ``after``) and the end of the direct contour
    beyond it (where it meets the bounce line or leaves the table), found by
    bisection; at most one row spacing past the table's end."""
    inner = 1 if end == 0 else len(run.lr) - 2
    gap = run.lr[end] - run.lr[inner]
    direction = math.copysign(1.0, gap) if gap != 0 else (-1.0 if end == 0 else 1.0)
    x_in = float(run.lr[inner]) if after is None else after + direction * _AFTER_STEP
    g_in = contour.value(run, g, x_in)
    if not np.isfinite(g_in):
        return []
    lo, hi = contour.plane.lr_range
    x_out = min(max(float(run.lr[end]) + direction * _EXIT_REACH, lo), hi)
    if after is not None and (x_out - x_in) * direction <= 0:
        return []
    if np.isfinite(contour.value(run, g, x_out)):
        x_end = x_out
    else:
        x_end = _last_on(contour, run, g, x_in, x_out)
    g_end = contour.value(run, g, x_end)
    if np.isfinite(g_end) and g_in * g_end <= 0:
        return [(min(x_in, x_end), max(x_in, x_end))]
    return []


def _along(contour: _Contour, run: _Run, g, lr_a: float, lr_b: float):
    """A zero of ``g`` along the direct contour between two heights (brentq), as
    (lq, lr, solve), or None when ``g`` does not change sign there."""

    def G(lr: float) -> float:
        return contour.value(run, g, lr)

    ga, gb = G(lr_a), G(lr_b)
    # the contour ends inside: its last height (:data:`_END_TOL`)
    if np.isfinite(ga) and not np.isfinite(gb):
        lr_b = _last_on(contour, run, g, lr_a, lr_b)
        gb = G(lr_b)
    elif np.isfinite(gb) and not np.isfinite(ga):
        lr_a = _last_on(contour, run, g, lr_b, lr_a)
        ga = G(lr_a)
    if not (np.isfinite(ga) and np.isfinite(gb)) or ga * gb > 0:
        return None
    x = lr_a if ga == 0 else lr_b if gb == 0 else _brentq(G, lr_a, lr_b, xtol=1e-10)
    c = contour.at(x, float(np.interp(x, run.lr, run.lq)))
    return None if c is None else (c[0], x, c[1])


def _resolve(contour: _Contour, run: _Run, g, a: float, b: float, polish):
    """The zero of ``g`` in a bracket of heights along the direct contour: ``polish``
    from the secant point of the bracket's ends, else brentq along the contour."""
    if polish is not None:
        ca = contour.at(a, float(np.interp(a, run.lr, run.lq)))
        cb = contour.at(b, float(np.interp(b, run.lr, run.lq)))
        if ca is not None and cb is not None:
            ga = g(ca[1].sigma, ca[0])
            gb = g(cb[1].sigma, cb[0])
            u = ga / (ga - gb) if ga != gb else 0.5
            hit = polish((ca[0] + u * (cb[0] - ca[0]), a + u * (b - a)))
            if hit is not None and min(a, b) - 1e-6 <= hit[1] <= max(a, b) + 1e-6:
                return hit
    return _along(contour, run, g, a, b)


def _roots(
    contour: _Contour,
    runs: list[_Run],
    table_g: list[np.ndarray],
    g,
    polish,
    found: _Found,
    patch: bool = False,
    crossings_only: bool = False,
) -> None:
    """Every zero of ``g`` along the contour, into ``found``.

    ``table_g`` is ``g`` on each run's table points. ``polish(z0)`` refines a seed
    (lq, lr) by direct solves to (lq, lr, solve) or None (None: brentq along the
    direct contour). Crossings of the table's curve are seeded; intervals where it
    may hide a pair of zeros are screened (:func:`_prescreen`) and checked
    (:func:`_brackets_in`); so are the run ends where it leaves the landed side
    (not with ``crossings_only``).
    """
    brackets: list[tuple[_Run, float, float]] = []
    suspects: list[tuple[_Run, int]] = []
    for run, tg in zip(runs, table_g, strict=True):
        n = len(tg)
        for i in range(n - 1):
            a, b = tg[i], tg[i + 1]
            if not (a == 0 or a * b < 0):
                continue
            u = a / (a - b) if a != b else 0.5
            z0 = (
                run.lq[i] + u * (run.lq[i + 1] - run.lq[i]),
                run.lr[i] + u * (run.lr[i + 1] - run.lr[i]),
            )
            lo, hi = float(run.lr[i]), float(run.lr[i + 1])
            # a solution right at an end belongs to the neighbour as much: not this one's
            if found.within(lo, hi, inner=0.01):
                continue
            hit = None if polish is None else polish(z0)
            if hit is not None:
                found.add(*hit, patch)
            if not found.within(lo, hi, inner=0.01):  # none, or a neighbour's root
                brackets.append((run, lo, hi))
        if crossings_only:
            continue
        suspects += [(run, i) for i in _suspects(run.lr, tg, run.rough, _MARGIN)]
        for end, is_exit in ((0, run.exit_lo), (n - 1, run.exit_hi)):
            if not (is_exit and n >= 2 and _heads_to_zero(run.lr, tg, end, _MARGIN)):
                continue
            if polish is not None:  # a seed where the table's contour leaves the table
                inner = 1 if end == 0 else n - 2
                hit = polish(
                    (0.5 * (run.lq[end] + run.lq[inner]), 0.5 * (run.lr[end] + run.lr[inner]))
                )
                if hit is not None:
                    found.add(*hit, patch)
                    # a second zero may lie past it, before the direct contour ends:
                    # sigma can dip through the target and back next to the bounce line
                    brackets += [
                        (run, a, b) for a, b in _exit_brackets(contour, run, g, end, hit[1])
                    ]
                    continue
            brackets += [(run, a, b) for a, b in _exit_brackets(contour, run, g, end)]
    for run, i in _prescreen(contour.bag, contour.N_c, g, suspects):
        brackets += [
            (run, a, b) for a, b in _brackets_in(contour, run, g, run.lr[i], run.lr[i + 1])
        ]
    for run, a, b in brackets:
        if found.within(a, b, inner=0.01):
            continue
        hit = _resolve(contour, run, g, a, b, polish)
        if hit is None:  # no sign change by direct solves: a pair may still hide there
            for a2, b2 in _brackets_in(contour, run, g, a, b):
                if (a2, b2) != (a, b) and not found.within(a2, b2):
                    hit2 = _resolve(contour, run, g, a2, b2, polish)
                    if hit2 is not None and _inside(contour.plane, hit2[0], hit2[1]):
                        found.add(*hit2, patch)
        elif _inside(contour.plane, hit[0], hit[1]):
            found.add(*hit, patch)
