"""Spreadsheet exports of the chart database: CSV files or one xlsx workbook.

Two layouts, both with the units and provenance of the table:

* a tidy long table, one row per cell: Q, R, S, k, burst_psi, N, sigma, T1,
  residual_energy, status;
* chart-shaped tables, one per (S, k, burst_psi): rows Q, columns R, one block per
  quantity (N, sigma, T1, residual_energy), the study's chart layout.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import shutil
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.files import replaced_atomically
from ..core.glossary import variable_attrs
from ..solver import Status
from ..table.grid import AXES

if TYPE_CHECKING:
    from ..table.inversion import DesignTables
    from ..table.lookup import Tables

#: Quantities exported, in column order.
EXPORT_VARS: tuple[str, ...] = ("N", "sigma", "T1", "residual_energy")


def _subset(tables: Tables, k: float | None, burst_psi: float | None) -> Any:
    ds = tables.dataset[[*EXPORT_VARS, "status"]]
    for name, value in (("k", k), ("burst_psi", burst_psi)):
        if value is None:
            continue
        values = ds[name].values
        match = np.flatnonzero(np.isclose(values, value, rtol=0, atol=1e-9))
        if match.size == 0:
            msg = f"`{name}` = {value:g} is not a table value; choose one of {values.tolist()}"
            raise ValueError(msg)
        ds = ds.isel({name: match})
    return ds


def _provenance(tables: Tables) -> list[tuple[str, str]]:
    ds = tables.dataset
    rows = [("table", str(tables.path))]
    rows += [
        (k, str(ds.attrs.get(k, "")))
        for k in ("references", "package_version", "git_commit", "created", "grid_digest")
    ]
    rows.append(("status codes", json.dumps({s.name.lower(): s.value for s in Status})))
    for name in (*AXES, *EXPORT_VARS):
        a = variable_attrs(name)
        rows.append((f"{name} [{a['units']}]", a["long_name"]))
    return rows


def _long_rows(ds: Any):
    names = {s.value: s.name.lower() for s in Status}
    coords = np.meshgrid(*(ds[a].values for a in AXES), indexing="ij")
    cols = [c.ravel() for c in coords] + [ds[v].values.ravel() for v in EXPORT_VARS]
    status = ds["status"].values.ravel()
    for i in range(status.size):
        yield [f"{c[i]:.10g}" for c in cols] + [names[int(status[i])]]


def _chart_blocks(ds: Any, S: float, k: float, b: float) -> list[list[str]]:
    cell = ds.sel(S=S, k=k, burst_psi=b)
    R = ds["R"].values
    rows: list[list[str]] = []
    for name in EXPORT_VARS:
        units = variable_attrs(name)["units"]
        rows.append([f"{name} [{units}]  S = {S:.6g}, k = {k:g}, burst_psi = {b:g}"])
        rows.append(["Q \\ R", *(f"{r:.6g}" for r in R)])
        values = cell[name].transpose("Q", "R").values
        for q, line in zip(ds["Q"].values, values, strict=True):
            rows.append([f"{q:.6g}", *("" if not np.isfinite(v) else f"{v:.6g}" for v in line)])
        rows.append([])
    return rows


def _combos(ds: Any):
    for S in ds["S"].values:
        for k in ds["k"].values:
            for b in ds["burst_psi"].values:
                yield float(S), float(k), float(b)


def export_tables(
    tables: Tables,
    out: str | Path,
    *,
    fmt: str = "csv",
    k: float | None = None,
    burst_psi: float | None = None,
) -> list[Path]:
    """Write the table for spreadsheets.

    Parameters
    ----------
    tables : Tables
        An opened table.
    out : path
        Folder for ``csv`` (created), file for ``xlsx``.
    fmt : {"csv", "xlsx"}
        Output format.
    k, burst_psi : float, optional
        Export only this fabric stretch [-] / burst pressure [psi] (table values).

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ValueError
        For an unknown format or a ``k``/``burst_psi`` that is not a table value.
    """
    if fmt not in ("csv", "xlsx"):
        msg = f"invalid format {fmt!r}; choose one of 'csv', 'xlsx'"
        raise ValueError(msg)
    ds = _subset(tables, k, burst_psi)
    out = Path(out)
    header = [*AXES, *EXPORT_VARS, "status"]
    if fmt == "csv":
        out.mkdir(parents=True, exist_ok=True)
        written = []
        about = out / "about.csv"
        with about.open("w", newline="") as fh:
            csv.writer(fh).writerows([("field", "value"), *_provenance(tables)])
        written.append(about)
        long_path = out / "cells.csv"
        with long_path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(_long_rows(ds))
        written.append(long_path)
        for S, kk, b in _combos(ds):
            path = out / f"chart_S{S:.4g}_k{kk:g}_burst{b:g}.csv"
            with path.open("w", newline="") as fh:
                csv.writer(fh).writerows(_chart_blocks(ds, S, kk, b))
            written.append(path)
        return written
    _write_xlsx(out, _table_sheets(tables, header, ds))
    return [out]


def _table_sheets(tables: Tables, header: list[str], ds: Any) -> Iterator[tuple[str, Any]]:
    """The workbook's sheets, one at a time (a chart sheet's rows are made as it is
    written)."""
    yield "about", [["field", "value"], *map(list, _provenance(tables))]
    yield "cells", _cells_rows(header, ds)
    for S, kk, b in _combos(ds):
        yield f"S{S:.4g} k{kk:g} b{b:g}", map(_cells, _chart_blocks(ds, S, kk, b))


def _cells_rows(header: list[str], ds: Any) -> Iterator[list[Any]]:
    yield header
    for row in _long_rows(ds):
        yield [float(x) for x in row[:-1]] + [row[-1]]


def _cells(row: list[str]) -> list[Any]:
    """A chart block's row for a workbook: numbers as numbers, empty text as a blank."""
    out: list[Any] = []
    for text in row:
        try:
            out.append(float(text))
        except ValueError:
            out.append(text or None)
    return out


