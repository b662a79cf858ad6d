"""The build's check of the lookup, cell by cell.

Every landed-side cell that a data chart draws (a corner with N in
:data:`airbag_tables.core.limits.CHART_N_RANGE` widened by :data:`CHECK_MARGIN_N`; the
study's useful region lies inside) is solved directly at its midpoint, in the lookup's
own coordinates, where interpolation error peaks (a cell on the k = 0 or no-patch face
also at that face's midpoint); its ``lookup_grade`` is the lookup's largest error there
over the tolerance (:data:`airbag_tables.core.limits.LOOKUP_TOLERANCE`),
times ``GRADE_SCALE``. A lookup solves the points of cells graded rough
(:func:`.interpolation.rough_grade`). The same solves give ``lookup_surplus``, the
interpolation's error at each check point, which the lookup adds back inside the cell
(:mod:`.surplus`); the grade is of the interpolation before it.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np

from ..core.limits import CHART_N_RANGE, LOOKUP_TOLERANCE
from ..solver import Status, solve_many
from .coords import LOOKUP_VARS, burst_cap, burst_of, from_smooth, log_q_of
from .grid import AXES
from .interpolation import Source, _stage_parallel
from .lookup import Tables
from .schema import GRADE_FAILED, GRADE_SCALE, GRADE_UNCHECKED
from .surplus import surplus_array

#: Cells are checked where a corner's N lies in the chart range widened by this [g] on
#: both sides: 2-26 g. Measured (``tests/test_tables.py``): no random one-stroke landing
#: with 3 <= N <= 25 g, and no useful bag, lies in an unchecked cell.
CHECK_MARGIN_N: float = 1.0


#: Axes of the landed-side table (k, eta) whose first node, 0, is a plane lookups sit
#: on exactly: inextensible fabric (the basic theory) and no patch. A lookup there
#: interpolates over the other axes alone, so a cell on such a plane is also checked at
#: its face's midpoint (and at its edge's, on both). Without it the k = 0 plane at
#: S = 2.2 was graded by its cells' midpoints at k = 0.0625 alone: 7.5 % of a data
#: chart's points solved, N p99 0.89 % (tests/test_chart_accuracy.py).
FACE_AXES: tuple[int, ...] = (3, 4)


def cell_midpoints(tables: Tables) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """The landed-side cells a data chart draws, and the bags at which they are checked.

    A cell is checked when one of its corners has N in the chart range widened by
    :data:`CHECK_MARGIN_N`. It is checked at its midpoint, the middle of the cell
    in the lookup's coordinates (xi, log R, log S, k, eta), where the error of
    interpolation is largest, and, for a cell on the k = 0 or no-patch face
    (:data:`FACE_AXES`), at the middle of that face (and of their common edge) too.
    Each is mapped to a bag through the table's own bounce line and burst threshold,
    as a lookup maps it back.

    Parameters
    ----------
    tables : Tables
        The table being checked.

    Returns
    -------
    cells : ndarray of int64, shape (m, 5)
        Cell indices along (xi, R, S, k, eta) of each point (a cell on a face
        appears once more for each face point).
    points : dict of str to ndarray
        ``Q``, ``R``, ``S``, ``k``, ``burst_psi`` of the check points, [-] and [psi];
        Q is NaN where the table has no bounce line there.
    faces : ndarray of bool, shape (m, 2)
        Whether each point lies on its cell's first-node face along k and along eta
        (both: their edge; neither: the cell's midpoint).
    """
    st = tables.stages
    values, _, nodes = st.landed
    N = from_smooth(values)[..., 0]
    near = (N >= CHART_N_RANGE[0] - CHECK_MARGIN_N) & (N <= CHART_N_RANGE[1] + CHECK_MARGIN_N)
    for ax in range(5):  # a cell is near when one of its corners is
        if near.shape[ax] > 1:
            near = np.logical_or(
                near.take(range(near.shape[ax] - 1), axis=ax),
                near.take(range(1, near.shape[ax]), axis=ax),
            )
    cells = np.argwhere(near)
    W = np.empty((len(cells), 5))
    for ax in range(5):
        nd = nodes[ax]
        i = cells[:, ax]
        W[:, ax] = nd[i] if len(nd) == 1 else 0.5 * (nd[i] + nd[i + 1])
    # the cells on the planes where lookups sit on a node, at their face's midpoint too
    cells_all, W_all = [cells], [W]
    flags_all = [np.zeros((len(cells), len(FACE_AXES)), dtype=bool)]
    on_face = [ax for ax in FACE_AXES if len(nodes[ax]) > 1 and nodes[ax][0] == 0.0]
    for n_faces in range(1, len(on_face) + 1):
        for faces in itertools.combinations(on_face, n_faces):
            sel = np.all(cells[:, list(faces)] == 0, axis=1)
            Wf = W[sel].copy()
            Wf[:, list(faces)] = 0.0
            cells_all.append(cells[sel])
            W_all.append(Wf)
            flags = np.zeros((int(sel.sum()), len(FACE_AXES)), dtype=bool)
            flags[:, [FACE_AXES.index(ax) for ax in faces]] = True
            flags_all.append(flags)
    points = bags_at(tables, np.concatenate(W_all))
    return np.concatenate(cells_all), points, np.concatenate(flags_all)


def bags_at(tables: Tables, W: np.ndarray) -> dict[str, np.ndarray]:
    """The bags at lookup coordinates ``W``, through the table's own burst threshold
    and bounce line, as a lookup maps them back.

    Parameters
    ----------
    tables : Tables
        An opened table.
    W : ndarray, shape (m, 5)
        ``xi``, log R, log S, k and ``eta`` (S and k as the table's axes scale them).

    Returns
    -------
    dict of str to ndarray
        ``Q``, ``R``, ``S``, ``k``, ``burst_psi`` [-], [psi]; Q is NaN where the table
        has no bounce line there.
    """
    st = tables.stages
    m = len(W)
    out = np.empty((m, 1))
    src = np.empty(m, dtype=np.int8)
    V = W.copy()
    V[:, 0] = 0.0
    V[:, 4] = 0.0
    bt, qb = st.burst_threshold, st.bounce_line
    _stage_parallel(bt[0], bt[1], *bt[2], V, out, src)
    cap = burst_cap(np.exp(out[:, 0]), st.b_max)
    V[:, 4] = W[:, 4]
    _stage_parallel(qb[0], qb[1], *qb[2], V, out, src)
    log_qb = np.where(src == Source.INVALID, np.nan, out[:, 0])
    return {
        "Q": np.exp(log_q_of(W[:, 0], log_qb, st.log_q_max)),
        "R": np.exp(W[:, 1]),
        "S": np.exp(W[:, 2]) if st.log_sk[0] else W[:, 2],
        "k": np.exp(W[:, 3]) if st.log_sk[1] else W[:, 3],
        "burst_psi": burst_of(W[:, 4], cap),
    }


def grade_cells(
    tables: Tables,
    cells: np.ndarray,
    points: dict[str, np.ndarray],
    faces: np.ndarray,
    solved: dict[str, np.ndarray],
) -> dict[str, np.ndarray]:
    """``lookup_grade`` of every landed-side cell from direct solves at its check
    points (the largest of a cell's points), and ``lookup_surplus``, the
    interpolation's error at each of them (:mod:`.surplus`).

    Both are of the interpolation alone: ``tables`` has no surplus yet (the surplus
    makes the lookup exact at the check points, so it cannot grade itself).

    Parameters
    ----------
    tables : Tables
        The table being checked.
    cells, points, faces : ndarray, dict, ndarray
        As returned by :func:`cell_midpoints`.
    solved : dict of str to ndarray
        ``N`` [g], ``sigma``, ``T1``, ``residual_energy`` [-] and ``status`` of direct
        solves at the points (anything where Q is NaN).

    Returns
    -------
    dict of str to ndarray
        ``lookup_grade``, uint8 of shape ``tables.cell_shape``: ``ceil(GRADE_SCALE *
        max(err_N / tol_N, err_sigma / tol_sigma, err_T1 / tol_T1))`` (at most 250),
        ``GRADE_UNCHECKED`` away from the chart's range, ``GRADE_FAILED`` where the
        lookup fails at the midpoint; ``lookup_surplus``, as
        :func:`.surplus.surplus_array` returns it.
    """
    grade = np.full(tables.cell_shape, GRADE_UNCHECKED, dtype=np.uint8)
    g = np.full(len(cells), GRADE_FAILED, dtype=np.uint8)
    with np.errstate(invalid="ignore"):
        arrays = {a: np.asarray(points[a], dtype=np.float64) for a in AXES}
        inside = np.isfinite(arrays["Q"]) & tables.inside(arrays)
    idx = np.flatnonzero(inside)
    look = tables.lookup(*(arrays[a][idx] for a in AXES), refine=False)
    one_stroke = np.asarray(solved["status"])[idx] == Status.LANDED
    tol = LOOKUP_TOLERANCE
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.maximum.reduce(
            [
                np.abs(look.N / solved["N"][idx] - 1.0) / tol["N"],
                np.abs(look.sigma - solved["sigma"][idx]) / tol["sigma"],
                np.abs(look.T1 - solved["T1"][idx]) / tol["T1"],
            ]
        )
    both = look.valid & one_stroke & np.isfinite(ratio)
    g_idx = np.full(idx.size, GRADE_FAILED, dtype=np.uint8)
    g_idx[both] = np.minimum(np.ceil(GRADE_SCALE * ratio[both]), 250).astype(np.uint8)
    g_idx[~look.valid & ~one_stroke] = 0  # both say: no one-stroke landing here
    g[idx] = g_idx
    # a face point outside the table (no bounce line there, or Q beyond its range) is
    # where no lookup lands: it does not count (a midpoint's, as before, fails the cell)
    g[faces.any(axis=1) & ~inside] = 0
    at = tuple(cells.T)
    grade[at] = 0
    np.maximum.at(grade, at, g)
    exact = np.stack([np.asarray(solved[v])[idx][both] for v in LOOKUP_VARS], axis=-1)
    table = np.stack([getattr(look, v)[both] for v in LOOKUP_VARS], axis=-1)
    surplus = surplus_array(tables.cell_shape, cells, faces, idx[both], exact, table)
    return {"lookup_grade": grade, "lookup_surplus": surplus}


def _solve_points(chunk: int, points: dict[str, np.ndarray]) -> tuple[int, dict[str, np.ndarray]]:
    sol = solve_many(*(points[name] for name in AXES))
    return chunk, {**{v: getattr(sol, v) for v in LOOKUP_VARS}, "status": sol.status}


class CellCheck:
    """The cell check of one table, in pieces that a scheduler can run in any order.

    Only the lookup side of the table is read (:data:`.schema.LOOKUP_LAYOUT` without
    ``lookup_grade`` and ``lookup_surplus``: the burst threshold, the bounce line and the
    landed side), so the build starts the check as soon as those are solved, while grid
    cells are still being solved. The midpoints are solved in chunks of
    :data:`CHECK_POINTS` (:meth:`task`, :meth:`record`); :meth:`results` grades the
    cells and gives their surplus once every chunk is in.

    Parameters
    ----------
    ds : xarray.Dataset
        The table's lookup side (or the whole table), without ``lookup_grade`` and
        ``lookup_surplus``.
    """

    def __init__(self, ds: Any) -> None:
        self.tables = Tables.from_dataset(ds, Path("table being built"))
        self.cells, self.points, self.faces = cell_midpoints(self.tables)
        todo = np.flatnonzero(np.isfinite(self.points["Q"]) & np.isfinite(self.points["burst_psi"]))
        self.size = int(todo.size)
        self.chunks = np.array_split(todo, max(1, -(-todo.size // CHECK_POINTS)))
        self.solved = {name: np.full(len(self.cells), np.nan) for name in LOOKUP_VARS}
        self.solved["status"] = np.full(len(self.cells), -1, dtype=np.int8)
        self._missing = set(range(len(self.chunks)))

    def task(self, chunk: int) -> tuple[Any, tuple, dict]:
        """The joblib task (``delayed``) that solves the midpoints of chunk ``chunk``."""
        from joblib import delayed

        c = self.chunks[chunk]
        return delayed(_solve_points)(chunk, {a: self.points[a][c] for a in AXES})

    def record(self, chunk: int, solved: dict[str, np.ndarray]) -> int:
        """Keep the solves of chunk ``chunk``; return its number of midpoints."""
        for name, v in solved.items():
            self.solved[name][self.chunks[chunk]] = v
        self._missing.discard(chunk)
        return int(self.chunks[chunk].size)

    @property
    def complete(self) -> bool:
        """Every chunk solved."""
        return not self._missing

    def results(self) -> dict[str, np.ndarray]:
        """``lookup_grade`` and ``lookup_surplus`` (:func:`grade_cells`)."""
        return grade_cells(self.tables, self.cells, self.points, self.faces, self.solved)


def check_cells(ds: Any, *, progress: bool = True) -> dict[str, np.ndarray]:
    """Check the lookup in every landed-side cell a data chart draws.

    Solves each cell's check points (:func:`cell_midpoints`) directly, in parallel
    under the joblib configuration in force, and grades the cell by the lookup's
    largest error there (:func:`grade_cells`). The build runs the same
    :class:`CellCheck` alongside the solving of the grid cells.

    Parameters
    ----------
    ds : xarray.Dataset
        The table, without ``lookup_grade`` and ``lookup_surplus``.
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    dict of str to ndarray
        ``lookup_grade`` and ``lookup_surplus`` (:func:`grade_cells`).
    """
    from joblib import Parallel
    from tqdm.auto import tqdm

    check = CellCheck(ds)
    runner = Parallel(return_as="generator_unordered", batch_size=1)
    bar = tqdm(
        total=check.size, unit="point", unit_scale=True, desc="checking", disable=not progress
    )
    with bar:
        for i, res in runner(check.task(i) for i in range(len(check.chunks))):
            bar.update(check.record(i, res))
    return check.results()


#: Midpoints per joblib task of the cell check.
CHECK_POINTS: int = 16384
