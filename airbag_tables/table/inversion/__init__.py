"""Inversions of the chart database: the bags that meet design targets.

The table gives seeds and brackets, direct solves give the answer. Everything here
works on the landed side of the bounce line (loads that reach the ground in one
stroke: a smaller orifice makes the load come to rest and rebound first, with
compression times far beyond the useful 3), inside the table's (Q, R) range, on one
(S, k, burst) plane.

On that side the peak retardation N falls as the orifice grows (no row of a dense
direct (Q, R) scan where it rises), so the contour ``N = N_t`` is one orifice
``Q_N(R)`` at each bag height where it exists. Every inversion follows that contour:

* :func:`invert` finds where sigma along it crosses the target;
* :func:`height_for` where its orifice is a given one;
* :func:`orifice_for` its orifice at a given height;
* :func:`shortest_bag` the smallest height at which an orifice meets the limits.

The table traces the contour first: ``Tables.lookup(..., refine=False)`` on each of
the table's R nodes, along the landed-side coordinate ``xi`` from
``Tables.bounce_line`` (cached per plane), and one more lookup at each row's
crossing (the table-only values of the interpolation alone, without the check
points' surplus and the lookup's argument checks). Where the
target is crossed between two rows, Newton's method with Broyden's updates on direct
solves in (log Q, log R) converges from there (six or seven solves), MINPACK's hybrid
method (``scipy.optimize.root``) where Newton's does not; where neither does, Brent's
method along the direct contour takes over. The roots of one variable (the secant and
Brent's methods, :mod:`.scalar`) take scipy.optimize's steps without importing it;
the rest of scipy.optimize is imported only where first needed: a usual target or
design needs none of it, and the import costs a cold command 0.15-0.3 s.

Near the bounce line sigma has sharp minima along the contour (close to where the
load's slowest point leaves the ground), narrower than the table's rows, so two
solutions can hide between two rows that the table puts on one side of the target.
Every interval where the table's curve, carried in from its neighbours, could reach
the target is checked: first by linearised direct solves at its ends (one batch),
then, where those leave it open, by the direct contour itself and a bounded
minimisation along it (``scipy.optimize.minimize_scalar``). Where the table's contour
leaves the landed side the direct contour's end is located and checked too. So a
target can have several solutions: all are returned, sorted by bag height and
labelled by :class:`Branch`.

A strong patch sets a floor on N: the retardation at the burst, whatever the orifice.
Where N is that floor, every bag along the sigma contour there meets the target; the
inversion returns where the contour meets the floor's edge and the ends of its
stretches over the table's rows (``Branch.PATCH_LIMITED``).

References
----------
A. C. Browning, "A theoretical investigation of the vented air bag shock absorber",
RAE, February 1963: the data charts of Q and R for each S, and the design method
(the data charts and the design method).
"""

from __future__ import annotations

from .design_tables import DESIGN_S, DesignTables, design_tables
from .given import height_for, orifice_for, shortest_bag
from .invert import invert
from .results import N_TOL, SIGMA_TOL, Branch, Candidate, Inversion, Unreachable, UnreachableTarget

__all__ = [
    "DESIGN_S",
    "N_TOL",
    "SIGMA_TOL",
    "Branch",
    "Candidate",
    "DesignTables",
    "Inversion",
    "Unreachable",
    "UnreachableTarget",
    "design_tables",
    "height_for",
    "invert",
    "orifice_for",
    "shortest_bag",
]