#: Rows of an xlsx sheet (the format's limit).
_XLSX_ROWS: int = 1_048_576


def _write_xlsx(out: Path, sheets: Iterable[tuple[str, Iterable[list[Any]]]]) -> None:
    """Write ``sheets`` (name, rows) as one workbook, row by row (xlsxwriter's constant
    memory mode: each row goes to disk as it is written), into a temporary file renamed
    over ``out`` only when complete. A NaN or infinite number is left blank, as the CSV
    files leave it empty; text stays text (no formulas, no links). A sheet name cut to
    the format's 31 characters that repeats an earlier one gets a number. (xlsxwriter
    here, not openpyxl: the default exports' two workbooks took 2.6-2.8x less time,
    measured on their rows.)

    Raises
    ------
    ValueError
        If a sheet has more rows than the format holds.
    """
    import xlsxwriter

    out.parent.mkdir(parents=True, exist_ok=True)
    options = {"constant_memory": True, "strings_to_formulas": False, "strings_to_urls": False}
    with replaced_atomically(out) as tmp:
        wb = xlsxwriter.Workbook(tmp, options)
        try:
            names: set[str] = set()
            for name, rows in sheets:
                unique, n = name[:31], 1
                while unique.lower() in names:
                    n += 1
                    unique = f"{name[: 31 - len(str(n)) - 1]}~{n}"
                names.add(unique.lower())
                ws = wb.add_worksheet(unique)
                for i, row in enumerate(rows):
                    if i >= _XLSX_ROWS:
                        msg = f"sheet {unique!r} has more than {_XLSX_ROWS} rows, the xlsx limit"
                        raise ValueError(msg)
                    ws.write_row(i, 0, [_blank_non_finite(v) for v in row])
        except BaseException:
            with contextlib.suppress(Exception):
                wb.close()  # its own temporary files; the workbook is then removed
            raise
        wb.close()


def _blank_non_finite(v: Any) -> Any:
    return None if isinstance(v, float | np.floating) and not math.isfinite(v) else v


def default_exports_path(table_path: str | Path) -> Path:
    """The folder where :func:`write_default_exports` puts a table's exports."""
    table_path = Path(table_path)
    return table_path.with_name(f"{table_path.stem}_exports")


