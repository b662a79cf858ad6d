"""The subcommands of ``airbag``: each reads its parsed options, calls the library and
prints a report (or JSON with ``--json``), and returns its :class:`.ExitCode`.

Every import of the library happens inside the command that needs it, so that parsing
and ``--help`` import no numpy; the charts (matplotlib) only in :func:`run_chart`.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from .exit_codes import ExitCode


def _plain(value: Any) -> Any:
    """JSON types of a value (numpy is imported only when a command prints)."""
    from ..core.report import plain

    return plain(value)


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


_RESULT_ROWS = (
    ("N", "peak retardation", "g"),
    ("sigma", "impact speed / descent speed", "-"),
    ("T1", "compression time u0 t1/h0", "-"),
    ("residual_energy", "residual gas energy / descent KE", "-"),
)


#: The parts of a physical bag on `solve` and `lookup`: each part's flags and the
#: attributes that give it.
_BAG_PARTS = (
    ("--mass", ("mass",)),
    ("--descent-speed", ("descent_speed",)),
    ("--height", ("height",)),
    ("--diameter or --base-area", ("diameter", "base_area")),
    ("--orifice-diameter or --orifice-area", ("orifice_diameter", "orifice_area")),
)


def _point_or_bag(args: argparse.Namespace) -> Any:
    """The physical bag of `solve` or `lookup`, or None when Q, R and S are given.

    Raises ValueError, naming the options, for both forms at once, neither, or part of
    a bag.
    """
    point = [f"--{n}" for n in ("Q", "R", "S") if getattr(args, n) is not None]
    given = [f for f, names in _BAG_PARTS if any(getattr(args, n) is not None for n in names)]
    if args.orifice_count is not None:
        given.append("--orifice-count")
    if args.altitude is not None:
        given.append("--altitude")  # the air of a physical bag: Q, R, S already hold it
    if point and given:
        msg = (
            f"give either --Q, --R, --S or a physical bag, not both: got {point[0]} and {given[0]}"
        )
        raise ValueError(msg)
    if not given:
        missing = [f"--{n}" for n in ("Q", "R", "S") if getattr(args, n) is None]
        if missing:
            msg = (
                f"missing {', '.join(missing)}: give --Q, --R and --S, or a physical bag "
                "(--mass, --descent-speed, --height, --diameter, --orifice-diameter)"
            )
            raise ValueError(msg)
        return None
    missing = [f for f, names in _BAG_PARTS if all(getattr(args, n) is None for n in names)]
    if missing:
        msg = f"incomplete bag: missing {', '.join(missing)} (got {', '.join(given)})"
        raise ValueError(msg)
    return _bag_from_args(args)


def run_landing(args: argparse.Namespace, bag: Any, method: str) -> ExitCode:
    from ..workflows.landing import landing

    tables = None
    if method == "lookup":
        from ..table.lookup import open_tables

        tables = open_tables(args.table)
    result = landing(
        bag,
        k=args.k,
        burst_psi=args.burst_psi,
        method=method,
        tables=tables,
        direct=getattr(args, "direct", False),  # lookup options
        refine=getattr(args, "refine", True),
    )
    _print_result(args, result)
    return ExitCode.OK if result.success else ExitCode.NO_RESULT


def _number(flag: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        msg = f"`{flag}` must be a number, got {text!r}"
        raise ValueError(msg) from None


def _pair(flag: str, text: str, names: str) -> tuple[float, float]:
    parts = text.split(",")
    if len(parts) != 2:
        msg = f"`{flag}` must be {names} (two numbers separated by a comma), got {text!r}"
        raise ValueError(msg)
    a, b = (_number(flag, x) for x in parts)
    return a, b


def _variants(args: argparse.Namespace) -> dict[str, Any]:
    """The solver's variant options given on the command line, as keyword arguments."""
    kw: dict[str, Any] = {}
    if args.discharge is not None:
        kw["discharge"] = _number("--discharge", args.discharge)
    if args.residual_stroke is not None:
        kw["residual_stroke"] = _number("--residual-stroke", args.residual_stroke)
    if args.prepressure_psi is not None:
        kw["prepressure_psi"] = _number("--prepressure-psi", args.prepressure_psi)
    if args.double_orifice is not None and args.relief_valve is not None:
        msg = "give one of --double-orifice and --relief-valve, not both"
        raise ValueError(msg)
    if args.double_orifice is not None:
        from ..core.variants import double_orifice

        ratio, height = _pair("--double-orifice", args.double_orifice, "RATIO,HEIGHT")
        kw["vent"] = double_orifice(ratio, height)
    if args.relief_valve is not None:
        from ..core.variants import relief_valve

        kw["vent"] = relief_valve(*_pair("--relief-valve", args.relief_valve, "OPEN,FULL"))
    if args.parachute_drag:
        kw["parachute_drag"] = True
    return kw


