"""The grid of the chart database: its axes, the default and quick grids, custom grids.

This module is the one place where the tabulated grid is defined. A grid is five
sorted axes, ``Q``, ``R``, ``S`` (log-spaced: the physics is multiplicative in them),
``k`` and ``burst_psi`` (linear). Each axis also says the coordinate in which lookups
interpolate along it (``log`` or ``linear``).

A custom grid is a TOML file with one table per axis, either an explicit list or a
range::

    [Q]
    start = 0.1
    stop = 4.0
    num = 30
    scale = "log"       # or "linear"; the default is log for Q, R, S

    [k]
    values = [0.0, 0.25]

    [xi]                # the lookup table's landed-side orifice coordinate
    num = 37
    power = 2.0         # nodes (j / (num - 1))^power, clustered at the bounce line

    [eta]               # the lookup table's burst coordinate, nodes in [0, 1]
    num = 11            # (or `values`; left out: the burst axis over its largest value)

    [S_line]            # the lookup table's loading nodes (left out: the S axis)
    refine_below = 4.5  # the S axis and the midpoints of its intervals up to S = 4.5
                        # (or `values`, from the S axis's first value to its last)

    [k_line]            # the lookup table's fabric nodes (left out: the k axis)
    num = 6             # evenly spaced over the k axis's range
                        # (or `values`, from the k axis's first value to its last)

Axes left out of the file take the default grid's values (a file that gives ``S`` but
not ``S_line`` gets the default refinement of its own S axis, and one that gives ``k``
but not ``k_line`` the default number of nodes over its own k range).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..core.validation import DOMAIN

#: Axis names, in the order of the table's dimensions.
AXES: tuple[str, ...] = ("Q", "R", "S", "k", "burst_psi")

_DEFAULT_SCALE = {"Q": "log", "R": "log", "S": "log", "k": "linear", "burst_psi": "linear"}

#: Default grid. Ranges from the issue (the study's charts lie well inside); the
#: number of points per axis was chosen from the measured interpolation error against
#: direct solves (``benchmarks/axis_resolution.py``).
DEFAULT_SPEC: dict[str, dict[str, Any]] = {
    "Q": {"start": 0.05, "stop": 4.0, "num": 37, "scale": "log"},
    "R": {"start": 0.03, "stop": 0.6, "num": 29, "scale": "log"},
    "S": {"start": 1.5, "stop": 40.0, "num": 25, "scale": "log"},
    "k": {"start": 0.0, "stop": 0.5, "num": 5, "scale": "linear"},
    "burst_psi": {"start": 0.0, "stop": 10.0, "num": 7, "scale": "linear"},
    # lookup table: nodes xi = (j / (num - 1))^power, clustered at the bounce line
    "xi": {"num": 37, "power": 2.0},
    # lookup table: burst coordinate nodes; finer than the burst axis because the peak
    # retardation changes branch (peak at the burst, or later) along it
    "eta": {"num": 11},
    # lookup table: loading nodes, the S axis with its intervals halved below S = 4.5
    # (see _line_s_from_spec)
    "S_line": {"refine_below": 4.5},
    # lookup table: fabric nodes, finer than the k axis (see _line_k_from_spec)
    "k_line": {"num": 6},
}

#: A small grid over the same ranges, for quick runs and tests.
QUICK_SPEC: dict[str, dict[str, Any]] = {
    "Q": {"start": 0.05, "stop": 4.0, "num": 9, "scale": "log"},
    "R": {"start": 0.03, "stop": 0.6, "num": 7, "scale": "log"},
    "S": {"start": 1.5, "stop": 40.0, "num": 5, "scale": "log"},
    "k": {"start": 0.0, "stop": 0.5, "num": 2, "scale": "linear"},
    "burst_psi": {"start": 0.0, "stop": 10.0, "num": 2, "scale": "linear"},
    "xi": {"num": 9, "power": 2.0},
    "eta": {"num": 2},
    "S_line": {"refine_below": 0.0},
    "k_line": {"num": 2},
}


@dataclass(frozen=True)
class Axis:
    """One axis of the grid.

    Attributes
    ----------
    name : str
        One of :data:`AXES`.
    values : tuple of float
        Strictly increasing grid values (units of the quantity).
    scale : str
        ``"log"`` or ``"linear"``: the coordinate lookups interpolate in.
    """

    name: str
    values: tuple[float, ...]
    scale: str

    @property
    def array(self) -> np.ndarray:
        """The values as a float64 array."""
        return np.asarray(self.values, dtype=np.float64)


def _axis_from_spec(name: str, spec: Any) -> Axis:
    where = f"grid axis {name!r}"
    if not isinstance(spec, dict):
        msg = f"{where}: expected a table with `values` or `start`/`stop`/`num`, got {spec!r}"
        raise ValueError(msg)
    unknown = set(spec) - {"values", "start", "stop", "num", "scale"}
    if unknown:
        msg = f"{where}: unknown keys {sorted(unknown)}; allowed: values, start, stop, num, scale"
        raise ValueError(msg)
    scale = spec.get("scale", _DEFAULT_SCALE[name])
    if scale not in ("log", "linear"):
        msg = f"{where}: invalid scale {scale!r}; choose one of 'log', 'linear'"
        raise ValueError(msg)
    if "values" in spec:
        try:
            values = np.asarray(spec["values"], dtype=np.float64)
        except (TypeError, ValueError):
            msg = f"{where}: `values` must be a list of numbers, got {spec['values']!r}"
            raise ValueError(msg) from None
        if values.ndim != 1:
            msg = f"{where}: `values` must be a flat list, got {spec['values']!r}"
            raise ValueError(msg)
    else:
        missing = {"start", "stop", "num"} - set(spec)
        if missing:
            msg = f"{where}: give `values` or all of start, stop, num (missing {sorted(missing)})"
            raise ValueError(msg)
        num = _count(spec["num"], where, 1)
        start, stop = float(spec["start"]), float(spec["stop"])
        if scale == "log" and not (start > 0 and stop > 0):
            msg = f"{where}: a log axis needs start and stop > 0, got {start!r}, {stop!r}"
            raise ValueError(msg)
        values = _spaced(start, stop, num, scale)
    if values.size == 0:
        msg = f"{where}: the axis is empty"
        raise ValueError(msg)
    if not np.all(np.isfinite(values)):
        msg = f"{where}: values must be finite, got {values.tolist()}"
        raise ValueError(msg)
    if values.size > 1 and not np.all(np.diff(values) > 0):
        msg = (
            f"{where}: values must be strictly increasing (sorted, no duplicates), "
            f"got {values.tolist()}"
        )
        raise ValueError(msg)
    low, low_open = DOMAIN[name]
    if (values[0] <= low) if low_open else (values[0] < low):
        rel = ">" if low_open else ">="
        msg = f"{where}: values must be {rel} {low:g} (the model's domain), got {values[0]!r}"
        raise ValueError(msg)
    if scale == "log" and values[0] <= 0:
        msg = f"{where}: a log-scale axis needs values > 0, got {values[0]!r}"
        raise ValueError(msg)
    return Axis(name, tuple(float(v) for v in values), scale)


def _spaced(start: float, stop: float, num: int, scale: str) -> np.ndarray:
    """``num`` nodes from ``start`` to ``stop``, evenly spaced in the axis's ``scale``,
    rounded to 12 decimals."""
    values = np.geomspace(start, stop, num) if scale == "log" else np.linspace(start, stop, num)
    return np.round(values, 12)


def _count(num: Any, where: str, low: int) -> int:
    """``num`` of a grid axis's spec, checked: an integer >= ``low``."""
    if isinstance(num, bool) or not isinstance(num, int) or num < low:
        msg = f"{where}: `num` must be an integer >= {low}, got {num!r}"
        raise ValueError(msg)
    return num


