"""airbag_tables: Browning's vented air bag shock absorber, solved and tabulated.

The public API:

* :func:`solve` and :func:`solve_many` integrate the model (SPEC sections 4 to 8).
* :class:`Solution`, :class:`Solutions`, :class:`Status` are their results.
* :func:`custom_fabric` builds a user's extensible-fabric law.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from .model import LINEAR_FABRIC, FabricLaw, custom_fabric
from .solver import Solution, Solutions, Status, solve, solve_many

try:
    __version__ = version("airbag_tables")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "LINEAR_FABRIC",
    "FabricLaw",
    "Solution",
    "Solutions",
    "Status",
    "__version__",
    "custom_fabric",
    "solve",
    "solve_many",
]
