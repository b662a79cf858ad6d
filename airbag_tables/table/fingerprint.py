"""The fingerprint of the code's numbers: a table is valid exactly while its numbers are.

A table file records the fingerprint of the code that built it. The fingerprint is not
a digest of source files (a comment or a moved function would change that) but of what
the code *computes*: a small probe table is built in memory by the build's own pipeline
(every grid cell solved, the burst thresholds and bounce lines found, the landed side
tabulated, every cell checked and graded by the lookup), then looked up at fixed
off-node points, with and without the refinement; every number is rounded to
:data:`SIGNIFICANT_DIGITS` and hashed together with the schema version, the solver's
settings and the lookup tolerance. A changed equation, tolerance, event rule or
interpolation moves the probe numbers and so the fingerprint; comments, docstrings and
moved code do not.

The probe grid spans the regimes of the model (choked and subsonic outflow, one-stroke
landings, rebounds, a patch that bursts and one that never does, inextensible and
extensible fabric), so that a change to any branch of the equations shows.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

#: Significant digits kept of every probe number before hashing: well below the
#: solver's tolerance (rtol 1e-7), so any change of the numbers shows, and above the
#: last-bit differences of libm or SIMD functions between machines.
SIGNIFICANT_DIGITS: int = 10

#: The probe grid: small, but crossing every regime of the model on each axis. Its
#: lookup side takes the default grid's ``S_line`` rule (no refinement on these S
#: nodes) and fabric nodes of its own (one more than its k axis, as the default grid
#: has one more); the spec is hashed, so an edit here changes every table's fingerprint.
PROBE_SPEC: dict[str, dict[str, Any]] = {
    "Q": {"values": [0.05, 0.4, 0.7, 1.2, 2.0, 3.0], "scale": "log"},
    "R": {"start": 0.08, "stop": 0.35, "num": 4, "scale": "log"},
    "S": {"start": 3.0, "stop": 25.0, "num": 4, "scale": "log"},
    "k": {"values": [0.0, 0.3], "scale": "linear"},
    "burst_psi": {"values": [0.0, 4.0, 9.0], "scale": "linear"},
    "xi": {"num": 9, "power": 2.0},
    "eta": {"num": 3},
    "k_line": {"values": [0.0, 0.1, 0.3]},
}

#: Off-node probe lookups per kind (refined, table only).
PROBE_POINTS: int = 200


def probe_points(
    grid: Any, n: int = PROBE_POINTS, low: Mapping[str, float] | None = None
) -> dict[str, np.ndarray]:
    """Fixed off-node points inside a grid, from an additive recurrence (no RNG).

    Parameters
    ----------
    grid : Grid
        The grid whose ranges the points fill.
    n : int, optional
        Number of points.
    low : mapping of str to float, optional
        A lowest value for some axes, in place of the grid's.

    Returns
    -------
    dict of str to ndarray
        ``Q``, ``R``, ``S``, ``k``, ``burst_psi`` of the points [-], [psi].
    """
    # the generalised golden ratio of dimension 5 (R_d sequence): evenly spread points
    phi = 1.0
    for _ in range(64):
        phi = (1.0 + phi) ** (1.0 / 6.0)
    steps = np.array([phi ** -(d + 1) for d in range(5)]) % 1.0
    u = (0.5 + np.arange(1, n + 1)[:, None] * steps[None, :]) % 1.0
    points = {}
    for d, axis in enumerate(grid.axes):
        lo, hi = (low or {}).get(axis.name, axis.values[0]), axis.values[-1]
        if axis.scale == "log":
            points[axis.name] = np.exp(math.log(lo) + u[:, d] * (math.log(hi) - math.log(lo)))
        else:
            points[axis.name] = lo + u[:, d] * (hi - lo)
    return points


def probe_values() -> dict[str, np.ndarray]:
    """Every number the probe computes: the probe table's variables and its lookups.

    Returns
    -------
    dict of str to ndarray
        One array per stored variable of the probe table (``lookup_grade`` included),
        and ``lookup_*`` / ``table_only_*`` / ``interpolated_*`` / ``Q_bounce_lookup`` of the
        probe lookups (``interpolated_*``: the same table with no cell checked).
    """
    import xarray as xr
    from joblib import parallel_config

    from .compute import table_dataset
    from .grid import Grid
    from .lookup import Tables
    from .schema import GRADE_UNCHECKED

    grid = Grid.from_spec(PROBE_SPEC)
    with parallel_config(backend="sequential"):
        ds = table_dataset(grid, progress=False)
    values = {name: np.asarray(ds[name].values) for name in sorted(ds.data_vars)}
    tables = Tables.from_dataset(ds, Path("probe"))
    # orifices from the grid's second node up: most smaller ones rebound
    pts = probe_points(grid, low={"Q": grid.axis("Q").values[1]})
    # the second half on the basic theory's plane (k = 0, no patch), where the stencil
    # collapses on those axes and the other three are cubic
    half = PROBE_POINTS // 2
    pts["k"][half:] = 0.0
    pts["burst_psi"][half:] = 0.0
    args = [pts[a] for a in ("Q", "R", "S", "k", "burst_psi")]
    # the probe's cells are coarse, so the check grades every one it covers rough: a
    # third kind looks up the same table with no cell checked, the interpolation alone
    # (cubic and 2-point stencils), without the check points' surplus
    unchecked = ds.assign(
        lookup_grade=xr.full_like(ds["lookup_grade"], GRADE_UNCHECKED),
        interpolation_grade=xr.full_like(ds["interpolation_grade"], GRADE_UNCHECKED),
        lookup_surplus=xr.full_like(ds["lookup_surplus"], np.nan),
    )
    kinds = (
        ("lookup", tables, True),
        ("table_only", tables, False),
        ("interpolated", Tables.from_dataset(unchecked, Path("probe")), False),
    )
    for kind, tab, refine in kinds:
        res = tab.lookup(*args, refine=refine)
        for name in ("N", "sigma", "T1", "residual_energy", "source"):
            values[f"{kind}_{name}"] = np.asarray(getattr(res, name))
    values["Q_bounce_lookup"] = tables.bounce_line(*args[1:])
    return values


def digest(values: Mapping[str, np.ndarray], settings: Mapping[str, Any]) -> str:
    """Hash of numbers rounded to :data:`SIGNIFICANT_DIGITS`, and of settings.

    Parameters
    ----------
    values : mapping of str to ndarray
        Named arrays of numbers (NaN allowed).
    settings : mapping
        JSON-serialisable settings hashed as they are.

    Returns
    -------
    str
        The first 16 hex digits of the SHA-256.
    """
    h = hashlib.sha256(json.dumps(settings, sort_keys=True).encode())
    for name in sorted(values):
        a = np.asarray(values[name])
        h.update(f"{name}{a.shape}".encode())
        if a.dtype.kind in "fc":
            text = ",".join(f"{x:.{SIGNIFICANT_DIGITS}g}" for x in a.astype(np.float64).ravel())
        else:
            text = ",".join(str(int(x)) for x in a.ravel())
        h.update(text.encode())
    return h.hexdigest()[:16]


def settings() -> dict[str, Any]:
    """The settings every table shares: schema version, solver options, lookup tolerance."""
    from ..core.limits import LOOKUP_TOLERANCE
    from .compute import solver_options
    from .schema import SCHEMA_VERSION

    return {
        "schema": SCHEMA_VERSION,
        "solver": solver_options(),
        "lookup_tolerance": LOOKUP_TOLERANCE,
        "probe": PROBE_SPEC,
        "digits": SIGNIFICANT_DIGITS,
    }


@functools.cache
def fingerprint() -> str:
    """Fingerprint of the installed code's numbers (computed once per process, ~1 s).

    Returns
    -------
    str
        16 hex digits; a table is current when its ``fingerprint`` attribute equals it.

    Examples
    --------
    >>> len(fingerprint())
    16
    """
    return digest(probe_values(), settings())


def is_current(tables: Any) -> bool:
    """True when the installed code computes the table's numbers (the same fingerprint).

    Parameters
    ----------
    tables : Tables
        An opened table.

    Returns
    -------
    bool
    """
    return tables.fingerprint == fingerprint()