def _one_key(spec: Any, key: str, where: str) -> None:
    """Check that a lookup-side axis's spec is a table with ``values`` or ``key`` alone."""
    if not isinstance(spec, dict) or set(spec) - {"values", key} or len(spec) != 1:
        msg = f"{where}: expected a table with `values` or `{key}`, got {spec!r}"
        raise ValueError(msg)


def _unit_nodes_from_spec(spec: Any, name: str = "xi") -> tuple[float, ...]:
    where = f"grid axis {name!r}"
    if not isinstance(spec, dict):
        msg = f"{where}: expected a table with `values` or `num` (and `power`), got {spec!r}"
        raise ValueError(msg)
    if "values" in spec:
        xi = np.asarray(spec["values"], dtype=np.float64)
    else:
        num, power = _count(spec.get("num"), where, 2), float(spec.get("power", 1.0))
        if not power > 0:
            msg = f"{where}: `power` must be > 0, got {power!r}"
            raise ValueError(msg)
        xi = np.round(np.linspace(0.0, 1.0, num) ** power, 12)
    if xi.ndim != 1 or xi.size < 2 or xi[0] != 0.0 or xi[-1] != 1.0 or np.any(np.diff(xi) <= 0):
        msg = f"{where}: values must increase strictly from 0 to 1, got {xi.tolist()}"
        raise ValueError(msg)
    return tuple(float(v) for v in xi)


