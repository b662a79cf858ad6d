"""airbag_tables: Browning's vented air bag shock absorber, solved and tabulated.

The public API:

* :func:`solve` and :func:`solve_many` integrate the model (SPEC sections 4 to 8).
* :class:`Solution`, :class:`Solutions`, :class:`Status` are their results.
* :func:`custom_fabric` builds a user's extensible-fabric law.
* :func:`open_tables` opens the chart database; :class:`Tables` looks up and inverts.
"""

from __future__ import annotations

from ._version import __version__
from .model import LINEAR_FABRIC, FabricLaw, custom_fabric
from .solver import Solution, Solutions, Status, solve, solve_many
from .tables import Candidate, Inversion, Lookup, Source, TableError, Tables, open_tables

__all__ = [
    "LINEAR_FABRIC",
    "Candidate",
    "FabricLaw",
    "Inversion",
    "Lookup",
    "Solution",
    "Solutions",
    "Source",
    "Status",
    "TableError",
    "Tables",
    "__version__",
    "custom_fabric",
    "open_tables",
    "solve",
    "solve_many",
]