def write_default_exports(tables: Tables, *, force: bool = False) -> tuple[Path, list[Path]]:
    """The exports ``python -m build_tables`` writes beside the table.

    The basic theory's charts (``k = 0``, ``burst_psi = 0``; the first tabulated values
    when those are not in the grid) as CSV files in ``csv/`` and as one xlsx workbook,
    in ``<table stem>_exports/`` next to the table. The folder is written to a
    temporary name and swapped in whole, so an interrupted export leaves the previous
    one intact. Skipped when the folder is newer than the table, unless ``force``.

    Parameters
    ----------
    tables : Tables
        The opened table.
    force : bool, optional
        Rewrite even when the exports are up to date.

    Returns
    -------
    (Path, list of Path)
        The exports folder and the files written (empty when up to date).
    """
    dest = default_exports_path(tables.path)
    marker = dest / "about.txt"
    if (
        not force
        and marker.exists()
        and marker.stat().st_mtime >= Path(tables.path).stat().st_mtime
    ):
        return dest, []
    k = 0.0 if 0.0 in tables.dataset["k"].values else float(tables.dataset["k"].values[0])
    b_values = tables.dataset["burst_psi"].values
    b = 0.0 if 0.0 in b_values else float(b_values[0])
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}-", dir=dest.parent))
    try:
        export_tables(tables, tmp / "csv", fmt="csv", k=k, burst_psi=b)
        export_tables(
            tables, tmp / f"{tables.path.stem}_k{k:g}_burst{b:g}.xlsx", fmt="xlsx", k=k, burst_psi=b
        )
        _, dt = export_design_tables(tables, tmp / "csv", fmt="csv", k=k, burst_psi=b)
        write_design_tables(
            tables, dt, tmp / f"{tables.path.stem}_design_k{k:g}_burst{b:g}.xlsx", fmt="xlsx"
        )
        (tmp / "about.txt").write_text(
            f"Exports of {tables.path.name} for k = {k:g}, burst_psi = {b:g} psi, written "
            "by python -m build_tables.\ncsv/cells.csv: one row per cell; "
            "csv/chart_*.csv: chart-shaped tables (rows Q, columns R); csv/about.csv: "
            "units and provenance. The xlsx workbook holds the same sheets.\n"
            "csv/design_*.csv and the _design_ workbook: the design tables, Q, R and T1 "
            "of the best bag per target (rows N, columns sigma) at S = "
            f"{', '.join(f'{x:g}' for x in dt.S)} ({dt.seconds:.1f} s to compute).\n"
            "Other subsets: airbag export --format csv|xlsx --k K --burst-psi B --out PATH"
            " [--design-tables]\n"
        )
        old = dest.with_name(f".{dest.name}.old")
        if old.exists():
            shutil.rmtree(old)
        if dest.exists():
            dest.rename(old)
        tmp.rename(dest)
        if old.exists():
            shutil.rmtree(old)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return dest, sorted(p for p in dest.rglob("*") if p.is_file())


def _design_sheets(dt: DesignTables) -> list[tuple[str, list[list[Any]]]]:
    """(name, rows) of every design-table sheet: one per loading and quantity."""
    label = {"Q": "orifice parameter Q [-]", "R": "height parameter R [-]",
             "T1": "compression time T1 [-]"}  # fmt: skip
    sheets = []
    for i, S in enumerate(dt.S):
        for name in ("Q", "R", "T1"):
            values = getattr(dt, name)[i]
            rows: list[list[Any]] = [
                [
                    f"{label[name]} of the best bag, S = {S:.6g}, k = {dt.k:g}, "
                    f"burst_psi = {dt.burst_psi:g} psi; empty: no bag reaches the target "
                    "(design_notes says why)"
                ],
                ["N [g] \\ sigma [-]", *(float(s) for s in dt.sigma)],
            ]
            for N, line in zip(dt.N, values, strict=True):
                cells = (float(f"{v:.6g}") if np.isfinite(v) else "" for v in line)
                rows.append([float(N), *cells])
            sheets.append((f"S{S:.4g} {name}", rows))
    return sheets


