"""Lookup and inversion speed, against plain ``xarray.Dataset.interp`` as the baseline.

Times, warm, on the shipped table: one point through ``Tables.lookup``; a batch of
100,000 random points; the same batch through ``xarray.Dataset.interp`` (linear, the
baseline a user would otherwise pick; it neither masks bounced cells nor interpolates
in log coordinates); and ``Tables.invert`` including its polish by direct solves.

Run:  python benchmarks/bench_lookup.py
"""

from __future__ import annotations

import time

import numpy as np
import xarray as xr

from airbag_tables import open_tables
from airbag_tables.grid import AXES


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    t0 = time.perf_counter()
    tables = open_tables()
    print(f"open_tables (read and pack the file): {time.perf_counter() - t0:.2f} s")
    rng = np.random.default_rng(0)
    n = 100_000
    pts = {}
    for a in tables.grid.axes:
        lo, hi = a.values[0], a.values[-1]
        pts[a.name] = (
            np.exp(rng.uniform(np.log(lo), np.log(hi), n))
            if a.scale == "log"
            else rng.uniform(lo, hi, n)
        )
    tables.lookup(1.38, 0.179, 22.2)
    one = best_of(lambda: tables.lookup(1.38, 0.179, 22.2, 0.1, 2.0), 2000)
    print(f"one point, Tables.lookup:           {one * 1e6:8.1f} us   (target <= 50 us)")
    ds = tables.dataset[["N", "sigma", "T1", "residual_energy"]]
    one_x = best_of(lambda: ds.interp(Q=1.38, R=0.179, S=22.2, k=0.1, burst_psi=2.0), 50)
    print(f"one point, xarray.Dataset.interp:   {one_x * 1e6:8.1f} us   ratio {one_x / one:.0f}x")
    batch = best_of(lambda: tables.lookup(*(pts[a] for a in AXES)), 5)
    print(f"100,000 points, Tables.lookup:      {batch:8.3f} s    (target < 0.2 s)")
    coords = {a: xr.DataArray(pts[a], dims="p") for a in AXES}
    batch_x = best_of(lambda: ds.interp(**coords), 2)
    print(f"100,000 points, Dataset.interp:     {batch_x:8.3f} s    ratio {batch_x / batch:.1f}x")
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
