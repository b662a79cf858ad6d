"""The ``airbag`` command line: a thin layer that parses options and calls the library.

Nothing heavy is imported at module import; each subcommand imports what it needs.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence


def _add_solve(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "solve",
        help="integrate one landing from the non-dimensional parameters",
        description=(
            "Integrate one landing of Browning's vented air bag and print N, sigma, T1, "
            "P1, residual energy, bounces and status. Example: "
            "airbag solve --Q 1.38 --R 0.179 --S 22.2"
        ),
    )
    p.add_argument(
        "--Q", type=float, required=True, help="orifice parameter a c/(B u0 sqrt(gamma)) [-]"
    )
    p.add_argument("--R", type=float, required=True, help="bag-height parameter h0 g/u0^2 [-]")
    p.add_argument("--S", type=float, required=True, help="bag-loading parameter B p_a/(M g) [-]")
    p.add_argument(
        "--k", type=float, default=0.0, help="linear fabric stretch, 0 = inextensible [-]"
    )
    p.add_argument("--burst-psi", type=float, default=0.0, help="patch burst pressure, gauge [psi]")
    p.add_argument("--json", action="store_true", help="print JSON instead of a report")
    p.set_defaults(func=_run_solve)


_SOLVE_ROWS = (
    ("N", "peak retardation", "g"),
    ("sigma", "impact speed / descent speed", "-"),
    ("T1", "compression time u0 t1/h0", "-"),
    ("P1", "bag pressure at impact / ambient", "-"),
    ("residual_energy", "residual gas energy / descent KE", "-"),
    ("bounces", "rebounds before impact", ""),
    ("lifted", "lifted again after impact", ""),
)


def _run_solve(args: argparse.Namespace) -> int:
    from .solver import solve

    sol = solve(args.Q, args.R, args.S, k=args.k, burst_psi=args.burst_psi)
    if args.json:
        d = sol.to_dict()
        print(
            json.dumps(
                {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in d.items()},
                indent=2,
            )
        )
    else:
        print(
            f"Q = {sol.Q:g}, R = {sol.R:g}, S = {sol.S:g}, k = {sol.k:g}, "
            f"burst = {sol.burst_psi:g} psi"
        )
        print(f"status: {sol.status.name} ({sol.message})")
        for name, label, unit in _SOLVE_ROWS:
            value = getattr(sol, name)
            text = f"{value:.4f}" if isinstance(value, float) else str(value)
            print(f"  {name:<16} {text:>10} {unit:<3} {label}")
    return 0 if sol.success else 3


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``airbag`` command."""
    parser = argparse.ArgumentParser(
        prog="airbag", description="Design air bag shock absorbers for parachuted loads."
    )
    sub = parser.add_subparsers(dest="command", required=True)
    _add_solve(sub)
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
        0 on success, 2 for bad input, 3 when a landing did not complete.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        print(f"airbag {args.command}: error: {exc}", file=sys.stderr)
        return 2
