"""Runtime access to the chart database: open, look up, invert.

:func:`open_tables` reads a table built by ``python -m build_tables`` (the shipped
``data/airbag_tables.h5`` by default) into memory. :meth:`Tables.lookup` interpolates
N, sigma, T1 and residual energy at any (Q, R, S, k, burst_psi) inside the grid, across
every axis (S included).

The bounce line is a true discontinuity: a load that nearly stops above the ground and
re-accelerates lands at sigma of about 0.15-0.2 on one side of it and comes to rest and
rebounds on the other, and the useful bags lie right against it. So the lookup does not
interpolate across it. The build finds, on every (R, S, k, burst) line of the lookup
side (S on its own nodes, :attr:`.grid.Grid.line_s`), the
orifice parameter ``Q_bounce`` of the line (the smallest Q that lands in one stroke;
smaller orifices rebound, checked on every line of the default grid), and tabulates the
landed side on its own grid ``xi = log(Q/Q_bounce) / log(Q_max/Q_bounce)`` in [0, 1]
(nodes clustered at the line). A query interpolates ``log Q_bounce`` at its (R, S, k,
burst), which places it on the landed side (``xi >= 0``: values interpolated) or beyond
the line (``Source.BOUNCES``: NaN, or solved directly with ``direct=True``). Lines with
no landing at all (a patch that never bursts) are NaN and flag their neighbourhood.

Interpolation is 4-point (cubic Lagrange) along each axis in the axis's own coordinate
(xi, log R, log S, k and burst; on the landed side k in the stretched coordinate of
:func:`.coords.k_stretch`), of log(N + 1), sigma^2, log(T1) and residual energy; a
stencil that touches an unusable cell shifts along that axis or falls back to 2 points
(``Source.LINEAR``). Where the stencil mixes lines with a bounce line and lines on which
every orifice lands, the landed side is read line by line, each line at the point's own
orifice (:func:`.per_line._per_line`).

:meth:`Tables.invert` and the other inversions find the orifice and height parameters
that meet design targets: first on the table, then polished by direct solves.
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ..core.limits import LOOKUP_TOLERANCE, USEFUL
from ..core.report import plain
from ..core.validation import DOMAIN, broadcast_inputs
from ..solver import Status, solve_many
from .coords import (
    LOOKUP_VARS,
    axis_coordinate,
    k_map_of,
    xi_of,
)
from .grid import AXES, Grid
from .interpolation import (
    _BOUNCES,
    _CHUNK,
    _INVALID,
    _ROUGH,
    _SOLVED,
    Source,
    _pipeline_parallel,
    _pipeline_range,
    is_rechecked,
    is_rough,
)
from .location import default_table
from .packed import cached_pack, pack, pack_items
from .schema import (
    GRADE_UNCHECKED,
    LOOKUP_LAYOUT,
    TableError,
    open_lookup_arrays,
)

if TYPE_CHECKING:  # the inversions import scipy.optimize: loaded on first use
    from .inversion import Candidate, Inversion


@dataclass(frozen=True)
class Lookup:
    """Result of :meth:`Tables.lookup`; arrays of the broadcast query shape.

    Attributes
    ----------
    N : ndarray
        Peak retardation [g].
    sigma : ndarray
        Ground-impact speed ratio [-].
    T1 : ndarray
        Compression time ratio [-].
    residual_energy : ndarray
        Residual gas energy over descent kinetic energy [-].
    source : ndarray of int8
        :class:`Source` codes; NaN values go with ``Source.INVALID`` and
        ``Source.BOUNCES``.
    """

    N: np.ndarray
    sigma: np.ndarray
    T1: np.ndarray
    residual_energy: np.ndarray
    source: np.ndarray

    @property
    def valid(self) -> np.ndarray:
        """True where the values are numbers (interpolated or solved)."""
        return self.source <= _SOLVED  # plain int codes (interpolation._SOLVED)

    @property
    def useful(self) -> np.ndarray:
        """True where the bag lies in the study's useful region (:mod:`.limits`)."""
        return self.valid & USEFUL.contains(self.N, self.sigma, self.T1)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON types: numbers for one point, nested lists for arrays (NaN as
        None); ``source`` by name, with ``valid`` and ``useful``."""
        names = np.vectorize(lambda c: Source(int(c)).name, otypes=[object])
        out = {name: plain(getattr(self, name)) for name in LOOKUP_VARS}
        out["source"] = plain(names(self.source))
        out["valid"] = plain(self.valid)
        out["useful"] = plain(self.useful)
        return out


class Stages(NamedTuple):
    """The packed table as the compiled lookup reads it.

    Each stage is ``(values, ok, nodes)``: float32 values with NaN in unusable cells,
    their usable mask, and the node coordinates along each of five axes.
    """

    burst_threshold: tuple
    bounce_line: tuple
    landed: tuple
    grade: np.ndarray
    b_max: float
    log_q_max: float
    log_sk: np.ndarray


class Tables:
    """An opened chart database (see :func:`open_tables`).

    Attributes
    ----------
    dataset : xarray.Dataset
        The whole table as stored, for slicing by hand (read on first use).
    attrs : dict
        Its global attributes (provenance, grid, solver, fingerprint).
    grid : Grid
        Its grid.
    path : Path
        The file it was read from.
    """

    def __init__(
        self,
        packed: Mapping[str, np.ndarray],
        attrs: Mapping[str, Any],
        path: Path,
        dataset: Any = None,
    ) -> None:
        self.path = path
        self.attrs = dict(attrs)
        self._dataset = dataset
        self.grid = Grid.from_json(self.attrs["grid_spec"])
        R_nodes, S_nodes, k_nodes = (
            np.ascontiguousarray(axis_coordinate(self.grid, a, x))
            for a, x in (
                ("R", self.grid.axis("R").array),
                ("S", self.grid.line_s),
                ("k", self.grid.line_k),
            )
        )
        eta_nodes = np.ascontiguousarray(self.grid.eta)
        xi_nodes = np.asarray(self.grid.xi, dtype=np.float64)
        dummy = np.zeros(1)
        # the stages as the compiled pipeline takes them (.packed): (values[..., q],
        # usable cells, axis nodes) of the burst threshold over (R, S_line, k), the
        # bounce line over (R, S_line, k, eta) and the landed side over (xi, R, S_line,
        # k, eta); the lines' own bounce lines and the xi nodes' stencils (the per-line
        # read of mixed stencils); the cell check's grades and surplus
        self._bt = (packed["bt"], packed["bt_ok"], (dummy, R_nodes, S_nodes, k_nodes, dummy))
        self._qb = (packed["qb"], packed["qb_ok"], (dummy, R_nodes, S_nodes, k_nodes, eta_nodes))
        self._lines = tuple(packed[n] for n in ("lines_lqb", "mixed", "xi_index", "xi_weights"))
        self._land = (
            packed["land"], packed["land_ok"], (xi_nodes, R_nodes, S_nodes, k_nodes, eta_nodes)
        )  # fmt: skip
        self._grade, self._plain_grade = packed["grade"], packed["plain_grade"]
        self._surplus = packed["surplus"]
        self._b_max = self.grid.axis("burst_psi").values[-1]
        self._log_sk = np.array([self.grid.axis(a).scale == "log" for a in ("S", "k")])
        self._k_map = k_map_of(self.grid)
        self._log_q_max = math.log(self.grid.axis("Q").values[-1])
        self._log_q_span = np.array([math.log(self.grid.axis("Q").values[0]), self._log_q_max])
        # per axis, what a one-point lookup checks and how it maps the value (the domain,
        # the table's range, log or not), worked out once: measured in one process, a
        # one-point table-only call 51.8-56.9 -> 41.5 us with the 0-d views below
        self._scalar_axes = tuple(
            (*DOMAIN[a.name], a.values[0], a.values[-1], a.scale == "log") for a in self.grid.axes
        )

    @classmethod
    def from_dataset(cls, dataset: Any, path: Path) -> Tables:
        """Tables over an ``xarray.Dataset`` in memory (a table being built).

        Parameters
        ----------
        dataset : xarray.Dataset
            With the variables of :data:`.schema.LOOKUP_LAYOUT` (the cell check's,
            ``lookup_grade``, ``interpolation_grade`` and ``lookup_surplus``, may be
            missing: every cell is then unchecked, and not corrected) and the table's
            attributes.
        path : Path
            A name for messages.

        Returns
        -------
        Tables
        """
        arrays = {name: dataset[name].values for name in LOOKUP_LAYOUT if name in dataset}
        grid = Grid.from_json(dataset.attrs["grid_spec"])
        return cls(pack(arrays, grid), dataset.attrs, path, dataset=dataset)

    @property
    def dataset(self) -> Any:
        """The whole table as an ``xarray.Dataset`` (read from the file on first use)."""
        if self._dataset is None:
            import xarray as xr

            with xr.open_dataset(self.path, engine="h5netcdf", phony_dims="sort") as ds:
                self._dataset = ds.load()
        return self._dataset

    @property
    def lookup_check(self) -> dict[str, Any]:
        """What the build's cell check found.

        Returns
        -------
        dict
            ``checked``: landed-side cells checked at their midpoints (and faces);
            ``rechecked``: those the interpolation alone is rough in (graded above half
            the tolerance), checked again with the surplus added; ``rough``: those a
            lookup solves directly (still graded above half the tolerance);
            ``cells``: all landed-side cells; ``tolerance``: the lookup tolerance (N
            relative, sigma and T1 absolute) [-].
        """
        return {
            "cells": int(self._grade.size),
            "checked": int(np.count_nonzero(self._grade != GRADE_UNCHECKED)),
            "rechecked": int(np.count_nonzero(is_rechecked(self._plain_grade))),
            "rough": int(np.count_nonzero(is_rough(self._grade))),
            "tolerance": dict(LOOKUP_TOLERANCE),
        }

    @property
    def stages(self) -> Stages:
        """The packed interpolation stages (for the build's cell check)."""
        return Stages(
            self._bt, self._qb, self._land, self._grade, self._b_max, self._log_q_max,
            self._log_sk,
        )  # fmt: skip

    @property
    def fingerprint(self) -> str | None:
        """Fingerprint of the code that built the table (None for a table before them)."""
        value = self.attrs.get("fingerprint")
        return None if value is None else str(value)

    @property
    def cell_shape(self) -> tuple[int, ...]:
        """Cells of the landed-side table along (xi, R, S_line, k, eta); an axis of one node is
        one cell."""
        return self._grade.shape

    def __repr__(self) -> str:
        ranges = ", ".join(f"{a.name} {a.values[0]:g}..{a.values[-1]:g}" for a in self.grid.axes)
        return f"<Tables {self.path.name}: {self.grid.size} cells, {ranges}>"

    def range(self, name: str) -> tuple[float, float]:
        """Lowest and highest tabulated value of an axis."""
        a = self.grid.axis(name)
        return a.values[0], a.values[-1]

    def inside(self, arrays: Mapping[str, np.ndarray]) -> np.ndarray:
        """True where the points ``arrays`` (Q, R, S, k, burst_psi) lie inside the grid."""
        inside = np.ones(np.shape(arrays["Q"]), dtype=bool)
        for a in self.grid.axes:
            lo, hi = a.values[0], a.values[-1]
            tol = 1e-9 * max(abs(lo), abs(hi), 1.0)
            inside &= (arrays[a.name] >= lo - tol) & (arrays[a.name] <= hi + tol)
        return inside

    def _raise_outside(self, arrays: dict[str, np.ndarray]) -> None:
        for a in self.grid.axes:
            x = arrays[a.name]
            lo, hi = a.values[0], a.values[-1]
            tol = 1e-9 * max(abs(lo), abs(hi), 1.0)
            bad = (x < lo - tol) | (x > hi + tol)
            if np.any(bad):
                value = float(np.asarray(x)[bad].flat[0])
                msg = (
                    f"`{a.name}` = {value:g} is outside the table's range {lo:g} to {hi:g}; "
                    "pass direct=True (airbag lookup --direct) to solve such points "
                    "directly, or build a table that covers it "
                    "(python -m build_tables --grid FILE)"
                )
                raise ValueError(msg)

    def lookup(
        self,
        Q: Any,
        R: Any,
        S: Any,
        k: Any = 0.0,
        burst_psi: Any = 0.0,
        *,
        direct: bool = False,
        refine: bool = True,
    ) -> Lookup:
        """Interpolate N, sigma, T1 and residual energy at the given bags.

        Every landed-side cell a lookup reads (a corner where the load lands in one
        stroke) was checked at build time against a direct solve at its midpoint, and
        where the interpolation alone errs there by more than half the lookup tolerance
        (:data:`.limits.LOOKUP_TOLERANCE`), at two more points and its k faces, with the
        check's correction added (:mod:`.check`). Points in the cells still above half
        the tolerance, or where a check point does not land in one stroke, are solved
        directly (``Source.SOLVED``); ``refine=False`` returns their interpolated values
        as ``Source.ROUGH`` instead. Points just beyond the table's bounce line
        (:data:`BEYOND_LINE_SOLVED`) are solved too, and keep ``Source.BOUNCES`` where
        the load does not land in one stroke (``refine=False`` flags them unsolved).

        Parameters
        ----------
        Q, R, S : array_like
            Orifice, height and loading parameters [-]; they broadcast.
        k : array_like, optional
            Linear fabric stretch [-].
        burst_psi : array_like, optional
            Patch burst pressure, gauge [psi].
        direct : bool, optional
            Solve directly the points outside the table and those whose
            neighbourhood bounced or never landed, instead of raising or returning
            NaN.
        refine : bool, optional
            Solve directly the points in cells whose checked error is above half the
            tolerance (the default). ``False`` keeps the lookup table-only: faster,
            but its 99th percentile error over useful bags is larger (measured on
            2,000: 0.78 % against 0.25 % in N, 0.015 against 0.0016 in sigma;
            docs/measurements.md, "Lookup accuracy and speed").

        Returns
        -------
        Lookup

        Raises
        ------
        ValueError
            For non-finite or out-of-domain values, shapes that do not broadcast, or
            (unless ``direct``) a point outside the table, naming the axis, the value
            and the table's range.

        Examples
        --------
        RAE drop 1 (Browning Table 1; a direct solve gives N = 7.513, sigma = 0.233):

        >>> t = open_tables()
        >>> r = t.lookup(1.38, 0.179, 22.2)
        >>> round(float(r.N), 3), round(float(r.sigma), 4), Source(int(r.source)).name
        (7.513, 0.2333, 'CUBIC')
        """
        if not direct and all(isinstance(x, (int, float)) for x in (Q, R, S, k, burst_psi)):
            fast = self._lookup_scalar(Q, R, S, k, burst_psi, refine=refine)
            if fast is not None:
                return fast
        arrays = broadcast_inputs(
            {"Q": Q, "R": R, "S": S, "k": k, "burst_psi": burst_psi}, domains=DOMAIN
        )
        shape = arrays["Q"].shape
        inside = self.inside(arrays)
        if not direct and not inside.all():
            self._raise_outside(arrays)
        flat = {n: a.ravel() for n, a in arrays.items()}
        inside_f = inside.ravel()
        n = inside_f.size
        every = bool(inside_f.all())
        idx = slice(None) if every else np.flatnonzero(inside_f)
        U = np.empty((n if every else idx.size, 5))
        for j, name in enumerate(AXES):
            lo, hi = self.range(name)
            U[:, j] = axis_coordinate(self.grid, name, np.clip(flat[name][idx], lo, hi))
        lqb = np.empty(U.shape[0])
        if every:  # the usual case: no copies
            out, source = self._interpolate(U, parallel=True, log_qb=lqb, skip_rough=refine)
        else:
            out = np.full((n, len(LOOKUP_VARS)), np.nan)
            source = np.full(n, Source.INVALID, dtype=np.int8)
            if U.shape[0]:
                out[idx], source[idx] = self._interpolate(
                    U, parallel=True, log_qb=lqb, skip_rough=refine
                )
        near = _near_beyond(source, lqb, U[:, 0], self._log_q_max, idx) if refine else None
        _solve_flagged(flat, out, source, refine=refine, direct=direct, near=near)
        return Lookup(
            *(out[:, j].reshape(shape) for j in range(len(LOOKUP_VARS))),
            source=source.reshape(shape),
        )

    def _interpolate(
        self,
        U: np.ndarray,
        parallel: bool,
        log_qb: np.ndarray | None = None,
        skip_rough: bool = False,
        span_given: bool = False,
        per_line: bool = True,
    ) -> tuple[np.ndarray, np.ndarray]:
        """All stages at transformed points ``U`` (n, 5): log Q, log R, log S, k, burst.

        ``skip_rough`` leaves the points in rough cells NaN (``Source.ROUGH``), for a
        caller that solves them. With ``span_given`` the first column is the fraction
        of each line's landed span inside the table instead of log Q
        (:func:`.interpolation._pipeline_range`; ``log_qb`` receives each point's
        bounce line). ``per_line=False`` reads every point in the common xi of its
        interpolated bounce line, also where the stencil mixes kinds of line
        (:func:`.per_line._per_line`).
        """
        n = U.shape[0]
        out = np.empty((n, len(LOOKUP_VARS)))
        source = np.empty(n, dtype=np.int8)
        log_qb = np.empty(n) if log_qb is None else log_qb
        span = self._log_q_span
        rest = (self._b_max, span, self._log_sk, self._k_map, span_given, U, out, source, log_qb)
        # the plane reads the interpolation alone (no surplus), graded as such
        grade = self._plain_grade if span_given else self._grade
        if parallel and n >= 2 * _CHUNK:
            flat = [x for v, ok, nodes in (self._bt, self._qb, self._land) for x in (v, ok, *nodes)]
            _pipeline_parallel(
                *flat, grade, self._surplus, *self._lines, skip_rough, per_line, *rest
            )
        else:
            stages = (self._bt, self._qb, self._land, grade, self._surplus, self._lines)
            _pipeline_range(*stages, skip_rough, per_line, *rest, 0, n)
        return out, source

    def _lookup_scalar(self, *values: float, refine: bool) -> Lookup | None:
        """One point from Python floats, without array overhead; None to take the long way."""
        U = np.empty((1, 5))
        for j, (axis, x) in enumerate(zip(self._scalar_axes, values, strict=True)):
            low, low_open, lo, hi, log = axis
            x = float(x)
            if not (math.isfinite(x) and (x > low if low_open else x >= low)):
                return None  # the array path raises the standard message
            if not (lo <= x <= hi):
                return None
            U[0, j] = math.log(x) if log else x
        lqb = np.empty(1)
        o, src = self._interpolate(U, parallel=False, log_qb=lqb, skip_rough=refine)
        if refine:
            code = int(src[0])
            if code == _ROUGH:
                return None  # solved by the array path
            if code == _BOUNCES:  # just beyond the table's bounce line: the array path
                # solves it (plain floats: no array overhead here; NaN, no line: not near)
                lq = float(lqb[0])
                if lq < self._log_q_max:
                    xi = xi_of.py_func(float(U[0, 0]), lq, self._log_q_max)
                    if -BEYOND_LINE_SOLVED <= xi < 0.0:
                        return None
        # 0-d views of the fresh result (np.asarray of each scalar took twice as long)
        return Lookup(*map(o[0].__getitem__, _ZERO_D), source=src[0, ...])

    def bounce_line(self, R: Any, S: Any, k: Any = 0.0, burst_psi: Any = 0.0) -> np.ndarray:
        """Orifice parameter of the bounce line, interpolated from the table.

        Parameters
        ----------
        R, S : array_like
            Height and loading parameters [-]; they broadcast.
        k : array_like, optional
            Linear fabric stretch [-].
        burst_psi : array_like, optional
            Patch burst pressure, gauge [psi].

        Returns
        -------
        ndarray
            Smallest Q that lands in one stroke (smaller orifices rebound first) [-];
            the table's smallest Q when all of its orifices land, NaN where none does
            (e.g. a patch that never bursts). Between lines on which every orifice
            lands and lines with a bounce line it may fall below the table's smallest
            Q: every orifice of the table lands there.

        Notes
        -----
        Measured against the solver's own bisection on the lines of 2,976 random
        useful bags: median 2.3e-4 in log Q, but more than 0.02 on 8.6 % of them and
        0.18 at the 99th percentile; the 8 largest looked at all had S < 2, next to
        lines with no bounce line inside the table (README, "Known limitations"). The
        lookup reads the landed side through this same line, consistently with its
        nodes.
        """
        q_max = self.range("Q")[1]
        arrays = broadcast_inputs(
            {"Q": q_max, "R": R, "S": S, "k": k, "burst_psi": burst_psi}, domains=DOMAIN
        )
        if not self.inside(arrays).all():
            self._raise_outside(arrays)
        U = np.stack([axis_coordinate(self.grid, a, arrays[a].ravel()) for a in AXES], axis=-1)
        log_qb = np.empty(U.shape[0])
        self._interpolate(np.ascontiguousarray(U), parallel=True, log_qb=log_qb)
        return np.exp(log_qb).reshape(arrays["Q"].shape)

    def invert(
        self, S: float, N: float, sigma: float, k: float = 0.0, burst_psi: float = 0.0
    ) -> Inversion:
        """:func:`.inversion.invert` on this table."""
        from . import inversion

        return inversion.invert(self, S, N, sigma, k, burst_psi)

    def orifice_for(
        self, R: float, N: float, S: float, k: float = 0.0, burst_psi: float = 0.0
    ) -> list[Candidate]:
        """:func:`.inversion.orifice_for` on this table."""
        from . import inversion

        return inversion.orifice_for(self, R, N, S, k, burst_psi)

    def height_for(
        self, Q: float, N: float, S: float, k: float = 0.0, burst_psi: float = 0.0
    ) -> list[Candidate]:
        """:func:`.inversion.height_for` on this table."""
        from . import inversion

        return inversion.height_for(self, Q, N, S, k, burst_psi)

    def shortest_bag(
        self,
        S: float,
        N_max: float,
        sigma_max: float,
        k: float = 0.0,
        burst_psi: float = 0.0,
        T1_max: float | None = None,
    ) -> Candidate:
        """:func:`.inversion.shortest_bag` on this table."""
        from . import inversion

        return inversion.shortest_bag(self, S, N_max, sigma_max, k, burst_psi, T1_max)


#: Keys of the 0-d view of each looked-up quantity in a one-point result row.
_ZERO_D: tuple[tuple[int, Any], ...] = tuple((j, Ellipsis) for j in range(len(LOOKUP_VARS)))


#: How far beyond the table's interpolated bounce line, in the landed-side coordinate xi
#: (the line at 0, the table's largest orifice at 1), the default lookup solves a bag
#: directly instead of flagging it ``Source.BOUNCES``: the table's line is an
#: interpolation, and bags just past it may land. Measured on 4,000 random useful bags:
#: 27 that land in one stroke were flagged, 18 of them at xi -0.064 to 0 (9 on lines
#: without a bounce line in the table); within 0.05, 16 of the 27 are answered for 0.4 %
#: more solves (1.4 % of random points over the whole table; docs/measurements.md).
BEYOND_LINE_SOLVED: float = 0.05


def _near_beyond(
    source: np.ndarray, log_qb: np.ndarray, log_q: np.ndarray, log_q_max: float, idx: Any
) -> np.ndarray:
    """Points flagged ``Source.BOUNCES`` within :data:`BEYOND_LINE_SOLVED` in xi of the
    table's bounce line: ``source[idx]`` are the interpolated points, ``log_qb`` the
    line's log Q at each of them and ``log_q`` theirs (a mask over all of ``source``)."""
    near = np.zeros(source.size, dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore"):
        xi = xi_of.py_func(log_q, log_qb, log_q_max)  # the formula, uncompiled, on arrays
        near[idx] = (source[idx] == _BOUNCES) & (xi < 0.0) & (xi >= -BEYOND_LINE_SOLVED)
    return near


def _solve_flagged(
    flat: Mapping[str, np.ndarray],
    out: np.ndarray,
    source: np.ndarray,
    *,
    refine: bool,
    direct: bool,
    near: np.ndarray | None = None,
) -> None:
    """Solve, in place, the points in rough cells and those just beyond the table's
    bounce line (``near``, :data:`BEYOND_LINE_SOLVED`) with ``refine``, and, with
    ``direct``, the flagged or outside ones. A point beyond the line that does not land
    in one stroke stays ``Source.BOUNCES``."""
    n = source.size
    rough = (source == _ROUGH) if refine else np.zeros(n, dtype=bool)
    rough_or_near = (rough | near) if refine and near is not None else rough
    need = np.flatnonzero(rough_or_near | (source >= _INVALID) if direct else rough_or_near)
    if not need.size:
        return
    sol = solve_many(*(flat[name][need] for name in AXES), parallel=need.size >= 256)
    # a rough point may rebound when solved: it is then beyond the bounce line, as the
    # table would say elsewhere (unless ``direct`` asks for any landing)
    keep = sol.success if direct else sol.status == Status.LANDED
    for j, name in enumerate(LOOKUP_VARS):
        out[need, j] = np.where(keep, getattr(sol, name), np.nan)
    failed = np.where(sol.bounces > 0, _BOUNCES, _INVALID)
    source[need] = np.where(keep, _SOLVED, np.where(rough[need], failed, source[need]))


def default_tables() -> Tables:
    """The default table, opened once per process and file version.

    The workflows (:func:`airbag_tables.design` and the studies) use it when no table
    is passed, so that repeated calls do not read and pack the file again; a rebuilt
    file (another modification time or size) is opened afresh.

    Returns
    -------
    Tables
    """
    _, path = default_table()
    try:
        st = path.stat()
    except OSError:
        return open_tables()  # raises the standard message
    return _open_cached(str(path), st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=1)
def _open_cached(path: str, mtime_ns: int, size: int) -> Tables:
    return open_tables(path)


def open_tables(path: str | Path | None = None) -> Tables:
    """Open a chart database.

    Reads only what a lookup and the inversions need (:data:`.schema.LOOKUP_LAYOUT`),
    checked against the schema; :attr:`Tables.dataset` reads the rest on first use.

    Parameters
    ----------
    path : str or Path, optional
        An HDF5 table written by ``python -m build_tables``. When omitted, the default
        table, searched in the order :mod:`airbag_tables.table.location` documents: the file
        named by ``$AIRBAG_TABLES_FILE``, the default build output, the packaged copy.

    Returns
    -------
    Tables

    Raises
    ------
    TableError
        A missing, truncated or foreign file, one lacking a variable, dimension or
        attribute the lookup reads, or one of another schema version; the message says
        what is wrong and how to rebuild it.
    """
    if path is None:
        where, p = default_table()
        if not p.is_file():
            msg = (
                f"the default table ({where}) {str(p)!r} does not exist; build it with: "
                "python -m build_tables"
            )
            raise TableError(msg)
    else:
        p = Path(path)

    @contextlib.contextmanager
    def read() -> Iterator[tuple[Iterator[tuple[str, np.ndarray]], dict[str, Any]]]:
        with open_lookup_arrays(p) as (arrays, attrs):  # the landed side chunk by chunk
            yield pack_items(arrays, Grid.from_json(attrs["grid_spec"])), attrs

    # mapped from the per-user cache when it holds this file's packed arrays, else
    # packed into it (or a temporary file) one array at a time and mapped (.packed)
    return Tables(*cached_pack(p, read), p)
