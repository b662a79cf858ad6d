"""The state record the compiled integrator's small functions share.

One landing is integrated by a short loop (:func:`.integrate.integrate`) that calls
small ``njit`` functions: the Runge-Kutta step and its error control (:mod:`.rk`), the
events (:mod:`.events`), the peak search and the bounce count. Instead of long argument
lists they all read and write one numba record of dtype :data:`STATE`, a C struct with
named fields; numba compiles each field access to a load or a store at a fixed offset.

The record holds

* the problem, set once: ``Q, R, S, k, P_burst`` and the options ``rtol, atol,
  t_max, max_steps, record`` (keep a history), ``stop_at_rest`` (stop at the first
  rebound);
* the variants (:mod:`.options`), set once: ``y_ground`` (the residual stroke),
  ``y_end`` (the height where the integration stops, ``max(y_ground, Y_FLOOR)``),
  ``atol_y`` (the absolute tolerance of the height),
  ``P0``, ``cd``, ``drag``, ``extended`` (a discharge law or drag: the right-hand
  side is :func:`~airbag_tables.core.model.derivatives_with`), ``variants``
  (``extended`` or a vent law), ``vent``, ``vent_a``, ``vent_b``;
* the phase of the model: ``Qe`` (the orifice parameter in force, 0 while the patch
  holds), ``sealed``, ``airborne`` (the load above the top of the bag, ``y > 1``),
  ``below_switch`` (below a double orifice's switch height), ``valve`` (a relief
  valve shut, opening or full open: 0, 1, 2);
* the step: time ``t``, step size ``h``, the growth ``factor`` chosen for the next
  step, ``rejected_before``; the state ``s = (P, y, dy/dT)`` at the step's start and
  ``s_new`` at its end, a scratch vector ``work``, the stages ``K`` (7 x 3), the
  coefficients of the continuous extension ``Qd`` (3 x 4) and ``have_dense`` (``Qd``
  is up to date for this step);
* the first event inside the step: ``kind`` (one of :mod:`.events`' ``EV_*``),
  ``theta`` (its place as a fraction of the step), ``dP_end`` (``dP/dT`` at the step's
  end or the event) and ``t_new``;
* the results so far: ``N``, ``T_peak``, ``P_peak``, ``N_flow``, ``bounces``,
  ``n_steps``, ``n_fev``, ``n_hist`` (history rows written), and at the ground
  ``sigma``, ``T1``, ``P1``, ``residual_energy``, ``lifted`` (NaN, NaN, NaN, NaN,
  False until then).

The caller owns the record: it passes a one-element array from :func:`new_state` and
reads the results from element 0 afterwards (numba's records are views into their
array, so the array must outlive every use of the record).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..core.jit import JIT_OPTIONS

_F8, _I8, _B1 = np.float64, np.int64, np.bool_

#: The record's fields; see the module docstring.
STATE = np.dtype(
    [
        # the problem
        ("Q", _F8),
        ("R", _F8),
        ("S", _F8),
        ("k", _F8),
        ("P_burst", _F8),
        ("rtol", _F8),
        ("atol", _F8),
        ("t_max", _F8),
        ("max_steps", _I8),
        ("record", _B1),
        ("stop_at_rest", _B1),
        # the phase of the model
        ("Qe", _F8),
        ("sealed", _B1),
        ("airborne", _B1),
        # the step
        ("t", _F8),
        ("h", _F8),
        ("factor", _F8),
        ("rejected_before", _B1),
        ("have_dense", _B1),
        ("s", _F8, (3,)),
        ("s_new", _F8, (3,)),
        ("work", _F8, (3,)),
        ("K", _F8, (7, 3)),
        ("Qd", _F8, (3, 4)),
        # the first event inside the step
        ("kind", _I8),
        ("theta", _F8),
        ("dP_end", _F8),
        ("t_new", _F8),
        # the results
        ("N", _F8),
        ("T_peak", _F8),
        ("P_peak", _F8),
        ("N_flow", _F8),
        ("bounces", _I8),
        ("n_steps", _I8),
        ("n_fev", _I8),
        ("n_hist", _I8),
        ("sigma", _F8),
        ("T1", _F8),
        ("P1", _F8),
        ("residual_energy", _F8),
        ("lifted", _B1),
        # the variants (:mod:`.options`)
        ("y_ground", _F8),
        ("y_end", _F8),
        ("atol_y", _F8),
        ("P0", _F8),
        ("cd", _F8),
        ("drag", _B1),
        ("extended", _B1),
        ("variants", _B1),
        ("vent", _I8),
        ("vent_a", _F8),
        ("vent_b", _F8),
        ("below_switch", _B1),
        ("valve", _I8),
    ],
    align=True,
)


@njit(**JIT_OPTIONS)
def new_state():
    """A one-element array of :data:`STATE` for :func:`.integrate.integrate`."""
    return np.zeros(1, dtype=STATE)


#: The fields of the record that are results of the landing, in the order in which
#: :func:`.integrate.integrate_point` returns them.
RESULT_FIELDS = (
    "N",
    "sigma",
    "T1",
    "P1",
    "residual_energy",
    "bounces",
    "lifted",
    "T_peak",
    "P_peak",
    "N_flow",
    "n_steps",
    "n_fev",
    "n_hist",
)
