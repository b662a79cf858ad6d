"""Lookup accuracy: table interpolation against direct solves, in the useful region or
over the whole landed side.

Draws random off-grid points over the whole table (log-uniform in Q, R, S; uniform in
k and burst), keeps those whose direct solve lies in the region (``--region useful``,
the default: 5 <= N <= 14, sigma <= 0.5, T1 <= 3; ``--region landed``: every one-stroke
landing with 3 <= N <= 25 g, the landed side a data chart draws), and prints the
distribution of the lookup error and the share of points solved directly:
relative in N, absolute in sigma and T1; for the default lookup (which solves the
points in cells whose checked error is above half the tolerance) and the table alone
(``refine=False``), and for the table alone the guard the cell check gives it: the
errors in the cells graded smooth and rough, and how many of the points beyond the
tolerance lie in rough cells (which the default lookup solves).

Run (from the repository root):
    python -m benchmarks.lookup_accuracy [--table PATH] [--points 2000] [--chart PNG]
                                         [--k K] [--burst-psi B] [--region landed]

``--chart`` also draws the distributions (the share of points above each error, default
and table only, with the targets) to a PNG or SVG file.
"""

from __future__ import annotations

import argparse

import numpy as np

from airbag_tables import Source, open_tables
from airbag_tables.core.limits import LOOKUP_TOLERANCE, MAX_LOADING_LB_FT2
from airbag_tables.core.units import loading_parameter
from tests.sampling import REGIONS, measure


def report(err: dict[str, np.ndarray], n: int, region: str) -> None:
    """Print the error distribution, over all S, at practical loadings and (landed
    side) in three bands of S."""
    n_valid = int(err["valid"].sum())
    counts = {s.name: int(np.sum(err["source"] == s)) for s in Source}
    print(
        f"{n} {region} points; {n_valid} with values ("
        + ", ".join(f"{k} {v}" for k, v in counts.items() if v)
        + f"), {n - n_valid} flagged invalid; "
        + f"solved directly: {100 * counts['SOLVED'] / n:.1f} %"
    )
    bands = []
    if region == "landed":
        bands = [
            (f"{lo:g} <= S < {hi:g}", (err["S"] >= lo) & (err["S"] < hi))
            for lo, hi in ((0.0, 3.0), (3.0, 10.0), (10.0, np.inf))
        ]
    # S >= 6.05 is a loading below the study's practical limit of 350 lb/ft^2
    s_practical = loading_parameter(mass_lb=MAX_LOADING_LB_FT2, base_area_ft2=1.0)
    for label, mask in (
        ("all S", np.ones_like(err["S"], dtype=bool)),
        (
            f"S >= {s_practical:.2f} (loading <= {MAX_LOADING_LB_FT2:g} lb/ft^2)",
            err["S"] >= s_practical,
        ),
        *bands,
    ):
        print(f"{label}: {int(mask.sum())} points")
        print(f"{'':8} {'median':>9} {'p90':>9} {'p99':>9} {'max':>9}   target p99")
        for name, key in (("N %", "N"), ("sigma", "sigma"), ("T1", "T1")):
            e = err[key][mask]
            scale = 100 if key == "N" else 1
            q = [np.median(e), np.percentile(e, 90), np.percentile(e, 99), e.max()]
            print(
                f"{name:8} "
                + " ".join(f"{v * scale:9.4f}" for v in q)
                + f"   {LOOKUP_TOLERANCE[key] * scale:g}"
            )


def guard(err: dict[str, np.ndarray]) -> None:
    """The cell check as the table alone's guard: its errors in the cells graded smooth
    (which the default lookup serves from the table) and rough, and the share of the
    points beyond the tolerance that lie in rough cells (which it solves)."""
    rough = err["source"][err["valid"]] == Source.ROUGH
    print(f"the cell check as the guard: {100 * rough.mean():.1f} % of the points in rough cells")
    print(f"{'':8} {'smooth p99':>10} {'max':>10} {'rough p99':>10} {'max':>10}   "
          "beyond the tolerance: in rough cells")  # fmt: skip
    for name, key in (("N %", "N"), ("sigma", "sigma"), ("T1", "T1")):
        e = err[key]
        scale = 100 if key == "N" else 1
        cols = []
        for part in (~rough, rough):
            cols += [np.percentile(e[part], 99), e[part].max()] if part.any() else [np.nan] * 2
        miss = e > LOOKUP_TOLERANCE[key]
        caught = f"{int((miss & rough).sum())} of {int(miss.sum())}"
        print(f"{name:8} " + " ".join(f"{v * scale:10.4f}" for v in cols) + f"   {caught}")


def chart(errors: dict[str, dict[str, np.ndarray]], path: str, region: str) -> None:
    """Exceedance curves of the three errors, one panel each, with the targets."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), layout="constrained")
    units = {"N": ("relative error in N [%]", 100), "sigma": ("error in sigma [-]", 1),
             "T1": ("error in T1 [-]", 1)}  # fmt: skip
    for ax, (key, (label, scale)) in zip(axes, units.items(), strict=True):
        for title, err in errors.items():
            e = np.sort(err[key]) * scale
            share = 1.0 - np.arange(e.size) / e.size
            ax.loglog(np.maximum(e, 1e-9 * scale), share, label=title)
        ax.axvline(LOOKUP_TOLERANCE[key] * scale, color="k", ls="--", lw=1, label="target")
        ax.axhline(0.01, color="0.5", ls=":", lw=1, label="1 % of points")
        ax.set_xlabel(label)
        ax.set_ylim(3e-4, 1.2)
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("share of points with a larger error")
    axes[0].legend(loc="lower left", fontsize=8)
    n = next(iter(errors.values()))["N"].size
    what = "useful bags" if region == "useful" else "one-stroke landings, 3-25 g"
    fig.suptitle(f"Lookup error at {n} random {what} (all S, k, burst) against direct solves")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"chart written to {path}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--table", default=None)
    parser.add_argument("--points", type=int, default=2000)
    parser.add_argument("--chart", default=None, help="also draw the distributions (PNG/SVG)")
    parser.add_argument("--k", type=float, default=None, help="hold k fixed (e.g. 0)")
    parser.add_argument("--burst-psi", type=float, default=None, help="hold the burst fixed")
    parser.add_argument("--region", choices=REGIONS, default="useful")
    args = parser.parse_args()
    tables = open_tables(args.table)
    fixed = {a: v for a, v in (("k", args.k), ("burst_psi", args.burst_psi)) if v is not None}
    errors = {}
    for refine, title in ((True, "lookup (default)"), (False, "table only (refine=False)")):
        print(f"== {title}" + "".join(f", {a} = {v:g}" for a, v in fixed.items()))
        errors[title] = measure(tables, args.points, refine=refine, fixed=fixed, region=args.region)
        report(errors[title], args.points, args.region)
        if not refine:
            guard(errors[title])
        print()
    if args.chart:
        chart(errors, args.chart, args.region)


if __name__ == "__main__":
    main()
