"""The events of a landing, found inside an accepted step and located on its dense output.

Every discontinuity of the model is an event, located on the continuous extension of
the step (:func:`.rk.dense_output`) by a bracketing root finder (all but
``EV_EQUALISED``, which takes the step's end); the integration is restarted there
(:func:`switch_phase`):

* ``EV_GROUND``: ground contact, ``y = 0.15`` (the packed bag's lost stroke), terminal;
* ``EV_BURST``: the orifice patch bursts where ``P`` first reaches
  ``1 + burst_psi/14.7`` (Browning (1963) models the strong patch as ``Q = 0`` until
  then; his program opened the orifice at the next step, this locates it);
* ``EV_LIFTOFF`` and ``EV_TOUCHDOWN``: on a rebound the load leaves the top of the
  bag (``y = 1``, going up) and lands on it again (``y = 1``, going down);
* ``EV_EQUALISED``: while the load is off the bag, the bag's pressure reaches ambient
  (``P = 1``). The bag's volume is then fixed, so the orifice flow alone moves ``P``
  (eq. (1) with the bag at rest), and the flow goes as ``sqrt|P - 1|``: ``P`` arrives
  at ambient in a finite time and stays there (``alpha(1) = 0``), but the right-hand
  side has no bounded slope at ambient, and the steps stall next to it. Measured on
  the bag Q = 0.108, R = 0.059, S = 30.48 (8 bounces, 5 flights of 85 time units in
  all): 2,769 of its 3,417 steps were in flight, ``P`` stuck 7e-7 from ambient where
  the exact solution had reached it within 0.02, and its T1 was 0.4 % off the
  independent reference; with this event, 777 steps and 1.4e-5. At the end of the
  step that brings ``P`` within :data:`P_EQUALISED` of ambient, or across it, ``P``
  is set to 1 (no location: near ambient ``P`` goes as the square of the time left,
  and off the bag it moves nothing), and it then stays 1 to the last bit (every
  stage's ``dP/dT`` is 0, for every discharge and vent law: their flow vanishes at
  ambient) until the load lands on the bag again. (A relief valve shut below its
  opening pressure leaves ``P`` where it is: the rule then only rounds a pressure
  already within ``P_EQUALISED`` of ambient.)
* ``EV_PEAK``: ``dP/dT = 0`` from above, where the retardation of eq. (2) peaks
  between steps (used by the peak search and to find a burst before a pressure
  maximum; it does not restart the integration); ``EV_RETARDATION_PEAK`` is the
  same for the retardation with canopy drag, which also depends on ``dy/dT``;
* the variants' switches (:mod:`airbag_tables.core.variants`): ``EV_SWITCH``, the
  load passing a double orifice's switch height (either way), and
  ``EV_VALVE_OPEN``/``EV_VALVE_FULL``, the pressure passing a relief valve's opening
  or full-open pressure (either way).

The ground is ``y = st.y_end``: the residual stroke, or :data:`.options.Y_FLOOR`
for a full stroke.

The event functions are plain differences that change sign at the event, as scipy's
``solve_ivp`` events are.
"""

from __future__ import annotations

from numba import njit

from ..core.jit import JIT_OPTIONS
from ..core.model import retardation_rate
from ..core.variants import VENT_DOUBLE_ORIFICE, VENT_RELIEF_VALVE
from .rk import dense_output, rhs

EV_NONE = 0
EV_GROUND = 1
EV_BURST = 2
EV_LIFTOFF = 3
EV_TOUCHDOWN = 4
EV_PEAK = 5
EV_SWITCH = 6
EV_VALVE_OPEN = 7
EV_VALVE_FULL = 8
EV_RETARDATION_PEAK = 9
EV_EQUALISED = 10

#: Off the bag, a pressure ratio within this of 1 is taken as ambient (``EV_EQUALISED``)
#: [-]. A fixed constant of the model, whatever the tolerance asked for: ten times the
#: default relative tolerance, which cannot resolve ``P`` closer to the end of a
#: square-root flow law (over 6,000 random bags, 1e-5 saved no more steps, and 1e-7
#: few; the steps at 1e-6: docs/measurements.md, "Build time and memory").
P_EQUALISED: float = 1e-6


