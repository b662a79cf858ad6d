"""The table file's format.

One place for the layout of a table file: the schema version, the variables a lookup
and the inversions read with their dimensions, the global attributes they need, and the
reader that checks all of it (:func:`open_lookup_arrays`). The names, units and long
names of the quantities are the glossary's (:mod:`airbag_tables.core.glossary`).
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

#: Version of the table layout; bump when variables, dimensions or meanings change (7:
#: the lookup side on its own fabric nodes ``k_line``; 6: the burst coordinate ``eta``
#: over a smooth cap, :func:`.coords.burst_cap`; 5 over ``min(b*, b_max)``).
SCHEMA_VERSION: int = 7

#: Dimensions of the grid cubes.
GRID_DIMS: tuple[str, ...] = ("Q", "R", "S", "k", "burst_psi")
#: Dimensions of the bounce line (one line along Q per (R, S_line, k_line, eta)): the
#: lookup side's loading nodes ``S_line`` are the S axis refined at small S, its fabric
#: nodes ``k_line`` its own over the k axis's range (:mod:`.grid`).
LINE_DIMS: tuple[str, ...] = ("R", "S_line", "k_line", "eta")
#: Dimensions of the landed-side lookup table.
LANDED_DIMS: tuple[str, ...] = ("xi", *LINE_DIMS)
#: Dimensions of ``lookup_grade`` and ``interpolation_grade``: the cells between the
#: lookup table's nodes.
CELL_DIMS: tuple[str, ...] = tuple(f"{d}_cell" for d in LANDED_DIMS)
#: Dimensions of ``lookup_surplus``, the interpolation's error at the cell check's
#: points (:mod:`.surplus`): the cells along xi, R and S_line; along k and eta the
#: check points, the face at the first node (0) and each cell's midpoint (1 + cell);
#: the four looked-up quantities in their interpolation coordinates.
SURPLUS_DIMS: tuple[str, ...] = (*CELL_DIMS[:3], "k_check", "eta_check", "quantity")
#: The ``quantity`` labels of ``lookup_surplus``: the interpolation coordinates of the
#: looked-up N, sigma, T1 and E_res (:data:`.coords.LOOKUP_VARS`, :func:`.coords.to_smooth`).
SURPLUS_QUANTITIES: tuple[str, ...] = ("log(N + 1)", "sigma^2", "log(T1)", "E_res")

#: What a lookup and the inversions read: variable -> dimensions.
LOOKUP_LAYOUT: dict[str, tuple[str, ...]] = {
    "burst_threshold_psi": ("R", "S_line", "k_line"),
    "Q_bounce": LINE_DIMS,
    "N_landed": LANDED_DIMS,
    "sigma_landed": LANDED_DIMS,
    "T1_landed": LANDED_DIMS,
    "residual_energy_landed": LANDED_DIMS,
    "status_landed": LANDED_DIMS,
    "lookup_grade": CELL_DIMS,
    "interpolation_grade": CELL_DIMS,
    "lookup_surplus": SURPLUS_DIMS,
}
#: Global attributes a table must have.
REQUIRED_ATTRS: tuple[str, ...] = ("schema_version", "grid_spec", "solver")


FLOAT_VARS: tuple[str, ...] = ("N", "sigma", "T1", "P1", "residual_energy")


#: The lookup table on the landed side of the bounce line, over (xi, R, S_line, k, eta).
LANDED_VARS: tuple[str, ...] = (
    "N_landed",
    "sigma_landed",
    "T1_landed",
    "residual_energy_landed",
)


#: The landed side and its surplus, the bulk of what a lookup reads, left in the open
#: file by :func:`open_lookup_arrays` to be read one chunk at a time: one HDF5 chunk
#: per (k, eta) (every xi, R and S_line), per (k, eta) check point for the surplus (a
#: chunk of 0.5 MB: one of 5.7 MB, every eta, took 31 MB of buffers to read, measured).
LANDED_CHUNKED: tuple[str, ...] = (*LANDED_VARS, "status_landed")
CHUNKED_VARS: tuple[str, ...] = (*LANDED_CHUNKED, "lookup_surplus")


INT_VARS: tuple[str, ...] = ("status", "bounces", "lifted")


INT_DTYPES = {"status": np.int8, "bounces": np.int16, "lifted": np.int8}


def encoding(grid: Any) -> dict[str, dict[str, Any]]:
    """HDF5 storage of every variable: gzip 4 with shuffle, one (Q, R, S) cube a chunk."""
    q, r, s, _, _ = grid.shape
    chunks = (q, r, s, 1, 1)
    gz = {"compression": "gzip", "compression_opts": 4, "shuffle": True}
    enc = {name: {**gz, "chunksizes": chunks} for name in FLOAT_VARS + INT_VARS}
    s_line = len(grid.line_s)  # the lookup side's loading nodes
    enc["Q_bounce"] = {**gz, "chunksizes": (r, s_line, 1, 1)}
    enc["burst_threshold_psi"] = {**gz}
    for name in LANDED_CHUNKED:
        enc[name] = {**gz, "chunksizes": (len(grid.xi), r, s_line, 1, 1)}
    enc["lookup_grade"] = {**gz}
    enc["interpolation_grade"] = {**gz}
    sizes = dimension_sizes(grid)
    enc["lookup_surplus"] = {
        **gz,
        "chunksizes": tuple(1 if d in ("k_check", "eta_check") else sizes[d] for d in SURPLUS_DIMS),
    }
    return enc


def write_table(ds: Any, path: Path) -> None:
    """Write a table atomically: a temporary file in the same folder, then a rename."""
    from ..core.files import replaced_atomically
    from .grid import Grid

    grid = Grid.from_json(ds.attrs["grid_spec"])
    with replaced_atomically(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding(grid), invalid_netcdf=False)


class TableError(Exception):
    """A table file that is missing, damaged, foreign, incomplete or of another schema."""


#: The grades of a landed-side cell (:mod:`.check`): ``interpolation_grade``, the
#: interpolation's largest error at the cell's check points over the tolerance
#: (:data:`.limits.LOOKUP_TOLERANCE`), times ``GRADE_SCALE``, rounded up and at most
#: ``GRADE_MAX``, or one of the two codes below; ``lookup_grade``, the same of the table
#: as a lookup serves it (its surplus added) at the re-check points and k faces of a
#: cell whose ``interpolation_grade`` is rough (and at the faces it shares with such a
#: cell along k), and its ``interpolation_grade`` elsewhere.
GRADE_SCALE: int = 10
#: The largest grade of a measured error (``GRADE_MAX / GRADE_SCALE`` tolerances).
GRADE_MAX: int = 250
#: Grade of a cell with no corner where the load lands in one stroke (:mod:`.check`):
#: not checked (a lookup reads no value there).
GRADE_UNCHECKED: int = 254
#: Grade of a cell where the lookup fails at a check point (no value, or a value where
#: the load does not land in one stroke).
GRADE_FAILED: int = 255


def dimension_sizes(grid: Any) -> dict[str, int]:
    """Size of every dimension of a table of ``grid``.

    Parameters
    ----------
    grid : Grid
        The table's grid.

    Returns
    -------
    dict of str to int
    """
    sizes = dict(zip(GRID_DIMS, grid.shape, strict=True))
    sizes["xi"] = len(grid.xi)
    sizes["eta"] = len(grid.eta)
    sizes["S_line"] = len(grid.line_s)
    sizes["k_line"] = len(grid.line_k)
    for name in LANDED_DIMS:
        sizes[f"{name}_cell"] = max(sizes[name] - 1, 1)
    sizes["k_check"] = sizes["k_line_cell"] + 1
    sizes["eta_check"] = sizes["eta_cell"] + 1
    sizes["quantity"] = len(SURPLUS_QUANTITIES)
    return sizes


def lookup_shapes(grid: Any) -> dict[str, tuple[int, ...]]:
    """Shape of each variable of :data:`LOOKUP_LAYOUT` on ``grid``.

    Parameters
    ----------
    grid : Grid
        A table grid.

    Returns
    -------
    dict of str to tuple of int
    """
    sizes = dimension_sizes(grid)
    return {name: tuple(sizes[d] for d in dims) for name, dims in LOOKUP_LAYOUT.items()}


def _plain(value: Any) -> Any:
    import numpy as np

    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.size == 1:
        return value.item()
    if isinstance(value, np.generic):
        return value.item()
    return value


def read_attrs(path: str | Path) -> dict[str, Any] | None:
    """Global attributes of a table file, or None when it is not a readable HDF5 file."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return {k: _plain(v) for k, v in f.attrs.items()}
    except (OSError, ValueError):
        return None


