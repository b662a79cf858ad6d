"""Fast, event-exact integration of one landing, and of many.

Integrates Browning's (1963) eq. (1) for the bag pressure and eq. (2) for the load
motion, in the extensible-fabric form (base area ``g(P) B0``) with the bursting patch,
from touchdown (``P = 1``, ``y = 1``, ``dy/dT = -1``) to the ground (``y = 0.15``),
or with the variants of :mod:`.options` (pre-pressure ``P = P0`` at touchdown, another
residual stroke, discharge law, vent law or canopy drag).
The step and its error control are :mod:`.rk`, the events :mod:`.events`; this module
holds the loop and what it does after each accepted step:

* the peak retardation ``N`` is the true maximum: wherever ``dP/dT`` changes sign from
  positive to negative inside a step, its zero is found on the continuous extension
  and the retardation evaluated there (:func:`_peak`);
* a bounce is counted each time the load comes to rest and moves up again
  (``dy/dT`` crosses zero upwards) before reaching the ground (:func:`_rebound`);
* the history, when asked for, gets every step, every peak and the impact.

A landing that does not reach the ground by ``T = t_max`` ends with status
``NOT_LANDED``; a sealed bag (no orifice, or the patch not yet burst) that throws the
load back up ends with ``SEALED_REBOUND`` at once, since a sealed bag is an adiabatic
spring and every later compression repeats the first; numerical failure ends with
``STEP_LIMIT`` or ``STEP_FAILURE``. No input that passed validation raises inside the
integrator.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..core.jit import JIT_OPTIONS
from ..core.model import canopy_drag, residual_energy, retardation
from ..core.threads import serialised
from .events import (
    EV_GROUND,
    EV_NONE,
    EV_PEAK,
    EV_RETARDATION_PEAK,
    end_of_step,
    event_value,
    find_event,
    locate,
    switch_phase,
)
from .options import apply_options
from .rk import H_FIRST, H_MIN, dense_output, rhs, step
from .state import new_state
from .status import Status

#: Default relative and absolute tolerances of the integrator. Chosen from the
#: accuracy test (tests/test_solver_accuracy.py, 253 random points against an
#: independent rtol = 1e-11 integration): the largest errors of landings in one stroke
#: were 2.7e-5 relative in N, 2.1e-5 in sigma and 1.8e-5 in T1, and 5.4e-5 relative in
#: T1 after rebounds, inside the 1e-4 target the test asserts.
RTOL: float = 1e-7
ATOL: float = 1e-9
#: Non-dimensional time limit: a load not on the ground by then is NOT_LANDED.
#: About 50 times the longest useful compression time (T1 <= 3); a slowly sinking
#: heavy load with a very small orifice can take longer.
T_MAX: float = 150.0
#: Largest number of accepted and rejected steps of one landing.
MAX_STEPS: int = 200_000


@njit(**JIT_OPTIONS)
def _record(st, hist, t, x):
    """Row ``st.n_hist`` of the history: ``t`` and the state ``x`` (while there is room)."""
    if st.record:
        if st.n_hist < hist.shape[0]:
            hist[st.n_hist, 0] = t
            hist[st.n_hist, 1] = x[0]
            hist[st.n_hist, 2] = x[1]
            hist[st.n_hist, 3] = x[2]
        st.n_hist += 1


@njit(**JIT_OPTIONS)
def _retardation(st, x):
    """Retardation [g] at the state ``x`` on the bag: eq. (2)'s, plus the canopy's drag."""
    n = retardation(x[0], st.S, st.k)
    return n + canopy_drag(x[2], True) if st.drag else n


@njit(**JIT_OPTIONS)
def _start(st, Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, record, stop_at_rest, opts):
    """Touchdown: the problem, ``P = P0``, ``y = 1``, ``dy/dT = -1``, no results yet."""
    st.Q, st.R, st.S, st.k, st.P_burst = Q, R, S, k, P_burst
    st.rtol, st.atol, st.t_max, st.max_steps = rtol, atol, t_max, max_steps
    st.record, st.stop_at_rest = record, stop_at_rest
    apply_options(st, opts)
    st.s[0], st.s[1], st.s[2] = st.P0, 1.0, -1.0
    st.t = 0.0
    st.sealed = P_burst > 1.0
    st.airborne = False
    st.Qe = 0.0 if st.sealed else Q
    st.N = _retardation(st, st.s)
    st.P_peak = st.s[0]
    st.N_flow = st.sigma = st.T1 = st.P1 = st.residual_energy = np.nan
    st.lifted = False
    st.T_peak = 0.0
    st.bounces = st.n_steps = st.n_hist = 0
    st.n_fev = 1
    st.K[0, 0], st.K[0, 1], st.K[0, 2] = rhs(st, st.s)
    st.h = H_FIRST
    st.rejected_before = False


@njit(**JIT_OPTIONS)
def _peak_with_drag(st, hist):
    """:func:`_peak` with canopy drag: the retardation depends on ``dy/dT`` too, and
    peaks where its own rate (:func:`~airbag_tables.core.model.retardation_rate`)
    vanishes."""
    work = st.work
    r_start = event_value(st, EV_RETARDATION_PEAK, st.s)
    r_end = event_value(st, EV_RETARDATION_PEAK, st.s_new)
    if r_start > 0.0 and r_end < 0.0:
        th = min(locate(st, EV_RETARDATION_PEAK, r_start, r_end), st.theta)
        dense_output(st, th, work)
        n_peak = _retardation(st, work)
        if not st.sealed and not (n_peak <= st.N_flow):
            st.N_flow = n_peak
        if n_peak > st.N:
            st.N = n_peak
            st.T_peak = st.t + th * st.h
            st.P_peak = work[0]
        _record(st, hist, st.t + th * st.h, work)
    n_end = _retardation(st, st.s_new)
    if n_end > st.N:
        st.N = n_end
        st.T_peak = st.t_new
        st.P_peak = st.s_new[0]


@njit(**JIT_OPTIONS)
def _peak(st, hist):
    """The largest retardation in the accepted step: at a pressure maximum, and at its end.

    Only while the bag stands on the ground (not airborne). ``N_flow`` keeps the largest
    at a pressure maximum with the orifice open. With canopy drag,
    :func:`_peak_with_drag`.
    """
    if st.drag:
        _peak_with_drag(st, hist)
        return
    K, work = st.K, st.work
    if K[0, 0] > 0.0 and st.dP_end < 0.0:
        th = min(locate(st, EV_PEAK, K[0, 0], st.dP_end), st.theta)
        dense_output(st, th, work)
        n_peak = retardation(work[0], st.S, st.k)
        if not st.sealed and not (n_peak <= st.N_flow):  # NaN until the first
            st.N_flow = n_peak
        if n_peak > st.N:
            st.N = n_peak
            st.T_peak = st.t + th * st.h
            st.P_peak = work[0]
        _record(st, hist, st.t + th * st.h, work)
    n_end = retardation(st.s_new[0], st.S, st.k)
    if n_end > st.N:
        st.N = n_end
        st.T_peak = st.t_new
        st.P_peak = st.s_new[0]


@njit(**JIT_OPTIONS)
def _rebound(st):
    """Count a bounce when the load came to rest in the step; True when that ends it.

    A sealed bag is conservative: every later compression is the same, so the burst
    pressure is never reached and the load never lands. (``stop_at_rest``: the caller
    only asks whether the load rebounds.)
    """
    if st.s[2] < 0.0 and st.s_new[2] >= 0.0:
        st.bounces += 1
        return st.Qe == 0.0 or st.stop_at_rest
    return False


@njit(**JIT_OPTIONS)
def _advance(st, hist):
    """Move to the step's end (or its event) and record it."""
    st.t = st.t_new
    s, s_new = st.s, st.s_new
    for i in range(3):
        s[i] = s_new[i]
    _record(st, hist, st.t, s)


