"""Compiling the build's kernels once, in parallel, before the build starts.

numba compiles a kernel in the process that first calls it and caches it on disk;
another process that calls it later loads it from there. On a fresh install a build
would otherwise compile the solver in its main process while the workers wait (the
burst thresholds come first), then the lookup's kernels there too (the fingerprint and
the cell check), behind one compiler lock, while each worker compiles its own entry
points.

:func:`warm_kernels` instead sends two tasks to the build's pool before any work: one
compiles the solver's entry points (:func:`compile_solver`: the fingerprint's probe
grid, a few cells), the other the lookup's (:func:`compile_lookup`: made-up blocks of
the same grid, so that it needs no solver). They run side by side; every process after
them only loads what they cached (``tests/test_build.py`` checks that a build then
compiles nothing). With the cache warm both are loads: 3 s. Measured on 2 cores with
an empty cache, the default build took 195.0 s before and 184.4 s with it, 41 s of
it this warm-up; with the cache warm, 134.9 and 137.4 s.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from ..solver import Status
from .grid import AXES, Grid
from .schema import FLOAT_VARS, INT_DTYPES, INT_VARS, LANDED_VARS

#: Cells of the probe grid each solver entry point is called on.
_CELLS: int = 32


def _probe_grid() -> Grid:
    from .fingerprint import PROBE_SPEC

    return Grid.from_spec(PROBE_SPEC)


def compile_solver() -> float:
    """Call every solver entry point the build and a lookup call, on a few cells.

    Returns
    -------
    float
        Time taken [s].
    """
    from ..solver import solve_many
    from .check import _solve_points
    from .compute import burst_thresholds, solve_block, solve_lines
    from .fingerprint import probe_points

    t0 = time.perf_counter()
    grid = _probe_grid()
    thresholds = burst_thresholds(grid)
    solve_lines(grid, 0, thresholds)
    solve_block(grid, 0, _CELLS)
    points = probe_points(grid, _CELLS)
    _solve_points(0, points)
    # and the threaded batch a lookup solves its rough points with, when they are many
    solve_many(*(points[a] for a in AXES), parallel=True)
    return time.perf_counter() - t0


def synthetic_blocks(grid: Grid) -> tuple[dict, dict, np.ndarray]:
    """Made-up solved blocks of ``grid``, of the stored types and layout.

    Every kind of line is in them (no bounce line, one inside the Q range, every orifice
    landing), so that every path of the lookup is taken; nothing is solved.

    Parameters
    ----------
    grid : Grid
        The grid.

    Returns
    -------
    tuple
        The cells and the lines, each one block by block number (as the build holds
        the arrays :func:`.compute.solve_block` and :func:`.compute.solve_lines`
        return), and the burst thresholds [psi].
    """
    n, n_lines, n_xi = grid.size, grid.n_lines, len(grid.xi)
    ramp = np.linspace(0.0, 1.0, n)
    cells = {name: (1.0 + ramp).astype(np.float32) for name in FLOAT_VARS}
    cells.update({name: np.zeros(n, dtype=INT_DTYPES[name]) for name in INT_VARS})
    cells["status"][::2] = Status.LANDED_AFTER_BOUNCE
    q = grid.axis("Q").values
    kinds = np.arange(n_lines) % 3
    q_bounce = np.where(kinds == 0, np.nan, np.where(kinds == 1, np.sqrt(q[0] * q[-1]), q[0]))
    line_ramp = np.linspace(0.0, 1.0, n_lines * n_xi)
    lines = {"Q_bounce": q_bounce}
    lines.update({name: (1.0 + line_ramp).astype(np.float32) for name in LANDED_VARS})
    lines["status_landed"] = np.full(n_lines * n_xi, Status.LANDED, dtype=np.int8)
    # one per (R, S_line, k), the lines' first three axes
    thresholds = np.full(grid.line_shape[:3], 0.5 * grid.axis("burst_psi").values[-1])
    return {0: cells}, {0: lines}, thresholds


def compile_lookup() -> float:
    """Call every lookup kernel the build calls (the cell check's plan and grading, the
    fingerprint's lookups) on made-up blocks (:func:`synthetic_blocks`): the solver is
    not compiled.

    Returns
    -------
    float
        Time taken [s].
    """
    from .check import CellCheck
    from .compute import assemble, lookup_side
    from .fingerprint import probe_points
    from .interpolation import _CHUNK, is_rough
    from .lookup import Tables

    t0 = time.perf_counter()
    grid = _probe_grid()
    cells, lines, thresholds = synthetic_blocks(grid)
    check = CellCheck(lookup_side(grid, lines, thresholds))
    while chunks := check.pending():  # nothing solved: every cell fails, none is re-checked
        for chunk in chunks:
            check.record(chunk, {})
    checked = check.results()
    checked["lookup_grade"][:] = 0
    checked["lookup_surplus"][:] = 0.0  # the correction runs, and changes nothing
    is_rough(checked["lookup_grade"])
    checked["interpolation_grade"][:] = 0
    ds = assemble(grid, cells, lines, thresholds, checked=checked)
    tables = Tables.from_dataset(ds, Path("-"))
    # enough points for the lookup's parallel pipeline, as the cell check grades
    args = [probe_points(grid, 2 * _CHUNK + 1)[a] for a in AXES]
    for refine in (False, True):
        tables.lookup(*args, refine=refine)
    tables.bounce_line(*args[1:])
    return time.perf_counter() - t0


def warm_kernels(config: dict[str, Any], *, progress: bool = True) -> None:
    """Compile the solver and the lookup side by side in the build's pool.

    Parameters
    ----------
    config : dict
        joblib's configuration (``parallel_config`` keywords) of the build.
    progress : bool, optional
        Show a progress bar.
    """
    from joblib import Parallel, delayed, parallel_config
    from tqdm.auto import tqdm

    tasks = (compile_solver, compile_lookup)
    with (
        tqdm(total=len(tasks), desc="compiling", unit="part", disable=not progress) as bar,
        parallel_config(**config),
    ):
        runner = Parallel(return_as="generator_unordered", batch_size=1)
        for _ in runner(delayed(f)() for f in tasks):
            bar.update()