def _line_s_from_spec(spec: Any, s_axis: Axis) -> tuple[float, ...] | None:
    """The lookup table's loading nodes from ``[S_line]``; None where they are the S axis.

    ``refine_below = x`` adds the midpoint (in the S axis's scale) of every interval of
    the S axis that ends at or below ``x``. Heavily loaded bags (small S) bottom on the
    ground, and there the bounce line rises steeply out of the table's smallest orifice
    from one S node to the next, so the table's own error in S is largest there: with
    the default grid's 25 S nodes, 58 % of random useful bags with 1.5 <= S < 2 are off
    by more than 0.5 % in N, table only, against 3 % at larger S. Halved below 4.5
    (8 more nodes), measured on 4,000 random useful bags (table only): N p99
    2.48 -> 1.29 %, sigma p99 0.056 -> 0.030; on 4,000 random landings with
    3 <= N <= 25 g: N p99 1.62 -> 1.23 %, sigma p99 0.0155 -> 0.0091. Halved further
    up, below 7 or 11 (3 and 6 more nodes): N p99 1.22 and 1.20 %, useful bags 1.30 %
    both, no gain; quartered below 2.3 (6 more): useful bags 1.29 -> 1.20 %, a fifth of
    those with S < 2 still off by more than 0.5 % (the error there converges at first
    order: a kink across the stencil, not resolution). The grid cubes keep the S axis:
    the lines cost a few solves each, the cubes' rebounding cells hundreds of steps
    (the whole S axis halved below 4.5, cubes included, built in 122 s instead of
    103 s)."""
    where = "grid axis 'S_line'"
    _one_key(spec, "refine_below", where)
    s = s_axis.array
    if "refine_below" in spec:
        top = spec["refine_below"]
        if isinstance(top, bool) or not isinstance(top, int | float) or not math.isfinite(top):
            msg = (
                f"{where}: `refine_below` must be a finite number, an S value (the S "
                f"axis's intervals ending at or below it are halved; none below its second "
                f"node, {float(s[min(1, s.size - 1)])!r}), got {top!r}"
            )
            raise ValueError(msg)
        ends = np.flatnonzero(s[1:] <= top)
        if ends.size == 0:
            return None
        a, b = s[ends], s[ends + 1]
        mids = np.sqrt(a * b) if s_axis.scale == "log" else 0.5 * (a + b)
        values = np.sort(np.concatenate([s, np.round(mids, 12)]))
    else:
        return _listed_nodes(spec["values"], s_axis, where)
    return tuple(float(v) for v in values)


