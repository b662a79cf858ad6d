"""The Dormand-Prince 5(4) step: tableau, one step, error norm, step control, dense output.

The integrator is an adaptive Dormand-Prince 5(4) Runge-Kutta method with its
fourth-order continuous extension, with the coefficients of scipy's ``RK45``
(``scipy/integrate/_ivp/rk.py``, split the same way: the step, the error norm and the
dense output are separate functions). The right-hand side is Browning's (1963)
eq. (1) for the bag pressure and eq. (2) for the load, in their extensible-fabric form
(:func:`airbag_tables.core.model.derivatives`). Every function takes the state record
of :mod:`.state`.

The system is autonomous (no explicit time in the right-hand side), so the stage times
``c_i`` of the tableau are not needed and are not written here.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..core.jit import JIT_OPTIONS
from ..core.model import derivatives, derivatives_with
from ..core.variants import VENT_NONE, vent_area_factor

#: Runge-Kutta matrix, weights of the fifth-order solution, and the error weights
#: (fifth minus fourth order, the last one for the FSAL stage).
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
#: Coefficients of the fourth-order continuous extension (Shampine's, as in scipy).
_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)

#: Size of the first step [-].
H_FIRST: float = 1e-4
#: Floor of the step size: below it the integration stops with ``STEP_FAILURE`` [-].
H_MIN: float = 1e-13
#: Step-size control: safety factor, largest and smallest change of the step.
_SAFETY, _MAX_FACTOR, _MIN_FACTOR = 0.9, 10.0, 0.2


@njit(**JIT_OPTIONS)
def _rhs_variants(st, x):
    # the variants' right-hand side: the vent law's area factor on the orifice parameter
    # in force, and derivatives_with for a discharge law or canopy drag
    Qe = st.Qe
    if st.vent != VENT_NONE and Qe > 0.0:
        Qe = Qe * vent_area_factor(st.vent, st.vent_a, st.vent_b, st.below_switch, x[0], x[1])
    if st.extended:
        return derivatives_with(x[0], x[1], x[2], Qe, st.R, st.S, st.k, st.airborne, st.cd, st.drag)
    return derivatives(x[0], x[1], x[2], Qe, st.R, st.S, st.k, st.airborne)


@njit(**JIT_OPTIONS)
def rhs(st, x):
    """``(dP/dT, dy/dT, d2y/dT2)`` at the state ``x`` in the record's phase.

    A vent law multiplies the orifice parameter in force by its area factor; a discharge
    law or canopy drag selects :func:`~airbag_tables.core.model.derivatives_with`
    (``st.variants``). Without them this is
    :func:`~airbag_tables.core.model.derivatives` untouched.
    """
    if st.variants:
        return _rhs_variants(st, x)
    return derivatives(x[0], x[1], x[2], st.Qe, st.R, st.S, st.k, st.airborne)


@njit(**JIT_OPTIONS)
def _stage_state(st, j):
    """``st.work = s + h sum_m A[j, m] K[m]``, the state of stage ``j``."""
    s, work, K, h = st.s, st.work, st.K, st.h
    for i in range(3):
        acc = s[i]
        for m in range(j):
            acc += h * _A[j, m] * K[m, i]
        work[i] = acc


@njit(**JIT_OPTIONS)
def _new_state(st):
    """``st.s_new``, the fifth-order solution; whether it is finite with ``P > 0``."""
    s, s_new, K, h = st.s, st.s_new, st.K, st.h
    for i in range(3):
        acc = s[i]
        for m in range(6):
            acc += h * _B[m] * K[m, i]
        s_new[i] = acc
    finite = s_new[0] > 0.0
    for i in range(3):
        if not np.isfinite(s_new[i]):
            finite = False
    return finite


@njit(**JIT_OPTIONS)
def _rk_step_study(st):
    # the stages of the study's model: derivatives() called directly, so that the hot
    # loop is the one it was before the variants existed (as fast, bit for bit)
    K, work = st.K, st.work
    for j in range(1, 6):
        _stage_state(st, j)
        K[j, 0], K[j, 1], K[j, 2] = derivatives(
            work[0], work[1], work[2], st.Qe, st.R, st.S, st.k, st.airborne
        )
    finite = _new_state(st)
    if finite:
        x = st.s_new
        K[6, 0], K[6, 1], K[6, 2] = derivatives(
            x[0], x[1], x[2], st.Qe, st.R, st.S, st.k, st.airborne
        )
    return finite


@njit(**JIT_OPTIONS)
def _rk_step_variants(st):
    # the same with the variants' right-hand side
    K, work = st.K, st.work
    for j in range(1, 6):
        _stage_state(st, j)
        K[j, 0], K[j, 1], K[j, 2] = _rhs_variants(st, work)
    finite = _new_state(st)
    if finite:
        K[6, 0], K[6, 1], K[6, 2] = _rhs_variants(st, st.s_new)
    return finite


@njit(**JIT_OPTIONS)
def rk_step(st):
    """One Dormand-Prince step of size ``st.h`` from ``st.s`` to ``st.s_new``.

    Fills the stages ``st.K[1:6]`` (``st.K[0]`` is the derivative at ``st.s``) and,
    when the new state is finite with ``P > 0``, the FSAL stage ``st.K[6]``. Returns
    whether it is. The study's model and the variants (``st.variants``) have a stage
    loop each: a test on the variants inside the loop cost 15 % of the speed.
    """
    if st.variants:
        return _rk_step_variants(st)
    return _rk_step_study(st)


@njit(**JIT_OPTIONS)
def error_norm(st):
    """RMS norm of the local error estimate, scaled by ``atol + rtol |s|``.

    The height's absolute tolerance is ``st.atol_y``: ``atol``, except on a full stroke
    (:mod:`.options`), where the height is controlled relative to itself down to the
    floor.
    """
    s, s_new, K = st.s, st.s_new, st.K
    err = 0.0
    for i in range(3):
        e = 0.0
        for m in range(7):
            e += _E[m] * K[m, i]
        sc = (st.atol_y if i == 1 else st.atol) + st.rtol * max(abs(s[i]), abs(s_new[i]))
        r = st.h * e / sc
        err += r * r
    return np.sqrt(err / 3.0)


@njit(**JIT_OPTIONS)
def _reject(st, factor):
    st.h *= factor
    st.rejected_before = True
    return False


@njit(**JIT_OPTIONS)
def step(st):
    """Attempt one step; True when it is accepted.

    A rejected step shrinks ``st.h`` (by 5 when the state or the error is not finite);
    an accepted one sets ``st.factor``, the growth of the next step, never above 1
    right after a rejection. Counts steps and right-hand-side evaluations.
    """
    st.n_steps += 1
    finite = rk_step(st)
    st.n_fev += 6
    if not finite:
        return _reject(st, _MIN_FACTOR)
    err = error_norm(st)
    if not np.isfinite(err):
        return _reject(st, _MIN_FACTOR)
    if err > 1.0:
        return _reject(st, max(_MIN_FACTOR, _SAFETY * err**-0.2))
    factor = _MAX_FACTOR if err == 0.0 else min(_MAX_FACTOR, _SAFETY * err**-0.2)
    if st.rejected_before:
        factor = min(1.0, factor)
    st.rejected_before = False
    st.factor = factor
    return True


@njit(**JIT_OPTIONS)
def dense_output(st, theta, out):
    """The continuous extension at ``t + theta h`` of the accepted step, into ``out``.

    Its coefficients ``st.Qd`` are computed from the stages on the first call after the
    step (``st.have_dense``).
    """
    Qd = st.Qd
    if not st.have_dense:
        K = st.K
        for i in range(3):
            for j in range(4):
                acc = 0.0
                for m in range(7):
                    acc += K[m, i] * _P[m, j]
                Qd[i, j] = acc
        st.have_dense = True
    s0, h = st.s, st.h
    t2 = theta * theta
    for i in range(3):
        out[i] = s0[i] + h * (
            Qd[i, 0] * theta + Qd[i, 1] * t2 + Qd[i, 2] * t2 * theta + Qd[i, 3] * t2 * t2
        )
