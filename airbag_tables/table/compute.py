"""The computation of a table: every grid cell, bounce line and landed-side node solved,
the cells of the lookup checked, all assembled into one ``xarray.Dataset``.

:func:`solve_block` and :func:`solve_lines` are the units of parallel work (blocks of
grid cells in C order, blocks of (R, S_line, k, eta) lines); :func:`assemble` puts solved
blocks together and grades the lookup's cells (:func:`check_cells`). The resumable,
parallel driver that writes the file is :func:`.build.build`; :func:`table_dataset`
computes a small table in one process (the fingerprint's probe, tests).
"""

from __future__ import annotations

import datetime as dt
import json
import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..core.constants import REFERENCE
from ..core.glossary import variable_attrs
from ..core.model import burst_pressure_ratio
from ..solver import (
    ATOL,
    MAX_STEPS,
    RTOL,
    T_MAX,
    Status,
    bounce_line,
    burst_threshold,
    solve_many,
)
from .check import check_cells
from .coords import line_bursts, log_q_of
from .grid import AXES, Grid
from .schema import (
    CELL_DIMS,
    FLOAT_VARS,
    GRID_DIMS,
    INT_DTYPES,
    INT_VARS,
    LANDED_DIMS,
    LANDED_VARS,
    LINE_DIMS,
    LOOKUP_LAYOUT,
    SCHEMA_VERSION,
    SURPLUS_DIMS,
    SURPLUS_QUANTITIES,
)

#: Cells per joblib task: about a second of work, so scheduling overhead stays small.
BLOCK_CELLS: int = 4096


#: Lines (R, S_line, k, eta) per task of the bounce-line and lookup-table phase.
BLOCK_LINES: int = 128


def solver_options() -> dict[str, Any]:
    """The solver settings a table is built with (recorded in the file)."""
    return {
        "method": "Dormand-Prince 5(4), event location on the continuous extension",
        "rtol": RTOL,
        "atol": ATOL,
        "t_max": T_MAX,
        "max_steps": MAX_STEPS,
    }


def solve_block(
    grid: Grid, block: int, block_cells: int = BLOCK_CELLS
) -> tuple[int, dict[str, np.ndarray]]:
    """Solve the cells of one block.

    Parameters
    ----------
    grid : Grid
        The table grid.
    block : int
        Block number: cells ``block * block_cells`` up to the next block, in C order.
    block_cells : int, optional
        Cells per block.

    Returns
    -------
    tuple
        ``(block, arrays)`` with one array per stored variable.
    """
    start = block * block_cells
    stop = min(start + block_cells, grid.size)
    pts = grid.cell_points(start, stop)
    out = solve_many(*(pts[name] for name in AXES))
    arrays = {name: getattr(out, name).astype(np.float32) for name in FLOAT_VARS}
    for name in INT_VARS:
        arrays[name] = getattr(out, name).astype(INT_DTYPES[name])
    return block, arrays


def burst_thresholds(grid: Grid) -> np.ndarray:
    """Largest bursting patch pressure [psi] at every (R, S_line, k) node of the lookup
    side, shape (R, S_line, k)."""
    R, S, k = np.meshgrid(grid.axis("R").array, grid.line_s, grid.line_k, indexing="ij")
    out = np.empty(R.size)
    burst_threshold(R.ravel(), S.ravel(), k.ravel(), RTOL, ATOL, out)
    return out.reshape(R.shape)


def solve_lines(
    grid: Grid, block: int, thresholds: np.ndarray
) -> tuple[int, dict[str, np.ndarray]]:
    """Bounce line and landed-side lookup cells of one block of (R, S_line, k, eta) lines.

    Parameters
    ----------
    grid : Grid
        The table grid.
    block : int
        Block number: lines ``block * BLOCK_LINES`` up to the next block, in C order.
    thresholds : ndarray
        :func:`burst_thresholds` of the grid [psi].

    Returns
    -------
    tuple
        ``(block, arrays)``: ``Q_bounce`` per line and the ``*_landed`` values and
        ``status_landed`` per line and xi node (flattened, line-major).
    """
    start = block * BLOCK_LINES
    stop = min(start + BLOCK_LINES, grid.n_lines)
    pts = grid.line_points(start, stop)
    # the lines' burst pressures: eta * cap (coords.burst_cap)
    idx = np.unravel_index(np.arange(start, stop), grid.line_shape)
    b_max = grid.axis("burst_psi").values[-1]
    pts["burst_psi"] = line_bursts(pts["burst_psi"], thresholds[idx[0], idx[1], idx[2]], b_max)
    q_axis = grid.axis("Q")
    q_high = q_axis.values[-1]
    # searched over the table's own Q range: below it a heavily loaded bag with a very
    # small orifice bottoms out (the load lands in one stroke on an almost sealed
    # spring), so the landed set along Q is no longer one interval there
    q_low = q_axis.values[0]
    qb = np.empty(stop - start)
    bounce_line(
        pts["R"],
        pts["S"],
        pts["k"],
        burst_pressure_ratio(pts["burst_psi"]),
        q_low,
        q_high,
        RTOL,
        ATOL,
        qb,
    )
    xi = np.asarray(grid.xi)
    ok = np.isfinite(qb)
    lq = np.log(np.where(ok, qb, q_high))
    Q = np.exp(log_q_of(xi[None, :], lq[:, None], np.log(q_high)))
    sol = solve_many(Q, *(pts[a][:, None] for a in AXES[1:]))
    arrays: dict[str, np.ndarray] = {"Q_bounce": qb}
    for name in LANDED_VARS:
        v = getattr(sol, name.removesuffix("_landed"))
        arrays[name] = np.where(ok[:, None], v, np.nan).astype(np.float32).ravel()
    arrays["status_landed"] = np.where(ok[:, None], sol.status, -1).astype(np.int8).ravel()
    return block, arrays


