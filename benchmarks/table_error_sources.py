"""Where the table alone errs on the landed side, and how its error falls with resolution.

The measurements behind the issue "The chart database accurate on its own". Points are
one-stroke landings with 3 <= N <= 25 g (the landed side a data chart draws), drawn as
in ``benchmarks/lookup_accuracy.py --region landed``; the table is looked up with
``refine=False`` and compared with direct solves.

* ``by axis``: points on the table's nodes in four of the lookup's five coordinates
  (xi, log R, log S, k, eta) and uniformly random in the fifth, mapped to bags through
  the table's own burst threshold and bounce line as the lookup maps them back: the
  error that interpolation along each axis alone contributes.
* ``by line stencil``: random landings, split by the 4 x 4 x 4 x 4 stencil of
  (R, S, k, eta) lines their lookup reads: lines on which every orifice of the table
  lands in one stroke (no bounce line above the table's smallest Q; where a heavily
  loaded bag bottoms out on an almost sealed spring), lines with a bounce line, or a
  mixture of both.
* ``by peak``: the same landings split by the peak retardation's branch, at the
  impact (the pressure still rising when the load reaches the ground) or before it,
  and by their line stencil.
* ``--refine S K``: also build a table with S and k axes of S and K nodes (the landed
  side only: the grid cubes' Q and burst axes collapsed to 3 nodes each) and measure
  it on the same points; about 5 minutes for 49 and 9 nodes on 2 cores.

The lookup measured is the shipped one: it reads a stencil that mixes both kinds of
line line by line, each line at the point's own orifice
(``airbag_tables/table/per_line.py``, ``_per_line``), and k in its stretched
coordinate (``airbag_tables/table/coords.py``, ``K_LOAD``).

Run (from the repository root):
    python -m benchmarks.table_error_sources [--points 20000] [--refine 49 9]
"""

from __future__ import annotations

import argparse
import copy
import itertools
import time
from pathlib import Path

import numpy as np

from airbag_tables import open_tables, solve_many
from airbag_tables.table.check import bags_at
from airbag_tables.table.coords import every_orifice_lands
from airbag_tables.table.grid import AXES, DEFAULT_SPEC, Grid
from airbag_tables.table.lookup import Tables
from tests.sampling import in_region, lookup_coordinates, region_sample

COORDS = ("xi", "log R", "log S", "k", "eta")


def errors(tables: Tables, pts: dict[str, np.ndarray], sol) -> dict[str, np.ndarray]:
    """Table-only errors at ``pts`` against the solves ``sol`` (NaN where no value)."""
    look = tables.lookup(*(pts[a] for a in AXES), refine=False)
    bad = ~look.valid
    with np.errstate(invalid="ignore", divide="ignore"):
        out = {
            "N": np.abs(look.N / sol.N - 1),
            "sigma": np.abs(look.sigma - sol.sigma),
            "T1": np.abs(look.T1 - sol.T1),
        }
    for v in out.values():
        v[bad] = np.nan
    return out


def line(label: str, err: dict[str, np.ndarray], mask: np.ndarray | None = None) -> None:
    """One row: count, p99 and max of each error, share above the tolerance in N."""
    m = np.isfinite(err["N"]) if mask is None else mask & np.isfinite(err["N"])
    if not m.any():
        print(f"{label:42} no points")
        return
    e = {k: v[m] for k, v in err.items()}
    print(
        f"{label:42} {m.sum():6d}   N p99 {100 * np.percentile(e['N'], 99):6.2f} % "
        f"max {100 * e['N'].max():6.2f} % (>0.5 %: {100 * np.mean(e['N'] > 0.005):5.1f} %)"
        f"   sigma p99 {np.percentile(e['sigma'], 99):.4f}"
        f"   T1 p99 {np.percentile(e['T1'], 99):.4f}"
    )


def by_axis(tables: Tables, n: int, rng: np.random.Generator) -> None:
    nodes = tables.stages.landed[2]
    print("== by axis: on the nodes in four coordinates, random in the fifth")
    for free in range(5):
        W = np.empty((n, 5))
        for ax, nd in enumerate(nodes):
            W[:, ax] = (
                rng.uniform(nd[0], nd[-1], n) if ax == free else nd[rng.integers(0, len(nd), n)]
            )
        pts = bags_at(tables, W)
        with np.errstate(invalid="ignore"):  # burst beyond b_max too: the cap bends above it
            keep = np.isfinite(pts["Q"]) & tables.inside(pts)
        pts = {a: v[keep] for a, v in pts.items()}
        sol = solve_many(*(pts[a] for a in AXES))
        region = in_region(sol, "landed")
        line(f"  {COORDS[free]} random", errors(tables, pts, sol), region)