def _variants_text(kw: dict[str, Any]) -> str:
    """A line naming the variants in force, or nothing for the study's bag."""
    parts = []
    for name, value in kw.items():
        parts.append(f"{name} = {getattr(value, 'name', value)}")
    return f"\nvariants: {', '.join(parts)}" if parts else ""


def run_solve(args: argparse.Namespace) -> ExitCode:
    from ..solver import solve

    bag = _point_or_bag(args)
    variants = _variants(args)
    if bag is not None:
        if variants:
            msg = (
                f"the variant options ({', '.join(variants)}) apply to --Q, --R, --S; "
                "a physical bag is solved as the study's"
            )
            raise ValueError(msg)
        return run_landing(args, bag, "solve")
    sol = solve(args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi, **variants)
    rows = [(n, getattr(sol, n), u, lab) for n, lab, u in _RESULT_ROWS]
    rows += [
        ("P1", sol.P1, "-", "bag pressure at impact / ambient"),
        ("bounces", sol.bounces, "", "rebounds before impact"),
        ("lifted", sol.lifted, "", "lifted again after impact"),
    ]
    _emit(
        args,
        f"Q = {sol.Q:g}, R = {sol.R:g}, S = {sol.S:g}, k = {sol.k:g}, "
        f"burst = {sol.burst_psi:g} psi{_variants_text(variants)}\n"
        f"status: {sol.status.name} ({sol.message})",
        rows,
        {"status": sol.status.name, "message": sol.message} if args.json else None,
    )
    return ExitCode.OK if sol.success else ExitCode.NO_RESULT