def _line_k_from_spec(spec: Any, k_axis: Axis) -> tuple[float, ...] | None:
    """The lookup table's fabric nodes from ``[k_line]``; None where they are the k axis.

    ``num = n`` spaces ``n`` nodes evenly over the k axis's range (its own scale);
    ``values`` lists them, from the k axis's first value to its last. The landed side's
    error in N is largest along k (random useful bags off by more than 0.5 % in N, table
    only: put on their nearest k node, 61 % of them are inside it, against 6-31 % for
    the other axes), so its lines are on 6 k nodes where the grid cubes keep 5 (their
    rebounding cells cost hundreds of steps each; the lines a few solves). Measured on
    2,000 random useful bags (one sample), table only, the grid cubes' 5 k nodes -> 6
    -> 7 on the lookup side: N p99 0.777 -> 0.572 -> 0.547 % (max 2.32 -> 1.57 ->
    1.09 %), sigma p99 0.0149 -> 0.0128 -> 0.0128, T1 p99 0.0182 -> 0.0169 -> 0.0147;
    the default lookup solves 16.1 -> 12.4 -> 10.2 % of them. A full build took 97.6 ->
    112.1 -> 122.0 s: 7 is over the 2 minutes a build may take."""
    where = "grid axis 'k_line'"
    _one_key(spec, "num", where)
    k = k_axis.array
    if "num" in spec:
        num = _count(spec["num"], where, 1)
        if k.size < 2 or num <= k.size:  # no finer than the k axis: the k axis
            return None
        values = _spaced(k[0], k[-1], num, k_axis.scale)
        values[0], values[-1] = k[0], k[-1]
        if np.any(np.diff(values) <= 0):
            msg = f"{where}: {num} nodes over the k axis {k.tolist()} are not distinct"
            raise ValueError(msg)
    else:
        return _listed_nodes(spec["values"], k_axis, where)
    return tuple(float(v) for v in values)


def _listed_nodes(listed: Any, axis: Axis, where: str) -> tuple[float, ...] | None:
    """A lookup-side axis's ``values`` (``[S_line]``, ``[k_line]``): strictly increasing
    from ``axis``'s first value to its last; None where they are ``axis``'s own."""
    a = axis.array
    try:
        values = np.asarray(listed, dtype=np.float64)
    except (TypeError, ValueError):
        msg = f"{where}: `values` must be a list of numbers, got {listed!r}"
        raise ValueError(msg) from None
    if values.ndim == 1 and values.size == a.size and np.array_equal(values, a):
        return None  # the axis itself (a one-node axis included)
    if (
        values.ndim != 1
        or values.size < 2
        or not np.all(np.isfinite(values))
        or np.any(np.diff(values) <= 0)
        or values[0] != a[0]
        or values[-1] != a[-1]
    ):
        msg = (
            f"{where}: values must increase strictly from the {axis.name} axis's first value "
            f"{float(a[0])!r} to its last {float(a[-1])!r}, got {values.tolist()}"
        )
        raise ValueError(msg)
    return tuple(float(v) for v in values)