def stencil_kinds(tables: Tables, pts: dict[str, np.ndarray]) -> np.ndarray:
    """0: every line of the point's (R, S, k, eta) stencil has a bounce line; 1: none
    has (every orifice of the table lands); 2: both kinds."""
    ds = tables.dataset
    floor = every_orifice_lands(ds["Q_bounce"].values, tables.range("Q")[0])
    st = tables.stages
    n = pts["Q"].size
    V = lookup_coordinates(tables, pts)
    eta = np.clip(V[:, 4], 0, 1)
    coords = [V[:, 1], V[:, 2], V[:, 3], eta]
    starts = []
    for c, nd in zip(coords, st.landed[2][1:], strict=True):
        i = np.clip(np.searchsorted(nd, c, side="right") - 1, 0, len(nd) - 2)
        starts.append(np.clip(i - 1, 0, max(len(nd) - 4, 0)))
    count = np.zeros(n, dtype=int)
    total = 0
    for d in itertools.product(range(4), repeat=4):
        idx = tuple(
            np.minimum(s + dd, floor.shape[j] - 1)
            for j, (s, dd) in enumerate(zip(starts, d, strict=True))
        )
        count += floor[idx]
        total += 1
    return np.where(count == 0, 0, np.where(count == total, 1, 2))


def refined_table(n_s: int, n_k: int, folder: Path) -> Tables:
    """A landed-side table with ``n_s`` S and ``n_k`` k nodes (the rest as the default)."""
    from airbag_tables.table.compute import table_dataset

    spec = copy.deepcopy(DEFAULT_SPEC)
    spec["S"]["num"], spec["k"]["num"] = n_s, n_k
    spec["S_line"] = {"refine_below": 0.0}  # the lookup side on those S and k nodes alone
    spec["k_line"] = {"num": n_k}
    q, b = spec["Q"], spec["burst_psi"]
    spec["Q"] = {"values": [q["start"], 0.45, q["stop"]]}
    spec["burst_psi"] = {"values": [b["start"], 0.5 * (b["start"] + b["stop"]), b["stop"]]}
    t0 = time.perf_counter()
    ds = table_dataset(Grid.from_spec(spec), progress=True)
    print(f"refined table (S {n_s}, k {n_k} nodes) computed in {time.perf_counter() - t0:.0f} s")
    return Tables.from_dataset(ds, folder / f"refined_S{n_s}_k{n_k}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--table", default=None)
    parser.add_argument("--points", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--refine", type=int, nargs=2, metavar=("S", "K"), default=None)
    args = parser.parse_args()
    tables = open_tables(args.table)
    rng = np.random.default_rng(args.seed)
    pts = region_sample(tables, args.points, args.seed, region="landed")
    sol = solve_many(*(pts[a] for a in AXES))
    err = errors(tables, pts, sol)
    print(f"== {args.points} random one-stroke landings, 3 <= N <= 25 g, table only")
    line("  all", err)
    kind = stencil_kinds(tables, pts)
    for k, label in enumerate(("every line with a bounce line", "no line with one", "both kinds")):
        share = np.sum((err["N"] > 0.005) & (kind == k)) / max(np.sum(err["N"] > 0.005), 1)
        line(f"  stencil: {label}", err, kind == k)
        print(f"{'':44}({100 * share:.0f} % of the points off by more than 0.5 % in N)")
    # the peak retardation's branch: at the impact (the pressure still rising at the
    # ground: the peak pressure is the pressure at impact) or before it
    at_impact = np.abs(sol.P_peak - sol.P1) <= 1e-9 * sol.P1
    off = err["N"] > 0.005
    print("== by where the peak retardation is, and the line stencil's kinds")
    for peak, where in ((at_impact, "peak at impact"), (~at_impact, "peak before impact")):
        share = np.sum(off & peak) / max(np.sum(off), 1)
        line(f"  {where}", err, peak)
        print(f"{'':44}({100 * share:.0f} % of the points off by more than 0.5 % in N)")
        for k, label in enumerate(("every line with a bounce line", "no line", "both kinds")):
            line(f"    and {label}", err, peak & (kind == k))
    by_axis(tables, args.points, rng)
    if args.refine:
        fine = refined_table(*args.refine, Path("."))
        print(f"== the same random landings, S {args.refine[0]} and k {args.refine[1]} nodes")
        line("  all", errors(fine, pts, sol))


if __name__ == "__main__":
    main()
