"""The variants' options as the compiled solver receives them: one row of floats a landing.

:func:`airbag_tables.solve` and :func:`~airbag_tables.solve_many` take the keyword
options ``discharge``, ``residual_stroke``, ``prepressure_psi``, ``vent`` and
``parachute_drag`` (their laws in :mod:`airbag_tables.core.variants`); they are checked
together by :func:`check_variants` and packed into a row of :data:`N_OPTIONS` floats that
:func:`apply_options` copies into the state record. The default row is the study's
model exactly: the right-hand side and events then run the very operations they ran
before the options existed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from ..core.constants import GROUND_HEIGHT_RATIO
from ..core.jit import JIT_OPTIONS
from ..core.variants import (
    VENT_DOUBLE_ORIFICE,
    VENT_NONE,
    VENT_RELIEF_VALVE,
    DischargeLaw,
    VentLaw,
    check_discharge_value,
)

#: Positions in the options row.
OPT_Y_GROUND, OPT_P0, OPT_CD, OPT_DRAG, OPT_VENT, OPT_VENT_A, OPT_VENT_B = range(7)
N_OPTIONS = 7
#: ``cd`` in the row: the study's law on its own code path (the default); 0 is the law
#: ``discharge_law`` (the study's, or a user's bound in its place); > 0 a constant.
CD_STUDY = -1.0
#: With ``residual_stroke = 0`` the integration stops at this height and the last
#: ``Y_FLOOR h0`` of the stroke is crossed at the impact speed (eq. (1) is singular at
#: y = 0; see :func:`airbag_tables.solve`) [-].
Y_FLOOR: float = 1e-9
#: Below this residual stroke the stroke counts as full: the height's absolute tolerance
#: is scaled by ``y_end`` and both tolerances are tightened.
FULL_STROKE: float = 0.01
#: On a full stroke both tolerances are multiplied by this: approaching y = 0 the
#: pressure relaxes ever faster towards the value where the outflow matches the
#: shrinking volume, and the local errors of that stiff approach add up to about
#: 5000 times the tolerance in the impact pressure (measured against
#: tests/reference.py); at 1/100 of the tolerance the full stroke is as accurate as
#: the study's, for about twice the steps.
FULL_STROKE_TIGHTENING: float = 0.01


@njit(**JIT_OPTIONS)
def default_options():
    """The options row of the study's model."""
    row = np.zeros(N_OPTIONS)
    row[OPT_Y_GROUND] = GROUND_HEIGHT_RATIO
    row[OPT_P0] = 1.0
    row[OPT_CD] = CD_STUDY
    row[OPT_VENT] = VENT_NONE
    return row


@njit(**JIT_OPTIONS)
def apply_options(st, opts):
    """Copy the options row into the record and set the variants' starting phase."""
    st.y_ground = opts[OPT_Y_GROUND]
    st.y_end = max(st.y_ground, Y_FLOOR)
    # near a full stroke's floor the height is controlled relative to itself
    st.atol_y = st.atol
    if st.y_ground < FULL_STROKE:  # see FULL_STROKE_TIGHTENING
        st.rtol *= FULL_STROKE_TIGHTENING
        st.atol *= FULL_STROKE_TIGHTENING
        st.atol_y = st.atol * st.y_end
    st.P0 = opts[OPT_P0]
    st.cd = opts[OPT_CD]
    st.drag = opts[OPT_DRAG] != 0.0
    st.extended = st.drag or st.cd != CD_STUDY
    st.vent = int(opts[OPT_VENT])
    st.vent_a = opts[OPT_VENT_A]
    st.vent_b = opts[OPT_VENT_B]
    st.variants = st.extended or st.vent != VENT_NONE
    st.below_switch = False  # y = 1 at contact, above any switch height
    st.valve = 0
    if st.vent == VENT_RELIEF_VALVE:
        st.valve = valve_phase(st.P0, st.vent_a, st.vent_b)


@njit(**JIT_OPTIONS)
def valve_phase(P, P_open, P_full):
    """0 shut (``P <= P_open``), 1 opening, 2 full open (``P >= P_full``)."""
    if P <= P_open:
        return 0
    return 1 if P < P_full else 2


