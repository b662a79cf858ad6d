"""The build's check of the lookup, cell by cell.

Every landed-side cell a lookup can read (a corner where the load lands in one stroke)
is solved directly at its midpoint, in the lookup's own coordinates, where
interpolation error peaks (a cell on the k = 0 or no-patch face also at that face's
midpoint). Its ``interpolation_grade`` is the interpolation's largest error there over
the tolerance (:data:`airbag_tables.core.limits.LOOKUP_TOLERANCE`; N's error relative
to N, or to :data:`~airbag_tables.core.limits.N_ERROR_FLOOR_G` below it), times
``GRADE_SCALE``, and ``GRADE_FAILED`` where the load does not land in one stroke there
or the lookup gives no value. So no cell a lookup reads is unchecked: before, only the
cells with a corner's N in 2-26 g were (the chart range widened by 1 g), and in the
others the lookup served values for bags that rebound (49 of 200,000 random bags, N
29-96 g, 8 of them still bouncing at T = 150; none with the whole check, which leaves
the 2 it had in checked cells, both on the table's bounce line; docs/measurements.md,
"Lookup accuracy and speed"). The same
solves give ``lookup_surplus``, the interpolation's error at each of those points,
which the lookup adds back inside the cell (:mod:`.surplus`), so that the table is
exact there and they cannot grade it any more.

A cell graded rough by its midpoint (:func:`.interpolation.rough_grade`) is then solved
again at two re-check points and at its k faces (:func:`recheck_points`) and graded by
the error of the table as a lookup serves it, the surplus added: that is its
``lookup_grade`` (a face's error grades both cells that share it), and a lookup solves
the points of the cells still rough. Every other cell's ``lookup_grade`` is its
``interpolation_grade``, raised where it shares a k face with a re-checked cell to that
face's grade. The inversion's plane, which reads the table without
the surplus, goes by ``interpolation_grade``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core.limits import LOOKUP_TOLERANCE, N_ERROR_FLOOR_G
from ..solver import Status, solve_many
from .coords import LOOKUP_VARS, burst_caps, burst_of, from_smooth, log_q_of
from .grid import AXES
from .interpolation import Source, _stage_parallel, is_rechecked
from .lookup import Tables
from .schema import GRADE_FAILED, GRADE_MAX, GRADE_SCALE, GRADE_UNCHECKED, SURPLUS_DIMS
from .stencil import _ETA_AXIS, _K_AXIS, _ON_NODE
from .surplus import surplus_array

#: Axes of the landed-side table (k, eta) whose first node, 0, is a plane lookups sit
#: on exactly: inextensible fabric (the basic theory) and no patch. A lookup there
#: interpolates over the other axes alone, so a cell on such a plane is also checked at
#: its face's midpoint (and at its edge's, on both). Without it the k = 0 plane at
#: S = 2.2 was graded by its cells' midpoints at k = 0.0625 alone: 7.5 % of a data
#: chart's points solved, N p99 0.89 % (tests/test_chart_accuracy.py).
FACE_AXES: tuple[int, ...] = (_K_AXIS, _ETA_AXIS)


def cell_midpoints(tables: Tables) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """The landed-side cells a lookup reads, and the bags at which they are checked.

    A cell is checked when the load lands in one stroke at one of its corners. It is
    checked at its midpoint, the middle of the cell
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
        Q is NaN where the table has no bounce line there; the burst pressure lies
        above the table's largest only in cells wholly above it (elsewhere such a point
        is moved under it along eta: ``moved``, bool; :func:`_under_burst_top`).
    faces : ndarray of bool, shape (m, 2)
        Whether each point lies on its cell's first-node face along k and along eta
        (both: their edge; neither: the cell's midpoint).
    """
    values, _, nodes = tables.stages.landed
    near = np.isfinite(from_smooth(values)[..., 0])  # a one-stroke landing at the node
    for ax in range(5):  # a cell is near when one of its corners is
        if near.shape[ax] > 1:
            near = np.logical_or(
                near.take(range(near.shape[ax] - 1), axis=ax),
                near.take(range(1, near.shape[ax]), axis=ax),
            )
    cells = np.argwhere(near)
    return _with_faces(tables, cells, _in_cells(nodes, cells, np.full(cells.shape, 0.5)))


#: Where in its cell a rough cell's first re-check point lies along each axis (the
#: fraction of the way from the cell's first node, in the lookup's coordinates): this
#: or ``1 - RECHECK_T``, alternating from one cell to the next along every axis; the
#: second point lies opposite the first (``1 - t`` on every axis), so that each
#: re-checked cell is sampled in two opposite quadrants. The surplus makes the table
#: exact at the midpoints and the nodes: these points lie half-way between. Why two
#: points (a throw-away measurement before the choice, on 2,000 random bags a region):
#: docs/measurements.md, "Lookup accuracy and speed".
RECHECK_T: float = 0.25


def recheck_points(
    tables: Tables, cells: np.ndarray
) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """The re-check points of landed-side cells ``cells`` (:data:`RECHECK_T`) and the
    middles of their k faces (:func:`_k_face_points`), with their projections on the
    k = 0 and no-patch faces for a cell on those faces (as :func:`cell_midpoints`
    checks its midpoint there).

    Parameters
    ----------
    tables : Tables
        The table being checked.
    cells : ndarray of int64, shape (c, 5)
        Cell indices along (xi, R, S, k, eta).

    Returns
    -------
    cells, points, faces
        As :func:`cell_midpoints` returns them, for these points.
    """
    nodes = tables.stages.landed[2]
    first = np.where((cells + np.arange(5)) % 2 == 0, RECHECK_T, 1.0 - RECHECK_T)
    both = np.concatenate([cells, cells])
    t = np.concatenate([first, 1.0 - first])
    got = _with_faces(tables, both, _in_cells(nodes, both, t))
    face_cells, face_t = _k_face_points(cells, len(nodes[_K_AXIS]))
    if not len(face_cells):
        return got
    faced = _with_faces(tables, face_cells, _in_cells(nodes, face_cells, face_t))
    # on a k face (flagged as the k = 0 face is, whose k_check 0 the surplus reads only
    # from the midpoints' round): outside the table such a point does not count
    faced[2][:, 0] = True
    return (
        np.concatenate([got[0], faced[0]]),
        {a: np.concatenate([got[1][a], faced[1][a]]) for a in got[1]},
        np.concatenate([got[2], faced[2]]),
    )


def _k_face_points(cells: np.ndarray, n_k: int) -> tuple[np.ndarray, np.ndarray]:
    """The k faces of re-checked cells ``cells`` (their other coordinates at the cell's
    middle), each face once: the first node's face of each cell past the first along k
    (a face it shares with the cell below), and the last node's face of each cell whose
    cell above is not re-checked too, or that is the last (:func:`regrade_cells` grades
    both cells of a face by it).

    A data chart sits at one k, often on a node (k = 0.1, 0.2, ... of the default
    grid's). The surplus makes the table exact at the midpoints, the re-check points lie
    between midpoints and nodes along every axis, and a face on a node is the farthest
    from both: there the table alone was measured off by N p99 1.47 % on a chart plane
    (S 4.1, k 0.3, 7 psi) whose cells the re-check graded smooth (the default lookup's
    N p99 0.70 %). The k = 0 face is checked with the midpoints (:data:`FACE_AXES`).

    Returns
    -------
    cells : ndarray of int64, shape (f, 5)
    t : ndarray, shape (f, 5)
        The points' fractions of their cells (:func:`_in_cells`).
    """
    if n_k < 2 or not len(cells):
        return np.empty((0, 5), dtype=cells.dtype), np.empty((0, 5))
    lower = cells[cells[:, _K_AXIS] > 0]
    above = cells.copy()
    above[:, _K_AXIS] += 1
    dims = cells.max(axis=0) + 2  # room for the cell above the last
    has_above = np.isin(np.ravel_multi_index(above.T, dims), np.ravel_multi_index(cells.T, dims))
    upper = cells[~has_above]  # the last cell's, or one whose cell above is not re-checked
    t = np.full((len(lower) + len(upper), 5), 0.5)
    t[: len(lower), _K_AXIS] = 0.0
    t[len(lower) :, _K_AXIS] = 1.0
    return np.concatenate([lower, upper]), t


def _in_cells(nodes: tuple[np.ndarray, ...], cells: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Lookup coordinates of the points at fractions ``t`` (m, 5) of cells ``cells``."""
    W = np.empty(cells.shape)
    for ax in range(5):
        nd = nodes[ax]
        i = cells[:, ax]
        W[:, ax] = nd[i] if len(nd) == 1 else (1.0 - t[:, ax]) * nd[i] + t[:, ax] * nd[i + 1]
    return W


def _with_faces(
    tables: Tables, cells: np.ndarray, W: np.ndarray
) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """Points ``W`` of cells ``cells``, and for the cells on the planes where lookups sit
    on a node (:data:`FACE_AXES`) the same points on that face (and on their edge),
    mapped to bags (:func:`bags_at`); the face flags as :func:`cell_midpoints`'s."""
    nodes = tables.stages.landed[2]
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
    cells_all, W = np.concatenate(cells_all), np.concatenate(W_all)
    return cells_all, _under_burst_top(tables, cells_all, W), np.concatenate(flags_all)


def _under_burst_top(tables: Tables, cells: np.ndarray, W: np.ndarray) -> dict[str, np.ndarray]:
    """The bags at points ``W`` of cells ``cells`` (:func:`bags_at`), each point whose
    burst pressure lies above the table's largest moved along eta to the same fraction
    of its cell's part under it, and which were (``moved``).

    Where a line's burst threshold lies above the table's largest burst pressure, its
    cap bends beyond it (:func:`.coords.burst_cap`), and the top of the burst axis, 10
    psi, lies inside a cell along eta. Checked at points above 10 psi, outside the
    table, such a cell failed (255), and a lookup solved every query in it: at exactly
    10 psi, 95 % of a data chart's landings at S = 13.3 (schema 6's first table, a 60 x
    60 (Q, R) plane; 18 % with the points moved). A cell wholly above 10 psi, which no
    lookup reaches, keeps its points and fails. A moved point is not where the surplus
    forms put a check point (:mod:`.surplus`): it is graded, but no surplus is filed
    for it.
    """
    points = bags_at(tables, W)
    eta_nodes, b_max = tables.stages.landed[2][4], tables.stages.b_max
    moved = np.zeros(len(W), dtype=bool)
    with np.errstate(invalid="ignore"):
        over = np.flatnonzero(points["burst_psi"] > b_max)
    if over.size and len(eta_nodes) > 1:
        lo, hi = eta_nodes[cells[over, 4]], eta_nodes[cells[over, 4] + 1]
        cap = points["burst_psi"][over] / W[over, 4]
        top = np.minimum(hi, b_max / cap * (1.0 - 1e-12))  # eta at b_max, inside
        reach = top > lo
        V = W[over[reach]].copy()
        V[:, 4] = lo[reach] + (V[:, 4] - lo[reach]) / (hi - lo)[reach] * (top - lo)[reach]
        again = bags_at(tables, V)
        for a in points:
            points[a][over[reach]] = again[a]
        moved[over[reach]] = True
    points["moved"] = moved
    return points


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
        ``Q``, ``R``, ``S``, ``k``, ``burst_psi`` [-], [psi] (the burst pressure may lie
        above the table's largest: :func:`.coords.burst_cap`); Q is NaN where the table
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
    cap = burst_caps(np.exp(out[:, 0]), st.b_max)
    V[:, 4] = W[:, 4]
    _stage_parallel(qb[0], qb[1], *qb[2], V, out, src)
    log_qb = np.where(src == Source.INVALID, np.nan, out[:, 0])
    # the compiled maps take contiguous columns: one specialisation, the one the build's
    # warm-up compiles (a strided column compiled another in the build itself)
    xi, eta = np.ascontiguousarray(W[:, 0]), np.ascontiguousarray(W[:, 4])
    return {
        "Q": np.exp(log_q_of(xi, log_qb, st.log_q_max)),
        "R": np.exp(W[:, 1]),
        "S": np.exp(W[:, 2]) if st.log_sk[0] else W[:, 2],
        "k": np.exp(W[:, 3]) if st.log_sk[1] else W[:, 3],
        "burst_psi": burst_of(eta, cap),
    }


def grade_cells(
    tables: Tables,
    cells: np.ndarray,
    points: dict[str, np.ndarray],
    faces: np.ndarray,
    solved: dict[str, np.ndarray],
) -> dict[str, np.ndarray]:
    """``interpolation_grade`` of every landed-side cell from direct solves at its
    check points (the largest of a cell's points), and ``lookup_surplus``, the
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
        ``interpolation_grade``, uint8 of shape ``tables.cell_shape``: ``ceil(GRADE_SCALE
        * max(err_N / tol_N, err_sigma / tol_sigma, err_T1 / tol_T1))`` (at most
        ``GRADE_MAX``), ``GRADE_UNCHECKED`` where no corner lands, ``GRADE_FAILED``
        where the lookup fails at the midpoint; ``lookup_surplus``, as
        :func:`.surplus.surplus_array` returns it.
    """
    g, idx, both, look = _point_grades(tables, points, faces, solved)
    grade = np.full(tables.cell_shape, GRADE_UNCHECKED, dtype=np.uint8)
    _cell_max(grade, cells, g)
    keep = both & ~np.asarray(points["moved"])[idx]  # a moved point has no surplus
    exact = np.stack([np.asarray(solved[v])[idx][keep] for v in LOOKUP_VARS], axis=-1)
    table = np.stack([getattr(look, v)[keep] for v in LOOKUP_VARS], axis=-1)
    surplus = surplus_array(tables.cell_shape, cells, faces, idx[keep], exact, table)
    return {"interpolation_grade": grade, "lookup_surplus": surplus}


def regrade_cells(
    served: Tables,
    interpolation_grade: np.ndarray,
    cells: np.ndarray,
    points: dict[str, np.ndarray],
    faces: np.ndarray,
    solved: dict[str, np.ndarray],
) -> np.ndarray:
    """``lookup_grade``: ``interpolation_grade`` with the re-checked cells graded by the
    table as a lookup serves it at their re-check points (the largest of a cell's).

    The points are graded as the midpoints are (moved under the table's largest burst
    pressure along eta where they lie above it in a cell that reaches under it:
    :func:`_under_burst_top`): one outside the table (no bounce line there, or Q beyond
    the table's range) fails its cell, as a midpoint outside does, unless it lies on a
    face. That is the cautious side: the cell is solved by a lookup. (Not counting such
    points instead freed 206 of the 220,218 rough cells of the default table of schema
    5 and changed 631 grades in all: measured, not taken.)

    Parameters
    ----------
    served : Tables
        The table with its ``lookup_surplus``.
    interpolation_grade : ndarray of uint8
        As :func:`grade_cells` returns it.
    cells, points, faces : ndarray, dict, ndarray
        The re-check points (:func:`recheck_points`).
    solved : dict of str to ndarray
        Direct solves there, as for :func:`grade_cells`.

    Returns
    -------
    ndarray of uint8, shape ``served.cell_shape``
        The grades a lookup goes by (:func:`.interpolation.is_rough`).
    """
    grade = np.array(interpolation_grade, dtype=np.uint8)
    g, idx = _point_grades(served, points, faces, solved)[:2]
    _cell_max(grade, cells, g)
    inside = np.zeros(len(g), dtype=bool)
    inside[idx] = True
    # a point on a k face grades the other cell of that face too (:func:`_k_face_points`);
    # an unchecked cell (no corner lands) is graded by its faces alone
    k_nodes = served.stages.landed[2][_K_AXIS]
    k = np.asarray(points["k"], dtype=np.float64)
    k = np.log(k) if served.stages.log_sk[1] else k
    j = cells[:, _K_AXIS]
    near = _ON_NODE * (k_nodes[-1] - k_nodes[0])  # on the node, as a lookup reads it
    for step, node in ((-1, j), (1, np.minimum(j + 1, len(k_nodes) - 1))):
        on = faces[:, 0] & inside & (np.abs(k - k_nodes[node]) <= near)
        other = cells[on].copy()
        other[:, _K_AXIS] += step
        ok = (other[:, _K_AXIS] >= 0) & (other[:, _K_AXIS] < grade.shape[_K_AXIS])
        at = tuple(other[ok].T)
        grade[at] = np.where(grade[at] == GRADE_UNCHECKED, 0, grade[at])
        np.maximum.at(grade, at, g[on][ok])
    return grade


def _point_grades(
    tables: Tables, points: dict[str, np.ndarray], faces: np.ndarray, solved: dict[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, Any]:
    """The grade of each check point (``GRADE_FAILED`` where the lookup fails there), the
    points looked up, which of those both land in one stroke, and the lookups."""
    g = np.full(len(faces), GRADE_FAILED, dtype=np.uint8)
    arrays = {a: np.asarray(points[a], dtype=np.float64) for a in AXES}
    inside = _reached(tables, arrays)
    idx = np.flatnonzero(inside)
    look = tables.lookup(*(arrays[a][idx] for a in AXES), refine=False)
    one_stroke = np.asarray(solved["status"])[idx] == Status.LANDED
    tol = LOOKUP_TOLERANCE
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.maximum.reduce(
            [
                np.abs(look.N - solved["N"][idx])
                / np.maximum(np.abs(solved["N"][idx]), N_ERROR_FLOOR_G)
                / tol["N"],
                np.abs(look.sigma - solved["sigma"][idx]) / tol["sigma"],
                np.abs(look.T1 - solved["T1"][idx]) / tol["T1"],
            ]
        )
    both = look.valid & one_stroke & np.isfinite(ratio)
    g_idx = np.full(idx.size, GRADE_FAILED, dtype=np.uint8)
    g_idx[both] = np.minimum(np.ceil(GRADE_SCALE * ratio[both]), GRADE_MAX).astype(np.uint8)
    g_idx[~look.valid & ~one_stroke] = 0  # both say: no one-stroke landing here
    g[idx] = g_idx
    # a face point outside the table (no bounce line there, or Q beyond its range) is
    # where no lookup lands: it does not count (a midpoint's, as before, fails the cell)
    g[faces.any(axis=1) & ~inside] = 0
    return g, idx, both, look


def _reached(tables: Tables, points: dict[str, np.ndarray]) -> np.ndarray:
    """Where check points lie inside the table, where a lookup reaches them: a bounce
    line there, and Q, the burst pressure (above the largest where the burst cap bends
    beyond it) and the rest in range. Only these are solved and graded by their error."""
    with np.errstate(invalid="ignore"):
        return np.isfinite(points["Q"]) & tables.inside(points)


def _cell_max(grade: np.ndarray, cells: np.ndarray, g: np.ndarray) -> None:
    """Set the grade of cells ``cells`` to the largest of their points' ``g``."""
    at = tuple(cells.T)
    grade[at] = 0
    np.maximum.at(grade, at, g)


def _solve_points(chunk: int, points: dict[str, np.ndarray]) -> tuple[int, dict[str, np.ndarray]]:
    sol = solve_many(*(points[name] for name in AXES))
    return chunk, {**{v: getattr(sol, v) for v in LOOKUP_VARS}, "status": sol.status}


@dataclass
class _Points:
    """One round of the check's points and their solves."""

    cells: np.ndarray
    points: dict[str, np.ndarray]
    faces: np.ndarray
    solved: dict[str, np.ndarray] = field(init=False)

    def __post_init__(self) -> None:  # nothing solved yet: NaN, status -1
        self.solved = {name: np.full(len(self.cells), np.nan) for name in LOOKUP_VARS}
        self.solved["status"] = np.full(len(self.cells), -1, dtype=np.int8)

    def as_args(
        self,
    ) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray, dict[str, np.ndarray]]:
        """``cells, points, faces, solved``, as the grading functions take them."""
        return self.cells, self.points, self.faces, self.solved


class CellCheck:
    """The cell check of one table, in pieces that a scheduler can run in any order.

    Only the lookup side of the table is read (:data:`.schema.LOOKUP_LAYOUT` without
    the check's own variables: the burst threshold, the bounce line and the landed
    side), so the build starts the check as soon as those are solved, while grid cells
    are still being solved. The points are solved in chunks of :data:`CHECK_POINTS`
    (:meth:`pending`, :meth:`task`, :meth:`record`), in two rounds: the midpoints
    (:func:`cell_midpoints`), then, once they are all in, the re-check points of the
    cells they grade rough (:func:`recheck_points`), whose chunks :meth:`pending` gives
    from then on. :meth:`results` gives the grades and the surplus once every chunk is in.

    Parameters
    ----------
    ds : xarray.Dataset
        The table's lookup side (or the whole table), without ``lookup_grade``,
        ``interpolation_grade`` and ``lookup_surplus``.
    """

    def __init__(self, ds: Any) -> None:
        self._ds = ds
        self.tables = Tables.from_dataset(ds, _BEING_BUILT)
        self._rounds = [_Points(*cell_midpoints(self.tables))]
        self.chunks: list[tuple[int, np.ndarray]] = []  # (round, points)
        self.size = 0  # points planned so far
        self._missing: set[int] = set()
        self._handed = 0
        self._first: dict[str, np.ndarray] = {}
        self._served: Tables | None = None
        self._plan()

    def _plan(self) -> None:
        """Chunks for the newest round's points that a lookup reaches; re-check at once
        when the midpoints have none."""
        rnd = len(self._rounds) - 1
        p = self._rounds[rnd].points
        todo = np.flatnonzero(_reached(self.tables, p))  # the rest is graded unsolved
        if todo.size:
            for c in np.array_split(todo, -(-todo.size // CHECK_POINTS)):
                self._missing.add(len(self.chunks))
                self.chunks.append((rnd, c))
        self.size += int(todo.size)
        if not self._missing and rnd == 0:
            self._recheck()

    def _recheck(self) -> None:
        """Grade the midpoints, and plan the re-check of the cells they grade rough (a
        cell that fails at its midpoint stays failed)."""
        self._first = grade_cells(self.tables, *self._rounds[0].as_args())
        grade = self._first["interpolation_grade"]
        surplus = (SURPLUS_DIMS, self._first["lookup_surplus"])
        self._served = Tables.from_dataset(self._ds.assign(lookup_surplus=surplus), _BEING_BUILT)
        cells = np.argwhere(is_rechecked(grade))
        self._rounds.append(_Points(*recheck_points(self.tables, cells)))
        self._plan()

    def pending(self) -> list[int]:
        """The chunks planned since the last call (all of them at the first).

        Returns
        -------
        list of int
            Their numbers, for :meth:`task` and :meth:`record`.
        """
        new = list(range(self._handed, len(self.chunks)))
        self._handed = len(self.chunks)
        return new

    def task(self, chunk: int) -> tuple[Any, tuple, dict]:
        """The joblib task (``delayed``) that solves the points of chunk ``chunk``."""
        from joblib import delayed

        rnd, c = self.chunks[chunk]
        return delayed(_solve_points)(chunk, {a: self._rounds[rnd].points[a][c] for a in AXES})

    def record(self, chunk: int, solved: dict[str, np.ndarray]) -> int:
        """Keep the solves of chunk ``chunk`` (after the last midpoint's, the re-check's
        chunks are planned: :meth:`pending`); return its number of points."""
        if chunk not in self._missing:
            msg = f"chunk {chunk} of the cell check is not awaited (recorded already, or unknown)"
            raise ValueError(msg)
        rnd, c = self.chunks[chunk]
        for name, v in solved.items():
            self._rounds[rnd].solved[name][c] = v
        self._missing.discard(chunk)
        if not self._missing and len(self._rounds) == 1:
            self._recheck()
        return int(c.size)

    @property
    def complete(self) -> bool:
        """Every chunk of both rounds solved."""
        return len(self._rounds) == 2 and not self._missing

    def results(self) -> dict[str, np.ndarray]:
        """``lookup_grade`` (:func:`regrade_cells`), ``interpolation_grade`` and
        ``lookup_surplus`` (:func:`grade_cells`)."""
        if not self.complete or self._served is None:
            msg = "the cell check is not complete: record every chunk first"
            raise RuntimeError(msg)
        first = self._first["interpolation_grade"]
        grade = regrade_cells(self._served, first, *self._rounds[1].as_args())
        return {"lookup_grade": grade, **self._first}


def check_cells(ds: Any, *, progress: bool = True) -> dict[str, np.ndarray]:
    """Check the lookup in every landed-side cell a lookup reads.

    Solves each cell's check points (:func:`cell_midpoints`), and the re-check points
    of the cells they grade rough (:func:`recheck_points`), directly, in parallel under
    the joblib configuration in force, and grades the cells (:func:`grade_cells`,
    :func:`regrade_cells`). The build runs the same :class:`CellCheck` alongside the
    solving of the grid cells.

    Parameters
    ----------
    ds : xarray.Dataset
        The table, without the check's variables.
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    dict of str to ndarray
        ``lookup_grade``, ``interpolation_grade`` and ``lookup_surplus``
        (:meth:`CellCheck.results`).
    """
    from joblib import Parallel
    from tqdm.auto import tqdm

    check = CellCheck(ds)
    runner = Parallel(return_as="generator_unordered", batch_size=1)
    bar = tqdm(
        total=check.size, unit="point", unit_scale=True, desc="checking", disable=not progress
    )
    with bar:
        while todo := check.pending():
            for i, res in runner(check.task(i) for i in todo):
                bar.update(check.record(i, res))
                bar.total = check.size
    return check.results()


#: A name for messages about the table being checked.
_BEING_BUILT = Path("table being built")


#: Points per joblib task of the cell check.
CHECK_POINTS: int = 16384