def _damaged(path: Path, exc: Exception, rebuild: str) -> TableError:
    """The error for a variable of ``path`` that fails to read."""
    msg = f"table file {str(path)!r} is damaged ({type(exc).__name__}: {exc}); {rebuild}"
    return TableError(msg)


class _ChunkedVariable:
    """A variable of an open table file, read where it is sliced; a read failure is a
    :class:`TableError` naming the file."""

    def __init__(self, file: Any, name: str, path: Path, rebuild: str) -> None:
        self._file, self._name, self._path, self._rebuild = file, name, path, rebuild
        self.shape: tuple[int, ...] = file[name].shape

    def __getitem__(self, key: Any) -> np.ndarray:
        if not self._file.id.valid:
            msg = f"{self._name} of {str(self._path)!r} read after its file was closed"
            raise RuntimeError(msg)
        try:
            # the dataset opened anew for each read: through one dataset kept open, the
            # process kept about 0.7 MB more per chunk read (40 MB over the default
            # table's landed side, measured), none this way
            return self._file[self._name][key]
        except (OSError, ValueError) as exc:
            raise _damaged(self._path, exc, self._rebuild) from None


@contextlib.contextmanager
def open_lookup_arrays(path: str | Path) -> Iterator[tuple[dict[str, Any], dict[str, Any]]]:
    """Open and check what a lookup needs from a table file, and nothing else.

    Every variable of :data:`LOOKUP_LAYOUT` must be there with its dimensions and the
    sizes the table's own grid gives, and every attribute of :data:`REQUIRED_ATTRS`,
    with this package's :data:`SCHEMA_VERSION`.

    Parameters
    ----------
    path : str or Path
        A table file written by ``python -m build_tables``.

    Yields
    ------
    arrays : dict
        The variables of :data:`LOOKUP_LAYOUT`, as stored: arrays, except those of
        :data:`CHUNKED_VARS`, which are read from the open file where they are sliced
        (a read failure there raises :class:`TableError` too).
    attrs : dict
        The global attributes.

    Raises
    ------
    TableError
        One message naming what is missing or wrong, and how to rebuild.
    """
    import h5py

    from .grid import Grid

    p = Path(path)
    rebuild = f"rebuild it with: python -m build_tables --force --out {p}"
    if not p.is_file():
        msg = f"table file {str(p)!r} does not exist; {rebuild}"
        raise TableError(msg)
    try:
        f = h5py.File(p, "r")
    except (OSError, ValueError) as exc:
        msg = f"table file {str(p)!r} cannot be read ({type(exc).__name__}: {exc}); {rebuild}"
        raise TableError(msg) from None
    with f:
        attrs = {k: _plain(v) for k, v in f.attrs.items()}
        missing = [a for a in REQUIRED_ATTRS if a not in attrs]
        if "schema_version" in missing and "grid_spec" in missing:
            msg = f"{str(p)!r} is not an airbag_tables table; {rebuild}"
            raise TableError(msg)
        if missing:
            msg = f"{str(p)!r} lacks the attributes {missing}; {rebuild}"
            raise TableError(msg)
        version = int(attrs["schema_version"])
        if version != SCHEMA_VERSION:
            newer = "a newer airbag_tables (upgrade it) or " if version > SCHEMA_VERSION else ""
            msg = (
                f"{str(p)!r} has schema version {version}, this package reads "
                f"{SCHEMA_VERSION}: it was written by {newer}another version; {rebuild}"
            )
            raise TableError(msg)
        try:
            grid = Grid.from_json(attrs["grid_spec"])
            json.loads(attrs["solver"])
        except (ValueError, KeyError, TypeError) as exc:
            msg = f"{str(p)!r} has an unreadable grid or solver attribute ({exc}); {rebuild}"
            raise TableError(msg) from None
        problems = []
        for name, shape in lookup_shapes(grid).items():
            dims = LOOKUP_LAYOUT[name]
            if name not in f:
                problems.append(f"{name} is missing")
            elif f[name].shape != shape:
                problems.append(f"{name} has shape {f[name].shape}, expected {shape} {dims}")
        if problems:
            msg = f"{str(p)!r} is incomplete: {'; '.join(problems)}; {rebuild}"
            raise TableError(msg)
        try:
            arrays = {name: f[name][()] for name in LOOKUP_LAYOUT if name not in CHUNKED_VARS}
        except (OSError, ValueError) as exc:
            raise _damaged(p, exc, rebuild) from None
        arrays.update({name: _ChunkedVariable(f, name, p, rebuild) for name in CHUNKED_VARS})
        yield arrays, attrs
