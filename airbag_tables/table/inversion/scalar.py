"""Inverse design: roots of one variable, step for step as scipy.optimize finds them.

The inversions find thousands of roots of one variable along rows and contours, each
a few direct solves. :func:`_secant` and :func:`_brentq` take exactly the steps of
``scipy.optimize.root_scalar(method="secant")`` and ``scipy.optimize.brentq`` (the
same roots to the last bit: ``tests/test_inversion.py`` compares them), written out
here because importing scipy.optimize costs a cold command 0.15-0.3 s (it loads its
linear programming, FFT, special functions and spatial modules), more than a whole
design's solves, and scipy's Python secant loop costs more per step than a solve.
scipy.optimize stays the reference, and the methods with no copy here (MINPACK's
hybrid method, the bounded minimisation) are imported from it where first needed.
"""

from __future__ import annotations

import math
from collections.abc import Callable

#: scipy's least (and default) relative tolerance of brentq: four machine epsilons.
_RTOL = 4 * 2.220446049250313e-16


def _secant(f, x0: float, x1: float, xtol: float = 1e-10, maxiter: int = 6) -> float | None:
    """The root of ``f`` by the secant method from ``x0, x1``, step for step as
    ``scipy.optimize.root_scalar(method="secant")`` takes it (``newton`` without a
    derivative; a converged step is within ``xtol`` of the last); None where it does
    not converge within ``maxiter`` steps or meets a flat step."""
    p0, p1 = x0, x1
    q0, q1 = f(p0), f(p1)
    if abs(q1) < abs(q0):
        p0, p1, q0, q1 = p1, p0, q1, q0
    for _ in range(maxiter):
        if q1 == q0:
            return None
        if abs(q1) > abs(q0):
            p = (-q0 / q1 * p1 + p0) / (1 - q0 / q1)
        else:
            p = (-q1 / q0 * p0 + p1) / (1 - q1 / q0)
        if abs(p - p1) <= xtol:
            return p
        p0, q0 = p1, q1
        p1 = p
        q1 = f(p1)
    return None


def _brentq(
    f: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = 2e-12,
    rtol: float = _RTOL,
    maxiter: int = 100,
) -> float:
    """A root of ``f`` in ``[a, b]`` by Brent's method, step for step as
    ``scipy.optimize.brentq`` (Brent 1973, as in scipy's ``Zeros/brentq.c``) with its
    errors: ``ValueError`` where ``f`` has one sign at both ends or is NaN, and
    ``RuntimeError`` where ``maxiter`` steps do not converge."""

    def fx(x: float) -> float:
        v = f(x)
        if math.isnan(v):
            msg = f"The function value at x={x} is NaN; solver cannot continue."
            raise ValueError(msg)
        return v

    xpre, xcur = float(a), float(b)
    xblk = fblk = spre = scur = 0.0
    fpre, fcur = fx(xpre), fx(xcur)
    if fpre * fcur > 0:
        msg = "f(a) and f(b) must have different signs"
        raise ValueError(msg)
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # a good short step
                spre, scur = scur, stry
            else:  # bisect
                spre = scur = sbis
        else:  # bisect
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = fx(xcur)
    msg = f"Failed to converge after {maxiter} iterations, value is {xcur}."
    raise RuntimeError(msg)
