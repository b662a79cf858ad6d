"""The solver's unchecked paths, for the package's own inner loops.

The inversions (:mod:`airbag_tables.table.inversion`) solve the study's bag, with the
default options, thousands of times at arguments they have already checked. These
functions skip the checks and the broadcasting of :func:`.api.solve` and
:func:`.api.solve_many`, whose fixed cost is much of a solve of a few dozen steps;
they run the same compiled kernels (:func:`.api._kernels`), so their numbers are
:func:`~.api.solve`'s and :func:`~.api.solve_many`'s exactly (tested bit for bit).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..core.model import LINEAR_FABRIC, burst_pressure_ratio
from .api import Solution, Solutions, _kernels, _solution, _solutions
from .integrate import ATOL, MAX_STEPS, RTOL, T_MAX
from .options import PLAIN, PLAIN_ROW
from .status import STATUSES

#: One-row history buffer of the trusted path (no history is recorded).
_NO_HISTORY = np.empty((1, 4))


def bag_solver(S: float, k: float, burst_psi: float) -> Callable[[float, float], Solution]:
    """:func:`~.api.solve` of the study's bag (default options) at one bag loading,
    fabric and patch, for arguments already checked: a function of (Q, R).

    What depends on the bag alone (the kernel, the patch's burst pressure ratio, the
    options) is found once, so that a call costs the integration and the result record.

    Parameters
    ----------
    S, k : float
        Loading parameter and linear fabric stretch, inside their domains [-].
    burst_psi : float
        Patch burst pressure, gauge, >= 0 [psi].

    Returns
    -------
    callable
        ``solve(Q, R) -> Solution`` for Q and R inside their domains [-].
    """
    kernel = _kernels(LINEAR_FABRIC, PLAIN.discharge_law, PLAIN.vent_law)[0]
    P_burst = float(burst_pressure_ratio(burst_psi))
    rtol, atol, t_max, max_steps, row = RTOL, ATOL, T_MAX, MAX_STEPS, PLAIN_ROW
    no_history = _NO_HISTORY

    def solve(Q: float, R: float) -> Solution:
        code, values = kernel(
            Q, R, S, k, P_burst, rtol, atol, t_max, max_steps, False, no_history, row
        )
        return _solution((Q, R, S, k, burst_psi), values, STATUSES[code], None)

    return solve


def solve_many_trusted(
    Q: np.ndarray, R: np.ndarray, S: float, k: float, burst_psi: float
) -> Solutions:
    """:func:`~.api.solve_many` of the study's bag (default options) for arguments
    already checked: 1-D float64 arrays ``Q`` and ``R`` and one (S, k, burst) for the
    batch.

    Parameters
    ----------
    Q, R : ndarray
        Orifice and height parameters, 1-D, same length, inside their domains [-].
    S, k : float
        Loading parameter and linear fabric stretch [-].
    burst_psi : float
        Patch burst pressure, gauge, >= 0 [psi].

    Returns
    -------
    Solutions
    """
    n = Q.shape[0]
    out_f = np.empty((7, n))
    out_i = np.empty((4, n), dtype=np.int64)
    S_, k_, b_ = (np.full(n, float(v)) for v in (S, k, burst_psi))
    P_burst = burst_pressure_ratio(b_)
    # a writeable row, as solve_many's: numba compiles a read-only array apart
    options = (RTOL, ATOL, T_MAX, MAX_STEPS, out_f, out_i, PLAIN_ROW[None, :].copy())
    _kernels(LINEAR_FABRIC, PLAIN.discharge_law, PLAIN.vent_law)[1](Q, R, S_, k_, P_burst, *options)
    return _solutions({"Q": Q, "R": R, "S": S_, "k": k_, "burst_psi": b_}, out_f, out_i, (n,))