def _design_notes(dt: DesignTables) -> list[list[Any]]:
    rows: list[list[Any]] = [["S [-]", "N [g]", "sigma [-]", "why no bag"]]
    for i, j, l in zip(*np.nonzero(dt.notes != ""), strict=True):
        rows.append([float(dt.S[i]), float(dt.N[j]), float(dt.sigma[l]), dt.notes[i, j, l]])
    return rows


def export_design_tables(
    tables: Tables,
    out: str | Path,
    *,
    fmt: str = "csv",
    S: Any = None,
    N: Any = None,
    sigma: Any = None,
    k: float = 0.0,
    burst_psi: float = 0.0,
) -> tuple[list[Path], DesignTables]:
    """Write the design tables (:func:`airbag_tables.inversion.design_tables`) for
    spreadsheets: per loading, one sheet each of Q, R and T1 of the best bag, rows N
    and columns sigma, an empty cell where no bag reaches the target; a notes sheet
    of why; units and provenance.

    Parameters
    ----------
    tables : Tables
        An opened table.
    out : path
        Folder for ``csv`` (created; ``design_*.csv``), file for ``xlsx``.
    fmt : {"csv", "xlsx"}
        Output format.
    S, N, sigma : sequence of float, optional
        Loadings [-], target peak retardations [g] and impact-speed ratios [-]; the
        study's S = 3, 6, 10, 15, 20, 30, N = 5 to 14 g by 1 and sigma = 0.10 to 0.50
        by 0.05 by default.
    k, burst_psi : float, optional
        Fabric stretch [-] and patch burst pressure [psi] of the bags.

    Returns
    -------
    (list of Path, DesignTables)
        The files written and the tables.

    Raises
    ------
    ValueError
        For an unknown format or bad targets.
    """
    from ..table.inversion import DESIGN_S, design_tables

    if fmt not in ("csv", "xlsx"):
        msg = f"invalid format {fmt!r}; choose one of 'csv', 'xlsx'"
        raise ValueError(msg)
    dt = design_tables(tables, DESIGN_S if S is None else S, N, sigma, k, burst_psi)
    return write_design_tables(tables, dt, out, fmt=fmt), dt


def write_design_tables(
    tables: Tables, dt: DesignTables, out: str | Path, *, fmt: str = "csv"
) -> list[Path]:
    """Write computed design tables (:func:`export_design_tables` computes and writes).

    Parameters
    ----------
    tables : Tables
        The table they were computed on (for the provenance).
    dt : DesignTables
        The tables.
    out : path
        Folder for ``csv``, file for ``xlsx``.
    fmt : {"csv", "xlsx"}
        Output format.

    Returns
    -------
    list of Path
        The files written.
    """
    if fmt not in ("csv", "xlsx"):
        msg = f"invalid format {fmt!r}; choose one of 'csv', 'xlsx'"
        raise ValueError(msg)
    about = [
        ("contents", "Q, R and T1 of the best bag for each target (N, sigma) at each S"),
        ("best bag", "Tables.invert's default: no rebound, T1 <= 3, shortest T1"),
        ("checked", "every bag by a direct solve: N within 0.01 g, sigma within 0.001"),
        ("k [-]", f"{dt.k:g}"),
        ("burst_psi [psi]", f"{dt.burst_psi:g}"),
        ("seconds to compute", f"{dt.seconds:.1f}"),
        *_provenance(tables),
    ]
    sheets = _design_sheets(dt)
    out = Path(out)
    if fmt == "csv":
        out.mkdir(parents=True, exist_ok=True)
        written = []
        for name, rows in (
            ("design_about", [["field", "value"], *map(list, about)]),
            *((f"design_{n.replace(' ', '_')}", r) for n, r in sheets),
            ("design_notes", _design_notes(dt)),
        ):
            path = out / f"{name}.csv"
            with path.open("w", newline="") as fh:
                csv.writer(fh).writerows(rows)
            written.append(path)
        return written
    about_rows = [["field", "value"], *map(list, about)]
    _write_xlsx(out, [("about", about_rows), *sheets, ("notes", _design_notes(dt))])
    return [out]