@njit(**JIT_OPTIONS)
def _next_step(st):
    """The event's change of phase, the first stage and the size of the next step."""
    switch_phase(st)
    K = st.K
    if st.kind != EV_NONE:
        K[0, 0], K[0, 1], K[0, 2] = rhs(st, st.s)
        st.n_fev += 1
        st.h = st.h * st.theta if st.theta > 0.0 else st.h
    else:
        for i in range(3):
            K[0, i] = K[6, i]
        st.h *= st.factor
    if st.t + st.h > st.t_max:
        st.h = max(st.t_max - st.t, H_MIN)


@njit(**JIT_OPTIONS)
def _landed(st):
    """The results at the ground; the status of the landing."""
    s = st.s
    st.sigma = -s[2]
    st.T1 = st.t
    if st.y_end > st.y_ground:  # a full stroke: the last Y_FLOOR at the impact speed
        st.T1 += (st.y_end - st.y_ground) / st.sigma
    st.P1 = s[0]
    st.residual_energy = residual_energy(s[0], st.R, st.S, st.k, st.y_ground)
    st.lifted = retardation(s[0], st.S, st.k) >= 0.0
    return Status.LANDED if st.bounces == 0 else Status.LANDED_AFTER_BOUNCE


@njit(**JIT_OPTIONS)
def integrate(
    Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, record, hist, state, opts, stop_at_rest=False
):
    """Integrate one landing; see the module docstring.

    ``state`` is a one-element :data:`.state.STATE` array (:func:`.state.new_state`);
    ``opts`` the variants' options row (:mod:`.options`);
    the results are its fields (``N``, ``sigma``, ``T1``, ... NaN where undefined) and
    ``n_hist`` history rows are written to ``hist`` when ``record``. Returns the
    :class:`Status`. With ``stop_at_rest`` the integration stops at the first rebound
    with ``LANDED_AFTER_BOUNCE`` (or ``SEALED_REBOUND`` when sealed): enough to tell
    whether the load lands in one stroke.
    """
    st = state[0]
    _start(st, Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, record, stop_at_rest, opts)
    _record(st, hist, st.t, st.s)
    while True:
        if st.t >= st.t_max:
            return Status.NOT_LANDED
        if st.n_steps >= st.max_steps:
            return Status.STEP_LIMIT
        if st.h < H_MIN:
            return Status.STEP_FAILURE
        if not step(st):
            continue
        find_event(st)
        end_of_step(st)
        rebound = False
        if not st.airborne:
            _peak(st, hist)
            rebound = _rebound(st)
        _advance(st, hist)
        if rebound:
            return Status.SEALED_REBOUND if st.Qe == 0.0 else Status.LANDED_AFTER_BOUNCE
        if st.kind == EV_GROUND:
            return _landed(st)
        _next_step(st)


