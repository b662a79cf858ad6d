"""The ``airbag`` command line: a thin layer that parses options and calls the library.

Nothing heavy is imported at module import; each subcommand imports what it needs.
Every subcommand prints an aligned report, or the same content as JSON with ``--json``.
Errors print one line without a traceback and exit with code 2 (bad input, missing
table) or 3 (a landing that did not complete).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

_PARAMS_HELP = {
    "Q": "orifice parameter a c/(B u0 sqrt(gamma)) [-]",
    "R": "bag-height parameter h0 g/u0^2 [-]",
    "S": "bag-loading parameter B p_a/(M g) [-]",
    "k": "linear fabric stretch, 0 = inextensible [-] (default 0)",
    "burst_psi": "patch burst pressure, gauge [psi] (default 0: very weak patch)",
}


def _plain(value: Any) -> Any:
    """JSON-friendly value: NaN becomes null, numpy scalars become Python numbers."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _emit(
    args: argparse.Namespace,
    title: str,
    rows: list[tuple[str, Any, str, str]],
    extra: dict[str, Any] | None = None,
) -> None:
    if args.json:
        out = {name: _plain(v) for name, v, _, _ in rows}
        out.update({k: _plain(v) for k, v in (extra or {}).items()})
        print(json.dumps(out, indent=2))
        return
    print(title)
    for name, value, unit, label in rows:
        value = _plain(value)
        text = (
            "-" if value is None else (f"{value:.4f}" if isinstance(value, float) else str(value))
        )
        print(f"  {name:<16} {text:>10} {unit:<3} {label}")
    for k, v in (extra or {}).items():
        print(f"  {k}: {v}")


def _add_point(p: argparse.ArgumentParser, names: Sequence[str]) -> None:
    for name in names:
        flag = "--burst-psi" if name == "burst_psi" else f"--{name}"
        required = name in ("Q", "R", "S")
        p.add_argument(
            flag,
            dest=name,
            type=float,
            required=required,
            default=None if required else 0.0,
            help=_PARAMS_HELP[name],
        )


def _add_table(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--table",
        type=Path,
        default=None,
        help="table file (default: the shipped data/airbag_tables.h5)",
    )


def _add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON instead of a report")


_RESULT_ROWS = (
    ("N", "peak retardation", "g"),
    ("sigma", "impact speed / descent speed", "-"),
    ("T1", "compression time u0 t1/h0", "-"),
    ("residual_energy", "residual gas energy / descent KE", "-"),
)


def _run_solve(args: argparse.Namespace) -> int:
    from .solver import solve

    sol = solve(args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi)
    rows = [(n, getattr(sol, n), u, lab) for n, lab, u in _RESULT_ROWS]
    rows += [
        ("P1", sol.P1, "-", "bag pressure at impact / ambient"),
        ("bounces", sol.bounces, "", "rebounds before impact"),
        ("lifted", sol.lifted, "", "lifted again after impact"),
    ]
    _emit(
        args,
        f"Q = {sol.Q:g}, R = {sol.R:g}, S = {sol.S:g}, k = {sol.k:g}, "
        f"burst = {sol.burst_psi:g} psi\nstatus: {sol.status.name} ({sol.message})",
        rows,
        {"status": sol.status.name, "message": sol.message} if args.json else None,
    )
    return 0 if sol.success else 3


def _run_lookup(args: argparse.Namespace) -> int:
    from .tables import Source, open_tables

    tables = open_tables(args.table)
    res = tables.lookup(args.Q, args.R, args.S, args.k, args.burst_psi, direct=args.direct)
    src = Source(int(res.source))
    rows = [(n, getattr(res, n), u, lab) for n, lab, u in _RESULT_ROWS]
    _emit(
        args,
        f"lookup Q = {args.Q:g}, R = {args.R:g}, S = {args.S:g}, k = {args.k:g}, "
        f"burst = {args.burst_psi:g} psi in {tables.path}\nsource: {src.name} ({src.message})",
        rows,
        {"source": src.name, "useful": bool(res.useful)}
        if args.json
        else {"useful bag": bool(res.useful)},
    )
    return 0 if res.valid else 3


