"""The solver layer: Browning's equations (1) and (2) integrated, one landing or many.

:func:`solve` and :func:`solve_many` integrate the model (Browning (1963), eqs. (1)
and (2), with the bursting patch and extensible fabric); :class:`Solution`,
:class:`Solutions` and :class:`Status` are their results; :func:`bounce_line` and
:func:`burst_threshold` are the compiled searches the table build runs.

Modules, lowest first: :mod:`.status` (the outcome codes), :mod:`.state` (the record
the compiled functions share), :mod:`.rk` (the Dormand-Prince step, error norm, step
control and dense output), :mod:`.events` (ground, patch burst, the ``y = 1``
crossings, the pressure peak; located on the dense output), :mod:`.integrate` (the
loop, the peak search and bounce count, the batch kernels), :mod:`.searches` (burst
threshold, bounce line), :mod:`.api` (input checks, results, custom fabric laws) and
:mod:`.trusted` (the unchecked solves of the package's inner loops).
"""

from __future__ import annotations

from .api import Solution, Solutions, solve, solve_many
from .integrate import ATOL, MAX_STEPS, RTOL, T_MAX
from .searches import bounce_line, burst_threshold
from .status import Status

__all__ = [
    "ATOL",
    "MAX_STEPS",
    "RTOL",
    "T_MAX",
    "Solution",
    "Solutions",
    "Status",
    "bounce_line",
    "burst_threshold",
    "solve",
    "solve_many",
]
