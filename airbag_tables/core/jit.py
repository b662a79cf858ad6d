"""How the model's and the solver's functions are compiled (numba ``njit`` options)."""

from __future__ import annotations

from typing import Any

#: Options of every compiled function of the model and the solver: cached on disk, and
#: numpy's error model, under which a division by zero gives inf or NaN (which the
#: integrator rejects like any non-finite step) instead of a check, and a Python
#: exception, at every division. Valid divisions round exactly as before: the default
#: table rebuilt with it is the same byte for byte, and the integration of a grid cell
#: is about 7 % faster. The solver's copies for a user's law
#: (``airbag_tables.solver.api._rejit``) are compiled the same way.
JIT_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy"}