def _run_invert(args: argparse.Namespace) -> int:
    from .tables import open_tables

    tables = open_tables(args.table)
    inv = tables.invert(args.S, args.N, args.sigma, args.k, args.burst_psi)
    if args.json:
        print(
            json.dumps(
                {
                    "best": {k: _plain(v) for k, v in vars(inv.best).items()},
                    "candidates": [
                        {k: _plain(v) for k, v in vars(c).items()} for c in inv.candidates
                    ],
                },
                indent=2,
            )
        )
        return 0
    print(
        f"invert S = {args.S:g}, N = {args.N:g} g, sigma = {args.sigma:g}, k = {args.k:g}, "
        f"burst = {args.burst_psi:g} psi ({len(inv.candidates)} solution(s), each checked "
        "by a direct solve)"
    )
    print(
        f"  {'':2}{'Q':>9} {'R':>9} {'N [g]':>8} {'sigma':>7} {'T1':>7} {'E_res':>7} "
        f"{'bounces':>7} useful"
    )
    for c in inv.candidates:
        mark = "*" if c is inv.best else " "
        print(
            f"  {mark} {c.Q:9.4f} {c.R:9.4f} {c.N:8.3f} {c.sigma:7.4f} {c.T1:7.3f} "
            f"{c.residual_energy:7.4f} {c.bounces:7d} {'yes' if c.useful else 'no'}"
        )
    print("  * the default answer: no rebound, T1 <= 3, shortest compression time")
    return 0


def _run_info(args: argparse.Namespace) -> int:
    from .tables import open_tables

    tables = open_tables(args.table)
    ds = tables.dataset
    attrs = {
        k: ds.attrs.get(k)
        for k in (
            "package_version",
            "git_commit",
            "created",
            "schema_version",
            "grid_digest",
            "references",
        )
    }
    axes = {
        a.name: {"from": a.values[0], "to": a.values[-1], "points": len(a.values), "scale": a.scale}
        for a in tables.grid.axes
    }
    if args.json:
        print(
            json.dumps(
                {
                    "path": str(tables.path),
                    "cells": tables.grid.size,
                    "axes": axes,
                    "solver": json.loads(ds.attrs["solver"]),
                    **{k: _plain(v) for k, v in attrs.items()},
                },
                indent=2,
            )
        )
        return 0
    print(
        f"table  {tables.path} ({tables.path.stat().st_size / 1e6:.1f} MB, "
        f"{tables.grid.size} cells)"
    )
    for name, a in axes.items():
        print(
            f"  {name:<10} {a['from']:>8g} to {a['to']:<8g} {a['points']:3d} points, {a['scale']}"
        )
    for k, v in attrs.items():
        print(f"  {k}: {v}")
    print(f"  solver: {ds.attrs['solver']}")
    return 0