@njit(**JIT_OPTIONS)
def event_value(st, kind, x):
    """The event function ``kind`` at the state ``x``; it changes sign at the event."""
    if kind == EV_GROUND:
        return x[1] - st.y_end
    if kind == EV_BURST:
        return x[0] - st.P_burst
    if kind in (EV_LIFTOFF, EV_TOUCHDOWN):
        return x[1] - 1.0
    if kind == EV_SWITCH:
        return x[1] - st.vent_b
    if kind == EV_VALVE_OPEN:
        return x[0] - st.vent_a
    if kind == EV_VALVE_FULL:
        return x[0] - st.vent_b
    if kind == EV_RETARDATION_PEAK:
        d = rhs(st, x)
        return retardation_rate(x[0], x[2], d[0], d[2], st.S, st.k, st.drag)
    # EV_PEAK: dP/dT on the continuous extension
    return rhs(st, x)[0]


@njit(**JIT_OPTIONS)
def locate(st, kind, f_lo, f_hi, theta_hi=1.0):
    """Zero of the event function ``kind`` on theta in (0, theta_hi] of the step.

    Illinois regula falsi on the dense output, from the values ``f_lo`` at the step's
    start and ``f_hi`` at ``theta_hi``, which bracket the zero. Overwrites ``st.work``.
    """
    work = st.work
    a, b = 0.0, theta_hi
    fa, fb = f_lo, f_hi
    side = 0
    for _ in range(80):
        c = (a * fb - b * fa) / (fb - fa)
        if not (a < c < b):
            c = 0.5 * (a + b)
        dense_output(st, c, work)
        fc = event_value(st, kind, work)
        if fc == 0.0 or (b - a) < 1e-14:
            return c
        if (fc > 0.0) == (fb > 0.0):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
        if abs(b - a) < 1e-13:
            break
    return b if abs(fb) < abs(fa) else a


@njit(**JIT_OPTIONS)
def _earlier(st, kind, theta):
    if theta < st.theta:
        st.kind, st.theta = kind, theta


@njit(**JIT_OPTIONS)
def _burst_event(st):
    # The patch bursts where P first reaches P_burst: at the step's end, or before a
    # pressure maximum inside the step that exceeds it.
    s, s_new, K, work, P_burst = st.s, st.s_new, st.K, st.work, st.P_burst
    th_hi = -1.0
    if s_new[0] >= P_burst:
        th_hi = 1.0
    elif K[0, 0] > 0.0 and K[6, 0] < 0.0:
        tp = locate(st, EV_PEAK, K[0, 0], K[6, 0])
        dense_output(st, tp, work)
        if work[0] >= P_burst:
            th_hi = tp
    if th_hi > 0.0:
        dense_output(st, th_hi, work)
        _earlier(st, EV_BURST, locate(st, EV_BURST, s[0] - P_burst, work[0] - P_burst, th_hi))


@njit(**JIT_OPTIONS)
def _crossing(st, kind, f_lo, f_hi):
    # an event whose function goes from f_lo (not at its zero) to f_hi of the other sign
    if f_lo != 0.0 and (f_lo > 0.0) != (f_hi > 0.0):
        _earlier(st, kind, locate(st, kind, f_lo, f_hi))


@njit(**JIT_OPTIONS)
def _vent_events(st):
    # the double orifice's switch height; the relief valve's two pressures, each
    # crossed out of the valve's present phase
    s, s_new = st.s, st.s_new
    if st.vent == VENT_DOUBLE_ORIFICE:
        ys = st.vent_b
        if st.below_switch == (s_new[1] > ys):
            _crossing(st, EV_SWITCH, s[1] - ys, s_new[1] - ys)
    elif st.vent == VENT_RELIEF_VALVE:
        Po, Pf = st.vent_a, st.vent_b
        if (st.valve == 0 and s_new[0] > Po) or (st.valve == 1 and s_new[0] < Po):
            _crossing(st, EV_VALVE_OPEN, s[0] - Po, s_new[0] - Po)
        elif (st.valve == 1 and s_new[0] > Pf) or (st.valve == 2 and s_new[0] < Pf):
            _crossing(st, EV_VALVE_FULL, s[0] - Pf, s_new[0] - Pf)