@njit(**JIT_OPTIONS)
def integrate_point(Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, record, hist, opts):
    """:func:`integrate` for a caller in Python: ``(status, results)``.

    ``results`` is the tuple of the record's :data:`.state.RESULT_FIELDS`, so that no
    record crosses into Python (reading one there costs microseconds a field), and
    ``status`` is the :class:`.Status` code as a plain integer (a member would be
    boxed into Python through the enum's constructor, a microsecond or two a call):
    :data:`.status.STATUSES` gives the member.
    """
    state = new_state()
    status = integrate(Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, record, hist, state, opts)
    st = state[0]
    return status.value, (
        st.N,
        st.sigma,
        st.T1,
        st.P1,
        st.residual_energy,
        st.bounces,
        st.lifted,
        st.T_peak,
        st.P_peak,
        st.N_flow,
        st.n_steps,
        st.n_fev,
        st.n_hist,
    )


@njit(**JIT_OPTIONS)
def _integrate_one(
    j, Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, out_f, out_i, dummy, state, opts
):
    """Point ``j`` of a batch, its results written to column ``j`` of ``out_f``, ``out_i``.

    ``opts`` holds one options row per point, or a single row for all.
    """
    row = opts[j] if opts.shape[0] > 1 else opts[0]
    status = integrate(
        Q[j], R[j], S[j], k[j], P_burst[j], rtol, atol, t_max, max_steps, False, dummy, state, row
    )
    st = state[0]
    landed = status <= Status.LANDED_AFTER_BOUNCE
    out_f[0, j] = st.N if landed else np.nan
    out_f[1, j] = st.sigma
    out_f[2, j] = st.T1
    out_f[3, j] = st.P1
    out_f[4, j] = st.residual_energy
    out_f[5, j] = st.P_peak if landed else np.nan
    out_f[6, j] = st.N_flow if landed else np.nan
    out_i[0, j] = status
    out_i[1, j] = st.bounces
    out_i[2, j] = 1 if st.lifted else 0
    out_i[3, j] = st.n_steps


@njit(**JIT_OPTIONS)
def _integrate_batch(Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, out_f, out_i, opts):
    dummy = np.empty((1, 4))
    state = new_state()
    for j in range(Q.shape[0]):
        _integrate_one(
            j, Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, out_f, out_i, dummy, state, opts
        )


#: Points per thread task of :func:`_integrate_batch_parallel`.
_PARALLEL_CHUNK = 64


@serialised  # one parallel region at a time (core.threads)
@njit(**JIT_OPTIONS, parallel=True)
def _integrate_batch_parallel(
    Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, out_f, out_i, opts
):
    n = Q.shape[0]
    for c in prange((n + _PARALLEL_CHUNK - 1) // _PARALLEL_CHUNK):
        dummy = np.empty((1, 4))
        state = new_state()
        for j in range(_PARALLEL_CHUNK * c, min(_PARALLEL_CHUNK * (c + 1), n)):
            _integrate_one(
                j,
                Q,
                R,
                S,
                k,
                P_burst,
                rtol,
                atol,
                t_max,
                max_steps,
                out_f,
                out_i,
                dummy,
                state,
                opts,
            )