def _line_arrays(
    lines: dict[int, dict[str, np.ndarray]], thresholds: np.ndarray
) -> dict[str, np.ndarray]:
    """The lookup side's flat arrays from the solved line blocks, in block order."""
    arrays = {
        name: np.concatenate([lines[b][name] for b in range(len(lines))])
        for name in ("Q_bounce", *LANDED_VARS, "status_landed")
    }
    arrays["burst_threshold_psi"] = thresholds
    return arrays


def lookup_side(grid: Grid, lines: dict[int, dict[str, np.ndarray]], thresholds: np.ndarray) -> Any:
    """The table's lookup side alone: what its cell check reads (:class:`.check.CellCheck`).

    Parameters
    ----------
    grid : Grid
        The table grid.
    lines : dict of int to dict of str to ndarray
        Every block of :func:`solve_lines`, by block number.
    thresholds : ndarray
        :func:`burst_thresholds` of the grid [psi].

    Returns
    -------
    xarray.Dataset
        The burst threshold, bounce line and landed side, with the table's attributes;
        no grid cubes, none of the cell check's variables.
    """
    return to_dataset(grid, _line_arrays(lines, thresholds))


def assemble(
    grid: Grid,
    cells: dict[int, dict[str, np.ndarray]],
    lines: dict[int, dict[str, np.ndarray]],
    thresholds: np.ndarray,
    *,
    progress: bool = True,
    checked: dict[str, np.ndarray] | None = None,
) -> Any:
    """The table from its solved blocks: the dataset, its cells checked and graded.

    The cell check runs under the joblib configuration in force, unless its result is
    given (``checked``: the build checks the cells while it solves the grid).

    Parameters
    ----------
    grid : Grid
        The table grid.
    cells, lines : dict of int to dict of str to ndarray
        Every block of :func:`solve_block` and :func:`solve_lines`, by block number.
    thresholds : ndarray
        :func:`burst_thresholds` of the grid [psi].
    progress : bool, optional
        Show a progress bar for the cell check.
    checked : dict of str to ndarray, optional
        ``lookup_grade``, ``interpolation_grade`` and ``lookup_surplus`` already
        computed by a :class:`.check.CellCheck` of these lines.

    Returns
    -------
    xarray.Dataset
        Every stored variable, the cell check's included, with CF metadata.
    """
    arrays = {
        name: np.concatenate([cells[b][name] for b in range(len(cells))])
        for name in FLOAT_VARS + INT_VARS
    }
    arrays.update(_line_arrays(lines, thresholds))
    ds = to_dataset(grid, arrays)
    if checked is None:
        checked = check_cells(ds, progress=progress)
    return with_check(ds, grid, checked)


def with_check(ds: Any, grid: Grid, checked: dict[str, np.ndarray]) -> Any:
    """``ds`` with the cell check's variables, ``lookup_grade``, ``interpolation_grade``
    and ``lookup_surplus``.

    Parameters
    ----------
    ds : xarray.Dataset
        The table without them.
    grid : Grid
        Its grid.
    checked : dict of str to ndarray
        As :meth:`.check.CellCheck.results` returns them.

    Returns
    -------
    xarray.Dataset
    """
    for name in ("lookup_grade", "interpolation_grade"):
        ds[name] = (CELL_DIMS, checked[name], variable_attrs(name))
    # the check points' k and eta: the first node's face, then each cell's middle (the
    # middle in log k on a log-scaled k axis, the lookup's coordinate)
    k_nodes, eta_nodes = grid.line_k, np.asarray(grid.eta)
    geometric = (grid.axis("k").scale == "log", False)
    mid = [
        (np.sqrt(x[:-1] * x[1:]) if geo else 0.5 * (x[:-1] + x[1:])) if len(x) > 1 else x
        for x, geo in zip((k_nodes, eta_nodes), geometric, strict=True)
    ]
    coords = {
        "k_check": ("k_check", np.r_[k_nodes[0], mid[0]], variable_attrs("k_check")),
        "eta_check": ("eta_check", np.r_[eta_nodes[0], mid[1]], variable_attrs("eta_check")),
        "quantity": ("quantity", np.array(SURPLUS_QUANTITIES)),
    }
    surplus = (SURPLUS_DIMS, checked["lookup_surplus"], variable_attrs("lookup_surplus"))
    return ds.assign_coords(coords).assign(lookup_surplus=surplus)