@njit(**JIT_OPTIONS)
def find_event(st):
    """The first event inside the accepted step: ``st.kind`` and ``st.theta``.

    ``EV_NONE`` and ``theta = 1`` when the step holds none.
    """
    s, s_new = st.s, st.s_new
    st.kind, st.theta = EV_NONE, 1.0
    st.have_dense = False
    if not st.airborne:
        if s_new[1] <= st.y_end:
            th = locate(st, EV_GROUND, s[1] - st.y_end, s_new[1] - st.y_end)
            if th <= st.theta:
                st.kind, st.theta = EV_GROUND, th
        if s_new[1] > 1.0 and s[1] <= 1.0:
            _earlier(st, EV_LIFTOFF, locate(st, EV_LIFTOFF, s[1] - 1.0, s_new[1] - 1.0))
    else:
        if s_new[1] < 1.0:
            _earlier(st, EV_TOUCHDOWN, locate(st, EV_TOUCHDOWN, s[1] - 1.0, s_new[1] - 1.0))
        # the bag reaches ambient at the step's end (no location: P goes as the
        # square of the time left near ambient, and off the bag it moves nothing)
        d_new = s_new[0] - 1.0
        near = abs(d_new) <= P_EQUALISED or (s[0] - 1.0) * d_new < 0.0
        if st.kind == EV_NONE and d_new != 0.0 and near:
            st.kind = EV_EQUALISED
    if st.sealed:
        _burst_event(st)
    if st.vent != 0:
        _vent_events(st)


@njit(**JIT_OPTIONS)
def end_of_step(st):
    """Cut the step at its event: ``st.s_new``, ``st.t_new`` and ``st.dP_end`` there.

    The event's own coordinate is set exactly (``y = 1``, ``y = y_end``,
    ``P = P_burst``, ``P = 1``, the switch height or the valve's pressure); ``dP_end`` is
    ``dP/dT`` at the end, in the old phase, for the peak search.
    """
    kind, s_new = st.kind, st.s_new
    if kind == EV_EQUALISED:  # at the step's end: its own state, P set to ambient
        s_new[0] = 1.0
        st.dP_end = rhs(st, s_new)[0]
        st.n_fev += 1
    elif kind != EV_NONE:
        dense_output(st, st.theta, s_new)
        if kind in (EV_LIFTOFF, EV_TOUCHDOWN):
            s_new[1] = 1.0
        elif kind == EV_GROUND:
            s_new[1] = st.y_end
        elif kind == EV_BURST:
            s_new[0] = st.P_burst
        elif kind == EV_SWITCH:
            s_new[1] = st.vent_b
        elif kind == EV_VALVE_OPEN:
            s_new[0] = st.vent_a
        elif kind == EV_VALVE_FULL:
            s_new[0] = st.vent_b
        st.dP_end = rhs(st, s_new)[0]
        st.n_fev += 1
    else:
        st.dP_end = st.K[6, 0]
    st.t_new = st.t + st.theta * st.h


@njit(**JIT_OPTIONS)
def switch_phase(st):
    """After an event: the patch opens the orifice, the load leaves or regains the bag,
    passes the double orifice's switch, or the relief valve changes phase."""
    if st.kind == EV_SWITCH:
        st.below_switch = not st.below_switch
    elif st.kind == EV_VALVE_OPEN:
        st.valve = 1 if st.valve == 0 else 0
    elif st.kind == EV_VALVE_FULL:
        st.valve = 2 if st.valve == 1 else 1
    elif st.kind == EV_BURST:
        st.sealed = False
        st.Qe = st.Q
    elif st.kind == EV_LIFTOFF:
        st.airborne = True
    elif st.kind == EV_TOUCHDOWN:
        st.airborne = False
