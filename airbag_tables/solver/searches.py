"""The compiled searches the table build runs: the burst threshold and the bounce line.

Both repeat the integration of :mod:`.integrate` along one parameter, stopping each
landing at its first rebound (``stop_at_rest``): Browning (1963) found that below the
"bounce line" in Q the load comes to rest before the ground and is thrown up again,
and that a strong patch (``Q = 0`` until it bursts) may never burst at all.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..core.constants import AMBIENT_PRESSURE_PSI
from ..core.jit import JIT_OPTIONS
from .integrate import MAX_STEPS, T_MAX, integrate
from .options import default_options
from .state import new_state
from .status import Status


@njit(**JIT_OPTIONS)
def lands_in_one_stroke(Q, R, S, k, P_burst, rtol, atol):
    """True when the load reaches the ground without first coming to rest."""
    dummy = np.empty((1, 4))
    state = new_state()
    opts = default_options()
    status = integrate(
        Q, R, S, k, P_burst, rtol, atol, T_MAX, MAX_STEPS, False, dummy, state, opts, True
    )
    return status == Status.LANDED


@njit(**JIT_OPTIONS)
def burst_threshold(R, S, k, rtol, atol, out):
    """Largest patch burst pressure [psi] that bursts, for each (R, S, k).

    Before its patch bursts a bag is sealed, whatever its orifice: it bursts only if the
    sealed bag's peak pressure (at its deepest compression, or at impact when the load
    lands on the sealed spring) exceeds the burst pressure. ``out[j]`` is that peak's
    gauge pressure.
    """
    dummy = np.empty((1, 4))
    state = new_state()
    opts = default_options()
    for j in range(R.shape[0]):
        integrate(
            0.0,
            R[j],
            S[j],
            k[j],
            1.0,
            rtol,
            atol,
            T_MAX,
            MAX_STEPS,
            False,
            dummy,
            state,
            opts,
            True,
        )
        out[j] = (state[0].P_peak - 1.0) * AMBIENT_PRESSURE_PSI


@njit(**JIT_OPTIONS)
def bounce_line(R, S, k, P_burst, q_low, q_high, rtol, atol, out):
    """Orifice parameter of the bounce line on each (R, S, k, burst) line.

    Loads with a smaller orifice come to rest and rebound before landing; with a larger
    one they land in one stroke (checked on every table line). ``out[j]`` is the
    smallest Q in ``[q_low, q_high]`` that lands in one stroke, to a relative 1e-7, by
    bisection in log Q: ``q_low`` when even that lands, NaN when ``q_high`` does not.
    """
    lo_l, hi_l = np.log(q_low), np.log(q_high)
    for j in range(R.shape[0]):
        if not lands_in_one_stroke(q_high, R[j], S[j], k[j], P_burst[j], rtol, atol):
            out[j] = np.nan
            continue
        if lands_in_one_stroke(q_low, R[j], S[j], k[j], P_burst[j], rtol, atol):
            out[j] = q_low
            continue
        a, b = lo_l, hi_l
        while b - a > 1e-7:
            m = 0.5 * (a + b)
            if lands_in_one_stroke(np.exp(m), R[j], S[j], k[j], P_burst[j], rtol, atol):
                b = m
            else:
                a = m
        out[j] = np.exp(b)