def table_dataset(grid: Grid, *, progress: bool = False) -> Any:
    """Solve a whole table in this process, in memory: no checkpoints, no file.

    For small grids (the fingerprint's probe table, tests); :func:`build` is the
    parallel, resumable form of the same computation.

    Parameters
    ----------
    grid : Grid
        The table grid.
    progress : bool, optional
        Show a progress bar for the cell check.

    Returns
    -------
    xarray.Dataset
        As :func:`assemble` returns it.
    """
    thresholds = burst_thresholds(grid)
    cells = {b: solve_block(grid, b)[1] for b in range(-(-grid.size // BLOCK_CELLS))}
    lines = {b: solve_lines(grid, b, thresholds)[1] for b in range(-(-grid.n_lines // BLOCK_LINES))}
    return assemble(grid, cells, lines, thresholds, progress=progress)


def git_commit() -> str:
    """The source tree's git commit (with ``-dirty`` for local changes), or ``unknown``."""
    root = Path(__file__).resolve().parents[2]
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return sha + ("-dirty" if dirty else "")


def to_dataset(grid: Grid, arrays: dict[str, np.ndarray]) -> Any:
    """The table as an ``xarray.Dataset`` with CF metadata.

    Parameters
    ----------
    grid : Grid
        The table grid.
    arrays : dict
        Flat arrays (C order over the grid) of every stored variable; without the grid
        cubes, the lookup side alone (:func:`lookup_side`).

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    coords = {
        a.name: (a.name, a.array, {**variable_attrs(a.name), "interpolation_scale": a.scale})
        for a in grid.axes
    }
    data = {}
    for name in (v for v in FLOAT_VARS + INT_VARS if v in arrays):  # all, or none
        attrs = variable_attrs(name)
        if name == "status":
            attrs["flag_values"] = np.array([s.value for s in Status], dtype=np.int8)
            attrs["flag_meanings"] = " ".join(s.name.lower() for s in Status)
        data[name] = (GRID_DIMS, arrays[name].reshape(grid.shape), attrs)
    coords["xi"] = ("xi", np.asarray(grid.xi), variable_attrs("xi"))
    coords["eta"] = ("eta", grid.eta, variable_attrs("eta"))
    coords["S_line"] = (
        "S_line",
        grid.line_s,
        {**variable_attrs("S_line"), "interpolation_scale": grid.axis("S").scale},
    )
    coords["k_line"] = (
        "k_line",
        grid.line_k,
        {**variable_attrs("k_line"), "interpolation_scale": grid.axis("k").scale},
    )
    data["burst_threshold_psi"] = (
        LOOKUP_LAYOUT["burst_threshold_psi"],
        arrays["burst_threshold_psi"],
        variable_attrs("burst_threshold_psi"),
    )
    data["Q_bounce"] = (
        LINE_DIMS,
        arrays["Q_bounce"].reshape(grid.line_shape),
        variable_attrs("Q_bounce"),
    )
    n_xi = len(grid.xi)
    for name in (*LANDED_VARS, "status_landed"):
        cube = arrays[name].reshape(grid.n_lines, n_xi).T.reshape(n_xi, *grid.line_shape)
        attrs = variable_attrs(name)
        if name == "status_landed":
            attrs["flag_values"] = np.array([-1, *(s.value for s in Status)], dtype=np.int8)
            attrs["flag_meanings"] = "no_landing " + " ".join(s.name.lower() for s in Status)
        data[name] = (LANDED_DIMS, cube, attrs)
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        {
            "title": "airbag_tables: Browning's vented air bag shock absorber, tabulated",
            "Conventions": "CF-1.10",
            "references": REFERENCE,
            "schema_version": SCHEMA_VERSION,
            "package_version": __version__,
            "git_commit": git_commit(),
            "solver": json.dumps(solver_options(), sort_keys=True),
            "grid_spec": grid.to_json(),
            "grid_digest": grid.digest,
            "created": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "status_meanings": json.dumps({s.name.lower(): s.message for s in Status}),
        }
    )
    return ds