def options_rows(
    n: int,
    residual_stroke: np.ndarray,
    P0: np.ndarray,
    cd: float,
    drag: bool,
    vent: tuple[int, float, float],
) -> np.ndarray:
    """The ``(n, N_OPTIONS)`` rows of a batch (``residual_stroke``, ``P0`` per point)."""
    rows = np.empty((n, N_OPTIONS))
    rows[:, OPT_Y_GROUND] = residual_stroke
    rows[:, OPT_P0] = P0
    rows[:, OPT_CD] = cd
    rows[:, OPT_DRAG] = 1.0 if drag else 0.0
    rows[:, OPT_VENT], rows[:, OPT_VENT_A], rows[:, OPT_VENT_B] = vent
    return rows


@dataclass(frozen=True)
class Variants:
    """The variants' options of a call, checked: what the kernels and the rows need."""

    cd: float
    drag: bool
    vent: tuple[int, float, float]
    discharge_law: DischargeLaw | None
    vent_law: VentLaw | None


def check_variants(
    discharge: Any,
    residual_stroke: np.ndarray,
    prepressure_psi: np.ndarray,
    vent: Any,
    parachute_drag: Any,
    burst_psi: np.ndarray,
) -> Variants:
    """Check the variants' options against each other, before any work.

    The variants are the study's proposals (Sections 8.2, 8.3 and 9).
    """
    law = None
    if discharge is None:
        cd = CD_STUDY
    elif isinstance(discharge, DischargeLaw):
        cd, law = 0.0, discharge
    elif isinstance(discharge, (int, float, np.floating, np.integer)) and not isinstance(
        discharge, bool
    ):
        cd = check_discharge_value(discharge)
    else:
        msg = (
            f"invalid `discharge` {discharge!r}; pass None (the study's 0.9 - 0.3/P), a "
            "constant in (0, 1.2] or a law from airbag_tables.custom_discharge"
        )
        raise ValueError(msg)
    y_g = residual_stroke
    if not (np.all(np.isfinite(y_g)) and np.all(y_g >= 0.0) and np.all(y_g < 1.0)):
        bad = y_g[~((y_g >= 0.0) & (y_g < 1.0))].ravel()
        msg = f"`residual_stroke` must be in [0, 1), got {float(bad[0])!r}"
        raise ValueError(msg)
    p0 = prepressure_psi
    if not (np.all(np.isfinite(p0)) and np.all(p0 >= 0.0)):
        bad = p0[~(p0 >= 0.0)].ravel()
        msg = f"`prepressure_psi` must be >= 0 psi (gauge), got {float(bad[0])!r}"
        raise ValueError(msg)
    weak = (burst_psi > 0.0) & (burst_psi <= p0)
    if np.any(weak):
        b, p = np.broadcast_arrays(burst_psi, p0)
        msg = (
            f"`burst_psi` must exceed `prepressure_psi` = {float(p[weak].ravel()[0])!r} psi (the "
            f"patch holds the pre-pressure until contact), got {float(b[weak].ravel()[0])!r}"
        )
        raise ValueError(msg)
    if vent is None:
        vent_row = (VENT_NONE, 0.0, 0.0)
    elif isinstance(vent, VentLaw):
        vent_row = (vent.kind, vent.a, vent.b)
        top = float(np.max(y_g))
        if vent.kind == VENT_DOUBLE_ORIFICE and not top < vent.b < 1.0:
            msg = f"`at_height` must be in (residual_stroke = {top!r}, 1), got {vent.b!r}"
            raise ValueError(msg)
    else:
        msg = (
            f"invalid `vent` {vent!r}; pass None (one fixed orifice) or a law from "
            "double_orifice, relief_valve or custom_vent"
        )
        raise ValueError(msg)
    if not isinstance(parachute_drag, (bool, np.bool_)):
        msg = f"`parachute_drag` must be True or False, got {parachute_drag!r}"
        raise ValueError(msg)
    return Variants(cd, bool(parachute_drag), vent_row, law, vent)


#: The study's bag: no variants, and its options row (read-only, shared by every call).
PLAIN = Variants(CD_STUDY, False, (VENT_NONE, 0.0, 0.0), None, None)
PLAIN_ROW = options_rows(
    1, np.asarray(GROUND_HEIGHT_RATIO), np.asarray(1.0), CD_STUDY, False, (VENT_NONE, 0.0, 0.0)
)[0]
PLAIN_ROW.flags.writeable = False