@dataclass(frozen=True)
class Grid:
    """The five axes of a chart database, and the landed-side axis of its lookup table.

    Attributes
    ----------
    axes : tuple of Axis
        In the order of :data:`AXES`.
    xi : tuple of float
        Nodes in ``[0, 1]`` of the lookup table's orifice coordinate
        ``xi = log(Q / Q_b) / log(Q_max / Q_b)``, ``Q_b`` the bounce line on each
        (R, S, k, burst) line: ``xi = 0`` is the bounce line, 1 the table's largest Q.
    eta_nodes : tuple of float or None
        Nodes in ``[0, 1]`` of the lookup table's burst coordinate (:attr:`eta`); None:
        the burst axis over its largest value.
    s_line_nodes : tuple of float or None
        The lookup table's loading nodes (:attr:`line_s`); None: the S axis.
    k_line_nodes : tuple of float or None
        The lookup table's fabric nodes (:attr:`line_k`); None: the k axis.
    """

    axes: tuple[Axis, ...]
    xi: tuple[float, ...] = ()
    eta_nodes: tuple[float, ...] | None = None
    s_line_nodes: tuple[float, ...] | None = None
    k_line_nodes: tuple[float, ...] | None = None

    @classmethod
    def from_spec(cls, spec: dict[str, Any], base: dict[str, Any] | None = None) -> Grid:
        """Build a grid from a specification (the TOML layout as a dict).

        Parameters
        ----------
        spec : dict
            Axis name to ``{"values": [...]}`` or ``{"start", "stop", "num"[, "scale"]}``.
        base : dict, optional
            Specification for the axes ``spec`` leaves out; the default grid's if None.

        Returns
        -------
        Grid

        Raises
        ------
        ValueError
            For an unknown axis, an empty, unsorted or duplicate-valued axis, or values
            outside the model's domain.
        """
        known = [*AXES, "xi", "eta", "S_line", "k_line"]
        unknown = set(spec) - set(known)
        if unknown:
            msg = f"unknown grid axes {sorted(unknown)}; the axes are {known}"
            raise ValueError(msg)
        merged = dict(DEFAULT_SPEC if base is None else base)
        merged.update(spec)
        axes = tuple(_axis_from_spec(name, merged[name]) for name in AXES)
        xi = _unit_nodes_from_spec(merged.get("xi", DEFAULT_SPEC["xi"]))
        eta = _unit_nodes_from_spec(merged["eta"], "eta") if "eta" in merged else None
        s_line = merged.get("S_line")
        if "S" in spec and "S_line" not in spec and isinstance(s_line, dict) and "values" in s_line:
            # the base's explicit nodes do not fit a file's own S axis: its refinement
            s_line = DEFAULT_SPEC["S_line"]
        s_nodes = None if s_line is None else _line_s_from_spec(s_line, axes[AXES.index("S")])
        k_line = merged.get("k_line")
        if "k" in spec and "k_line" not in spec:
            # a file's own k axis: the default number of nodes over it where it is evenly
            # spaced, else its own nodes (evenly spaced ones would drop them)
            k_axis = axes[AXES.index("k")].array
            steps = np.diff(k_axis)
            even = k_axis.size < 3 or np.allclose(steps, steps[0], rtol=1e-9, atol=0.0)
            k_line = DEFAULT_SPEC["k_line"] if even else None
        k_nodes = None if k_line is None else _line_k_from_spec(k_line, axes[AXES.index("k")])
        return cls(axes, xi, eta, s_nodes, k_nodes)

    @classmethod
    def from_toml(cls, path: str | Path) -> Grid:
        """Read a grid specification from a TOML file (see the module docstring)."""
        path = Path(path)
        try:
            with path.open("rb") as fh:
                spec = tomllib.load(fh)
        except FileNotFoundError:
            msg = f"grid file {str(path)!r} does not exist"
            raise ValueError(msg) from None
        except tomllib.TOMLDecodeError as exc:
            msg = f"grid file {str(path)!r} is not valid TOML: {exc}"
            raise ValueError(msg) from None
        return cls.from_spec(spec)

    @classmethod
    def from_json(cls, text: str) -> Grid:
        """Rebuild a grid from :meth:`to_json` (as stored in a table file).

        A grid is immutable, so a text parsed before gives the same grid: opening a
        table reads its grid in the file check, the packed cache's consistency check
        and :class:`.lookup.Tables` (0.26 ms a parse of the default grid's JSON).
        """
        return _grid_from_json(text)

    def axis(self, name: str) -> Axis:
        """The axis called ``name``."""
        return self.axes[AXES.index(name)]

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values on each axis."""
        return tuple(len(a.values) for a in self.axes)

    @property
    def size(self) -> int:
        """Number of cells."""
        return int(np.prod(self.shape))

    def to_json(self) -> str:
        """Canonical JSON of the explicit axis values and scales."""
        spec: dict[str, Any] = {
            a.name: {"values": list(a.values), "scale": a.scale} for a in self.axes
        }
        spec["xi"] = {"values": list(self.xi)}
        if self.eta_nodes is not None:
            spec["eta"] = {"values": list(self.eta_nodes)}
        # written out even where the nodes are the S axis's: read back, a spec without
        # them would take the default refinement
        spec["S_line"] = {"values": list(self.line_s)}
        spec["k_line"] = {"values": list(self.line_k)}
        return json.dumps(spec, sort_keys=True, separators=(",", ":"))

    @property
    def digest(self) -> str:
        """SHA-256 of :meth:`to_json`: two grids are equal when their digests are."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()

    @property
    def eta(self) -> np.ndarray:
        """Nodes of the lookup table's burst coordinate ``eta = burst / cap(b*)``.

        ``b*`` is the largest burst pressure that still bursts at that (R, S, k) and
        ``b_max`` the grid's largest burst pressure. By default the nodes are the burst
        axis over ``b_max``; a grid may set its own (the default grid does).
        """
        if self.eta_nodes is not None:
            return np.asarray(self.eta_nodes, dtype=np.float64)
        b = self.axis("burst_psi").array
        return b / b[-1] if b[-1] > 0 else np.zeros_like(b)

    @property
    def line_s(self) -> np.ndarray:
        """The lookup table's loading nodes: the S axis, refined where ``[S_line]`` says
        (the default grid's below S = 4.5). The burst threshold, the bounce line and the
        landed side are tabulated on them; the grid cubes on the S axis."""
        if self.s_line_nodes is not None:
            return np.asarray(self.s_line_nodes, dtype=np.float64)
        return self.axis("S").array

    @property
    def line_k(self) -> np.ndarray:
        """The lookup table's fabric nodes: the k axis, or its own where ``[k_line]`` says
        (the default grid's 6 over its 5). The burst threshold, the bounce line and the
        landed side are tabulated on them; the grid cubes on the k axis."""
        if self.k_line_nodes is not None:
            return np.asarray(self.k_line_nodes, dtype=np.float64)
        return self.axis("k").array

    @property
    def line_shape(self) -> tuple[int, ...]:
        """Shape of the (R, S_line, k_line, eta) lines of the lookup table along Q."""
        return (self.shape[1], len(self.line_s), len(self.line_k), len(self.eta))

    @property
    def n_lines(self) -> int:
        """Number of (R, S_line, k, eta) lines along Q."""
        return int(np.prod(self.line_shape))

    @property
    def n_built(self) -> int:
        """Cells a build solves: the grid's cells and the lookup cells, one per line and
        xi node."""
        return self.size + self.n_lines * len(self.xi)

    def line_points(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """R, S, k and ``eta * b_max`` (as burst_psi) of the lines ``start:stop``, C order."""
        idx = np.unravel_index(np.arange(start, stop), self.line_shape)
        b_max = self.axis("burst_psi").values[-1]
        nodes = [self.axis("R").array, self.line_s, self.line_k, self.eta * b_max]
        names = ("R", "S", "k", "burst_psi")
        return {n: v[i] for n, v, i in zip(names, nodes, idx, strict=True)}

    def cell_points(self, start: int, stop: int) -> dict[str, np.ndarray]:
        """Parameter values of the cells ``start:stop`` in C (row-major) order.

        Parameters
        ----------
        start, stop : int
            Range of flat cell indices.

        Returns
        -------
        dict
            Axis name to 1-D array of length ``stop - start``.
        """
        idx = np.unravel_index(np.arange(start, stop), self.shape)
        return {a.name: a.array[i] for a, i in zip(self.axes, idx, strict=True)}


@functools.lru_cache(maxsize=8)
def _grid_from_json(text: str) -> Grid:
    return Grid.from_spec(json.loads(text))


#: The default grid of the shipped table.
DEFAULT_GRID: Grid = Grid.from_spec(DEFAULT_SPEC)
#: The quick grid (``--quick``).
QUICK_GRID: Grid = Grid.from_spec(QUICK_SPEC)
