"""Lookup and inversion speed, against plain ``xarray.Dataset.interp`` as the baseline.

Times, warm, on the shipped table: one point through ``Tables.lookup``; a batch of
100,000 random points; the same batch through ``xarray.Dataset.interp`` (linear, the
baseline a user would otherwise pick; it neither masks bounced cells nor interpolates
in log coordinates); and ``Tables.invert`` including its polish by direct solves.
Lookups are timed as they come by default (points in rough cells solved directly) and
table only (``refine=False``).

Run (from the repository root):  python -m benchmarks.bench_lookup
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import xarray as xr

from airbag_tables import Source, open_tables
from airbag_tables.table.grid import AXES
from tests.sampling import random_points


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    t0 = time.perf_counter()
    tables = open_tables()
    mapped = isinstance(tables._land[0].base, np.memmap)
    how = "mapped from the packed cache" if mapped else "read and packed, then cached"
    print(f"open_tables ({how}): {time.perf_counter() - t0:.3f} s")
    rng = np.random.default_rng(0)
    n = 100_000
    pts = random_points(tables, n, rng)
    tables.lookup(1.38, 0.179, 22.2)
    for bag in ((1.38, 0.179, 22.2, 0.1, 2.0), (1.38, 0.179, 22.2, 0.0, 0.0)):
        src = Source(int(tables.lookup(*bag, refine=False).source)).name
        one = best_of(lambda bag=bag: tables.lookup(*bag), 2000)
        one_t = best_of(lambda bag=bag: tables.lookup(*bag, refine=False), 2000)
        print(
            f"one point {bag} ({src}): {one * 1e6:7.1f} us, table only {one_t * 1e6:6.1f} us"
            "   (target <= 50 us)"
        )
    ds = tables.dataset[["N", "sigma", "T1", "residual_energy"]]
    one_x = best_of(lambda: ds.interp(Q=1.38, R=0.179, S=22.2, k=0.1, burst_psi=2.0), 50)
    print(f"one point, xarray.Dataset.interp:   {one_x * 1e6:8.1f} us   ratio {one_x / one:.0f}x")
    rough = np.mean(tables.lookup(*(pts[a] for a in AXES), refine=False).source == Source.ROUGH)
    batch = best_of(lambda: tables.lookup(*(pts[a] for a in AXES)), 5)
    print(
        f"100,000 points, Tables.lookup:      {batch:8.3f} s    (target < 0.2 s; "
        f"{100 * rough:.1f} % in rough cells, solved)"
    )
    batch_t = best_of(lambda: tables.lookup(*(pts[a] for a in AXES), refine=False), 5)
    print(f"  table only (refine=False):        {batch_t:8.3f} s")
    coords = {a: xr.DataArray(pts[a], dims="p") for a in AXES}
    batch_x = best_of(lambda: ds.interp(**coords), 2)
    print(
        f"100,000 points, Dataset.interp:     {batch_x:8.3f} s    ratio {batch_x / batch:.1f}x"
        f" (table only {batch_x / batch_t:.1f}x)"
    )
    # useful bags only: 100,000 of the random points the table calls useful
    many = {a: np.concatenate([pts[a]] * 25) for a in AXES}
    for a in "QRS":  # jittered copies, inside the table
        jitter = np.exp(rng.normal(0.0, 0.01, many[a].size))
        many[a] = np.clip(many[a] * jitter, *tables.range(a))
    use = np.flatnonzero(tables.lookup(*(many[a] for a in AXES), refine=False).useful)[:n]
    upts = {a: many[a][use] for a in AXES}
    rough_u = np.mean(tables.lookup(*(upts[a] for a in AXES), refine=False).source == Source.ROUGH)
    batch_u = best_of(lambda: tables.lookup(*(upts[a] for a in AXES)), 3)
    batch_ut = best_of(lambda: tables.lookup(*(upts[a] for a in AXES), refine=False), 5)
    print(
        f"{use.size:,} useful bags, Tables.lookup:  {batch_u:8.3f} s    "
        f"({100 * rough_u:.1f} % rough, solved); table only {batch_ut:.3f} s"
    )
    # the basic theory's plane (k = 0, weak patch): on the nodes of two axes
    plane = {**pts, "k": np.zeros(n), "burst_psi": np.zeros(n)}
    tables.lookup(*(plane[a] for a in AXES))
    batch0 = best_of(lambda: tables.lookup(*(plane[a] for a in AXES)), 5)
    print(f"100,000 points at k = 0, burst 0:   {batch0:8.3f} s")
    coords0 = {a: xr.DataArray(plane[a], dims="p") for a in AXES}
    batch0_x = best_of(lambda: ds.interp(**coords0), 2)
    print(
        f"  the same, Dataset.interp:         {batch0_x:8.3f} s    ratio {batch0_x / batch0:.1f}x"
    )
    targets = [
        (13.3, 6.0, 0.3, 0.0, 0.0),
        (8.0, 8.0, 0.35, 0.25, 5.0),
        (22.2, 7.5, 0.25, 0.0, 0.0),
        (4.0, 4.0, 0.4, 0.5, 2.0),
    ]
    for S, N, sig, k, b in targets:
        tables.invert(S, N, sig, k, b)
        dt = best_of(lambda S=S, N=N, sig=sig, k=k, b=b: tables.invert(S, N, sig, k, b), 5)
        print(
            f"invert(S={S}, N={N}, sigma={sig}, k={k}, burst={b}): {dt * 1e3:7.1f} ms "
            "(target <= 20 ms)"
        )


if __name__ == "__main__":
    main()