def _run_history(args: argparse.Namespace) -> int:
    from .solver import solve

    sol = solve(args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi, history=True)
    h = sol.history
    if args.out is not None:
        h.to_dataframe().to_csv(args.out)
        print(f"wrote {len(h.T)} steps to {args.out}")
        return 0 if sol.success else 3
    if args.json:
        print(
            json.dumps(
                {
                    "status": sol.status.name,
                    **{
                        v: [_plain(x) for x in h[v].values]
                        for v in ("T", "P", "y", "dydT", "retardation")
                    },
                }
            )
        )
        return 0 if sol.success else 3
    print(
        f"history of Q = {args.Q:g}, R = {args.R:g}, S = {args.S:g}: {sol.status.name}, "
        f"{len(h.T)} steps"
    )
    print(f"  {'T':>9} {'P':>8} {'y':>8} {'dy/dT':>8} {'retard. [g]':>11}")
    step = max(1, len(h.T) // 40)
    for i in [*range(0, len(h.T) - 1, step), len(h.T) - 1]:
        print(
            f"  {h.T.values[i]:9.4f} {h.P.values[i]:8.4f} {h.y.values[i]:8.4f} "
            f"{h.dydT.values[i]:8.4f} {h.retardation.values[i]:11.3f}"
        )
    return 0 if sol.success else 3


def _run_export(args: argparse.Namespace) -> int:
    from .exports import export_tables
    from .tables import open_tables

    tables = open_tables(args.table)
    written = export_tables(tables, args.out, fmt=args.format, k=args.k, burst_psi=args.burst_psi)
    for path in written:
        print(f"wrote {path}")
    return 0


def _run_chart(args: argparse.Namespace) -> int:
    from .charts import data_chart
    from .tables import open_tables

    if args.out.suffix.lower() not in (".png", ".svg"):
        msg = f"--out {str(args.out)!r}: give a .png or .svg file"
        raise ValueError(msg)
    tables = open_tables(args.table)
    data_chart(tables, args.S, args.k, args.burst_psi, out=args.out)
    print(f"wrote {args.out}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``airbag`` command."""
    parser = argparse.ArgumentParser(
        prog="airbag",
        description="Design air bag shock absorbers for parachuted loads "
        "(Browning's theory of the vented air bag, RAE 1963).",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser(
        "solve",
        help="integrate one landing",
        description="Integrate one landing and print N, sigma, T1, P1, "
        "residual energy, bounces and status. Example: "
        "airbag solve --Q 1.38 --R 0.179 --S 22.2",
    )
    _add_point(p, ("Q", "R", "S", "k", "burst_psi"))
    _add_json(p)
    p.set_defaults(func=_run_solve)

    p = sub.add_parser(
        "lookup",
        help="interpolate the chart database at one bag",
        description="Interpolate N, sigma, T1 and residual energy from the "
        "table at one bag, across S, k and burst. Example: "
        "airbag lookup --Q 1.2 --R 0.2 --S 12 --k 0.25",
    )
    _add_point(p, ("Q", "R", "S", "k", "burst_psi"))
    p.add_argument(
        "--direct",
        action="store_true",
        help="solve directly when outside the table or next to the bounce line",
    )
    _add_table(p)
    _add_json(p)
    p.set_defaults(func=_run_lookup)

    p = sub.add_parser(
        "invert",
        help="find Q and R for a target N and sigma",
        description="Find every (Q, R) giving the target peak retardation and "
        "impact-speed ratio at a loading S, each checked by a direct solve. "
        "Example: airbag invert --S 13.3 --N 6 --sigma 0.3",
    )
    p.add_argument("--S", type=float, required=True, help=_PARAMS_HELP["S"])
    p.add_argument("--N", type=float, required=True, help="target peak retardation [g]")
    p.add_argument(
        "--sigma", type=float, required=True, help="target ground-impact speed / descent speed [-]"
    )
    _add_point(p, ("k", "burst_psi"))
    _add_table(p)
    _add_json(p)
    p.set_defaults(func=_run_invert)

    p = sub.add_parser(
        "info",
        help="describe the loaded table",
        description="Print the table's path, grid and provenance. Example: airbag info",
    )
    _add_table(p)
    _add_json(p)
    p.set_defaults(func=_run_info)

    p = sub.add_parser(
        "history",
        help="time history of one landing",
        description="Print (or write as CSV) T, P, y, dy/dT and retardation "
        "of one landing. Example: airbag history --Q 1.38 --R 0.179 --S 22.2 "
        "--out drop1.csv",
    )
    _add_point(p, ("Q", "R", "S", "k", "burst_psi"))
    p.add_argument("--out", type=Path, default=None, help="CSV file to write")
    _add_json(p)
    p.set_defaults(func=_run_history)

    p = sub.add_parser(
        "export",
        help="export the database for spreadsheets",
        description="Write the table as CSV files (a tidy long table and "
        "chart-shaped tables, rows Q and columns R, one per S, k and burst) "
        "or one xlsx workbook, with units and provenance. Example: "
        "airbag export --format csv --out exports/ --k 0 --burst-psi 0",
    )
    p.add_argument("--format", choices=["csv", "xlsx"], default="csv")
    p.add_argument("--out", type=Path, required=True, help="folder for csv, file for xlsx")
    p.add_argument("--k", type=float, default=None, help="only this k [-] (a table value)")
    p.add_argument(
        "--burst-psi",
        dest="burst_psi",
        type=float,
        default=None,
        help="only this burst pressure [psi] (a table value)",
    )
    _add_table(p)
    p.set_defaults(func=_run_export)

    p = sub.add_parser(
        "chart",
        help="draw a chart (PNG or SVG)",
        description="Draw the study's data chart for one loading: contours of "
        "N, sigma and T1 over the (Q, R) plane, the useful-bag region shaded "
        "and the bounce line marked. Example: "
        "airbag chart data --S 13.3 --out s13.png",
    )
    p.add_argument("kind", choices=["data"], help="chart kind")
    p.add_argument("--S", type=float, required=True, help=_PARAMS_HELP["S"])
    _add_point(p, ("k", "burst_psi"))
    p.add_argument("--out", type=Path, required=True, help="output .png or .svg file")
    _add_table(p)
    p.set_defaults(func=_run_chart)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` when omitted.

    Returns
    -------
    int
        0 on success, 2 for bad input or a missing table, 3 when a landing did not
        complete or a lookup has no value.
    """
    from .tables import TableError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TableError, OSError) as exc:
        print(f"airbag {args.command}: error: {exc}", file=sys.stderr)
        return 2