def run_lookup(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import Source, open_tables

    bag = _point_or_bag(args)
    if bag is not None:
        return run_landing(args, bag, "lookup")
    tables = open_tables(args.table)
    res = tables.lookup(
        args.Q, args.R, args.S, args.k, args.burst_psi, direct=args.direct, refine=args.refine
    )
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
    return ExitCode.OK if res.valid else ExitCode.NO_RESULT


def _invert_physical(args: argparse.Namespace) -> dict[str, float] | None:
    """The physical bag of ``airbag invert`` (mass, descent speed, base), or None for --S."""
    from ..core import units

    if args.S is not None:
        if args.mass or args.diameter or args.base_area:
            msg = "give either --S or the physical bag (--mass with --diameter or --base-area)"
            raise ValueError(msg)
        return None
    if not args.mass or not (args.diameter or args.base_area) or not args.descent_speed:
        msg = (
            "give --S, or the physical bag: --mass, --descent-speed and --diameter (or --base-area)"
        )
        raise ValueError(msg)
    u = args.units
    mass = units.to_study_units("mass", args.mass, "mass", u)
    speed = units.to_study_units("descent_speed", args.descent_speed, "speed", u)
    if args.diameter:
        area = units.circle_area(units.to_study_units("diameter", args.diameter, "length", u))
    else:
        area = units.to_study_units("base_area", args.base_area, "area", u)
    return {
        "mass_lb": mass,
        "descent_speed_ft_s": speed,
        "base_area_ft2": area,
        "S": units.loading_parameter(mass, area),
    }


def _invert_sigma(args: argparse.Namespace, bag: dict[str, float] | None) -> float:
    from ..core import units

    if (args.sigma is None) == (args.impact_speed is None):
        msg = "give one of --sigma and --impact-speed"
        raise ValueError(msg)
    if args.sigma is not None:
        return args.sigma
    if bag is None:
        msg = "--impact-speed needs the physical bag (--mass, --descent-speed, --diameter)"
        raise ValueError(msg)
    impact = units.to_study_units("impact_speed", args.impact_speed, "speed", args.units)
    return impact / bag["descent_speed_ft_s"]


def _candidate_rows(inv: Any, bag: dict[str, float] | None, si: bool) -> list[dict[str, Any]]:
    """Each candidate's fields, with its bag height and orifice area for a physical bag."""
    from ..core import units

    rows = []
    for c in inv.candidates:
        row = c.to_dict()
        if bag is not None:
            u0, area = bag["descent_speed_ft_s"], bag["base_area_ft2"]
            h_ft = units.height_ft(c.R, u0)
            a_ft2 = units.orifice_area_ft2(c.Q, area, u0)
            if si:
                row["height_m"] = h_ft * units.M_PER_FT
                row["orifice_area_cm2"] = a_ft2 * (units.M_PER_FT * 100) ** 2
            else:
                row["height_ft"] = h_ft
                row["orifice_area_in2"] = a_ft2 * units.IN2_PER_FT2
        rows.append(row)
    return rows


def run_invert(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import open_tables

    bag = _invert_physical(args)
    S = args.S if bag is None else bag["S"]
    sigma = _invert_sigma(args, bag)
    tables = open_tables(args.table)
    inv = tables.invert(S, args.N, sigma, args.k, args.burst_psi)
    si = args.units == "si"
    rows = _candidate_rows(inv, bag, si)
    if args.json:
        target = {"S": S, "N": args.N, "sigma": sigma, "k": args.k, "burst_psi": args.burst_psi}
        if bag is not None:
            target.update({k: v for k, v in bag.items() if k != "S"})
        out = {"target": target, **inv.to_dict(), "candidates": rows}
        out["best"] = rows[out["best_index"]]
        print(json.dumps(_plain(out), indent=2))
        return ExitCode.OK
    print(
        f"invert S = {S:.4g}, N = {args.N:g} g, sigma = {sigma:.4g}, k = {args.k:g}, "
        f"burst = {args.burst_psi:g} psi: {len(inv.candidates)} bag(s), each checked by a "
        "direct solve"
    )
    phys = []
    if bag is not None:
        phys = ["height_m", "orifice_area_cm2"] if si else ["height_ft", "orifice_area_in2"]
    heads = {"height_m": "h0 [m]", "orifice_area_cm2": "a [cm^2]", "height_ft": "h0 [ft]",
             "orifice_area_in2": "a [in^2]"}  # fmt: skip
    print(
        f"  {'':2}{'Q':>8} {'R':>8} {'N [g]':>8} {'sigma':>7} {'T1':>7} {'E_res':>7} "
        f"{'bounces':>7} {'useful':>6} " + "".join(f"{heads[p]:>10} " for p in phys) + "branch"
    )
    for c, row in zip(inv.candidates, rows, strict=True):
        mark = "*" if c is inv.best else " "
        print(
            f"  {mark} {c.Q:8.4f} {c.R:8.4f} {c.N:8.3f} {c.sigma:7.4f} {c.T1:7.3f} "
            f"{c.residual_energy:7.4f} {c.bounces:7d} {'yes' if c.useful else 'no':>6} "
            + "".join(f"{row[p]:10.3f} " for p in phys)
            + c.branch.value
        )
    print("  * the default answer: no rebound, T1 <= 3, shortest compression time")
    for b in dict.fromkeys(c.branch for c in inv.candidates):
        print(f"  {b.value}: {b.message}")
    return ExitCode.OK


def run_info(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import open_tables

    tables = open_tables(args.table)
    attrs = {
        k: tables.attrs.get(k)
        for k in (
            "package_version",
            "git_commit",
            "created",
            "schema_version",
            "grid_digest",
            "references",
        )
    }
    from ..table.fingerprint import fingerprint

    code_fingerprint = fingerprint()
    validity = {
        "fingerprint": tables.fingerprint,
        "code_fingerprint": code_fingerprint,
        "current": tables.fingerprint == code_fingerprint,
    }
    axes = {
        a.name: {"from": a.values[0], "to": a.values[-1], "points": len(a.values), "scale": a.scale}
        for a in tables.grid.axes
    }
    # the lookup side's own nodes: landed-side orifice and burst coordinates, loading
    g = tables.grid
    lookup_nodes = {"xi": len(g.xi), "S_line": len(g.line_s), "k_line": len(g.line_k),
                    "eta": len(g.eta)}  # fmt: skip
    if args.json:
        print(
            json.dumps(
                {
                    "path": str(tables.path),
                    "cells": tables.grid.size,
                    "axes": axes,
                    "lookup_nodes": lookup_nodes,
                    "solver": json.loads(tables.attrs["solver"]),
                    "lookup_check": tables.lookup_check,
                    **validity,
                    **{k: _plain(v) for k, v in attrs.items()},
                },
                indent=2,
            )
        )
        return ExitCode.OK
    print(
        f"table  {tables.path} ({tables.path.stat().st_size / 1e6:.1f} MB, "
        f"{tables.grid.size} cells)"
    )
    for name, a in axes.items():
        print(
            f"  {name:<10} {a['from']:>8g} to {a['to']:<8g} {a['points']:3d} points, {a['scale']}"
        )
    s_ref = " (the S axis refined)" if tables.grid.s_line_nodes is not None else ""
    k_ref = " (its own)" if tables.grid.k_line_nodes is not None else ""
    print(
        f"  lookup side: {lookup_nodes['xi']} xi, {lookup_nodes['S_line']} S{s_ref}, "
        f"{lookup_nodes['k_line']} k{k_ref}, {lookup_nodes['eta']} eta nodes"
    )
    state = (
        "matches the installed code"
        if validity["current"]
        else f"differs from the installed code's {code_fingerprint}: its numbers are not "
        "this code's; rebuild it (python -m build_tables --force)"
    )
    print(f"  fingerprint: {tables.fingerprint or 'none (built before fingerprints)'}, {state}")
    for k, v in attrs.items():
        print(f"  {k}: {v}")
    print(f"  solver: {tables.attrs['solver']}")
    c = tables.lookup_check
    tol = c["tolerance"]
    print(
        f"  lookup check: {c['checked']} of {c['cells']} lookup cells checked at their "
        f"midpoints, {c['rechecked']} again with the surplus, {c['rough']} rough (solved "
        f"directly by a lookup); tolerance "
        f"N {100 * tol['N']:g} %, sigma {tol['sigma']:g}, T1 {tol['T1']:g}"
    )
    return ExitCode.OK


def run_history(args: argparse.Namespace) -> ExitCode:
    from ..solver import solve

    variants = _variants(args)
    sol = solve(
        args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi, history=True, **variants
    )
    h = sol.history
    if args.out is not None:
        h.to_dataframe().to_csv(args.out)
        print(f"wrote {len(h.T)} steps to {args.out}")
        return ExitCode.OK if sol.success else ExitCode.NO_RESULT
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
        return ExitCode.OK if sol.success else ExitCode.NO_RESULT
    print(
        f"history of Q = {args.Q:g}, R = {args.R:g}, S = {args.S:g}: {sol.status.name}, "
        f"{len(h.T)} steps{_variants_text(variants)}"
    )
    print(f"  {'T':>9} {'P':>8} {'y':>8} {'dy/dT':>8} {'retard. [g]':>11}")
    step = max(1, len(h.T) // 40)
    for i in [*range(0, len(h.T) - 1, step), len(h.T) - 1]:
        print(
            f"  {h.T.values[i]:9.4f} {h.P.values[i]:8.4f} {h.y.values[i]:8.4f} "
            f"{h.dydT.values[i]:8.4f} {h.retardation.values[i]:11.3f}"
        )
    return ExitCode.OK if sol.success else ExitCode.NO_RESULT


def run_export(args: argparse.Namespace) -> ExitCode:
    from ..output.exports import export_design_tables, export_tables
    from ..table.lookup import open_tables

    tables = open_tables(args.table)
    if args.design_tables:
        written, dt = export_design_tables(
            tables,
            args.out,
            fmt=args.format,
            S=args.S_values,
            N=_steps(5.0, 14.0, args.N_step, "--N-step"),
            sigma=_steps(0.10, 0.50, args.sigma_step, "--sigma-step"),
            k=args.k or 0.0,
            burst_psi=args.burst_psi or 0.0,
        )
        empty = int((dt.notes != "").sum())
        print(
            f"design tables: {dt.notes.size} targets at S = "
            f"{', '.join(f'{x:g}' for x in dt.S)}, {empty} with no bag, in {dt.seconds:.1f} s"
        )
    else:
        written = export_tables(
            tables, args.out, fmt=args.format, k=args.k, burst_psi=args.burst_psi
        )
    for path in written:
        print(f"wrote {path}")
    return ExitCode.OK


def _steps(start: float, stop: float, step: float, name: str) -> list[float]:
    if not step > 0:
        msg = f"`{name}` must be > 0, got {step!r}"
        raise ValueError(msg)
    n = math.floor((stop - start) / step + 1e-9)
    return [round(start + i * step, 10) for i in range(n + 1)]


def _print_result(args: argparse.Namespace, result: Any) -> None:
    print(json.dumps(result.to_dict(), indent=2) if args.json else str(result))


def _ambient(args: argparse.Namespace) -> Any:
    """The ISA air at ``--altitude`` (a plain number in the ``--units`` system's length),
    or None for the study's air."""
    altitude = getattr(args, "altitude", None)
    if altitude is None:
        return None
    from ..core.atmosphere import Ambient
    from ..core.quantity import has_unit

    if args.units == "si" and not has_unit(altitude):
        altitude = f"{altitude} m"
    return Ambient.standard(altitude=altitude)


def _bag_from_args(args: argparse.Namespace) -> Any:
    from ..core.units import bag

    return bag(
        args.mass,
        args.descent_speed,
        args.height,
        diameter=args.diameter,
        base_area=args.base_area,
        orifice_area=args.orifice_area,
        orifice_diameter=args.orifice_diameter,
        orifice_count=1 if args.orifice_count is None else args.orifice_count,
        units=args.units,
        ambient=_ambient(args),
    )


def run_design(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import open_tables
    from ..workflows.design import design

    result = design(
        args.mass,
        args.base_length,
        args.base_width,
        args.descent_speed,
        args.max_retardation,
        args.max_impact_speed,
        units=args.units,
        k=args.k,
        alternative_k=None if args.no_alternative else args.alternative_k,
        burst_psi=args.burst_psi,
        max_bags=args.max_bags,
        wind_speed=args.wind_speed,
        ambient=_ambient(args),
        tables=open_tables(args.table),
    )
    _print_result(args, result)
    return ExitCode.OK if result.recommended is not None else ExitCode.NO_DESIGN


def run_sensitivity(args: argparse.Namespace) -> ExitCode:
    from ..workflows.sensitivity import sensitivity

    result = sensitivity(
        _bag_from_args(args), k=args.k, burst_psi=args.burst_psi, spread=args.spread, num=args.num
    )
    _print_result(args, result)
    return ExitCode.OK


def run_risk(args: argparse.Namespace) -> ExitCode:
    from ..core.units import to_study_units
    from ..workflows.risk import landing_risk

    def normal(flag: str, mean: str, sd: str | None, kind: str) -> Any:
        if sd is None:
            return None  # the bag's own value
        return (
            to_study_units(flag, mean, kind, args.units),
            to_study_units(f"{flag}-sd", sd, kind, args.units, low_open=False),
        )

    bag = _bag_from_args(args)
    result = landing_risk(
        bag,
        max_retardation_g=args.max_retardation,
        max_impact_speed=to_study_units(
            "max-impact-speed", args.max_impact_speed, "speed", args.units
        ),
        descent_speed=normal("descent-speed", args.descent_speed, args.speed_sd, "speed"),
        mass=normal("mass", args.mass, args.mass_sd, "mass"),
        parachute_failure_probability=args.failure_probability,
        failure_speed_factor=args.failure_speed_factor,
        samples=args.samples,
        seed=args.seed,
        k=args.k,
        burst_psi=args.burst_psi,
    )
    _print_result(args, result)
    return ExitCode.OK


def run_standard_bag(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import open_tables
    from ..workflows.standard_bag import standard_bag

    result = standard_bag(
        args.descent_speed,
        args.diameter,
        args.N,
        args.sigma_max,
        height=args.height,
        k=args.k,
        burst_psi=args.burst_psi,
        units=args.units,
        max_bags=args.max_bags,
        num=args.num,
        ambient=_ambient(args),
        tables=open_tables(args.table),
    )
    _print_result(args, result)
    return ExitCode.OK


def run_orifice_study(args: argparse.Namespace) -> ExitCode:
    from ..workflows.orifice_study import orifice_study

    result = orifice_study(args.R, args.S, args.k, args.burst_psi, num=args.num)
    _print_result(args, result)
    return ExitCode.OK


def run_residual_energy(args: argparse.Namespace) -> ExitCode:
    from ..table.lookup import open_tables
    from ..workflows.residual_energy import residual_energy_curves

    result = residual_energy_curves(
        args.S_values,
        args.N_values,
        k=args.k,
        burst_psi=args.burst_psi,
        tables=open_tables(args.table),
    )
    _print_result(args, result)
    return ExitCode.OK


def _check_out(path: Path) -> None:
    if path.suffix.lower() not in (".png", ".svg"):
        msg = f"--out {str(path)!r}: give a .png or .svg file"
        raise ValueError(msg)


def run_chart(args: argparse.Namespace) -> ExitCode:
    from ..core.limits import DEFAULT_LOADINGS
    from ..output import charts

    _check_out(args.out)
    kind = args.kind
    if kind in ("data", "useful", "residual-energy"):
        from ..table.lookup import open_tables

        tables = open_tables(args.table)
    if kind == "data":
        charts.data_chart(tables, args.S, args.k, args.burst_psi, out=args.out)
    elif kind == "useful":
        S = DEFAULT_LOADINGS if args.S_values is None else args.S_values
        charts.useful_regions_chart(tables, S, args.k, args.burst_psi, out=args.out)
    elif kind == "orifice":
        from ..workflows.orifice_study import orifice_study

        study = orifice_study(args.R, args.S, args.k, args.burst_psi, num=args.num)
        charts.orifice_chart(study, out=args.out)
    elif kind == "sensitivity":
        from ..workflows.sensitivity import sensitivity

        sens = sensitivity(
            _bag_from_args(args),
            k=args.k,
            burst_psi=args.burst_psi,
            spread=args.spread,
            num=args.num,
        )
        charts.sensitivity_chart(sens, out=args.out)
    elif kind == "residual-energy":
        from ..workflows.residual_energy import residual_energy_curves

        curves = residual_energy_curves(
            args.S_values, args.N_values, k=args.k, burst_psi=args.burst_psi, tables=tables
        )
        charts.residual_energy_chart(curves, out=args.out)
    elif kind == "height-speed":
        charts.height_speed_chart(args.R_values, out=args.out)
    elif kind == "max-load":
        charts.max_load_chart(out=args.out)
    elif kind == "history":
        from ..solver import solve

        sol = solve(args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi, history=True)
        charts.history_chart(sol, out=args.out)
    print(f"wrote {args.out}")
    return ExitCode.OK
