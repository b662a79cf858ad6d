"""Where a lookup's time goes: the compiled pipeline and its stages, one thread.

Times 100,000 queries (``--points``) through the compiled pipeline alone
(``Tables._interpolate``, no Python validation): with and without the check points'
correction (``lookup_surplus``) and the per-line read of mixed stencils, and each
interpolation stage alone (the landed side's 5-D table, the bounce line, the burst
threshold), as a share of the whole pipeline measured in the same run. Two query sets:
random useful bags (2,000 of them, repeated), whose stencils do not all stay in the
cache, and one useful bag, jittered, whose stencils do. The baseline is a numba call
with the pipeline's own arguments that does nothing: the floor of one call.

Run it with one numba thread, so that the times are per query and core (from the
repository root):
    NUMBA_NUM_THREADS=1 python -m benchmarks.lookup_stages [--points 100000]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from numba import njit

from airbag_tables import open_tables
from airbag_tables.table.coords import axis_coordinate
from airbag_tables.table.grid import AXES
from airbag_tables.table.interpolation import _pipeline_range, _stage_parallel
from airbag_tables.table.lookup import Tables
from benchmarks import bench_lookup
from tests.sampling import lookup_coordinates, region_sample


def best_of(fn, repeat: int = 5) -> float:
    """Best time of ``fn`` [s], after one call to warm it."""
    fn()
    return bench_lookup.best_of(fn, repeat)


@njit(cache=True)
def _nothing(bt, qb, land, grade, surplus, lines, skip_rough, per_line, b_max,
             log_q_span, log_sk, k_map, span_given, U, out, source, log_qb, p0, p1):  # fmt: skip
    return p1


def _per_call(kernel, tables: Tables, U: np.ndarray) -> float:
    """Time of one call of ``kernel`` with the pipeline's arguments for the first point
    of ``U`` [s]."""
    t = tables
    V = U[:1].copy()
    out, source, log_qb = np.empty((1, 4)), np.empty(1, np.int8), np.empty(1)
    args = (t._bt, t._qb, t._land, t._grade, t._surplus, t._lines, False, True, t._b_max,
            t._log_q_span, t._log_sk, t._k_map, False, V, out, source, log_qb, 0, 1)  # fmt: skip
    n = 20_000

    def calls() -> None:
        for _ in range(n):
            kernel(*args)

    return best_of(calls, 3) / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    args = parser.parse_args()
    tables = open_tables()
    plain = Tables.from_dataset(tables.dataset.drop_vars("lookup_surplus"), Path("plain"))
    st = tables.stages
    n = args.points
    rng = np.random.default_rng(1)
    bags = region_sample(tables, 2000, seed=3, region="useful")
    idx = rng.integers(0, 2000, n)
    cases = {
        "2,000 random useful bags, repeated": {a: bags[a][idx] for a in AXES},
        "one useful bag, jittered (in the cache)": {
            a: np.full(n, bags[a][0]) * (1 + 1e-9 * rng.standard_normal(n)) for a in AXES
        },
    }
    floor = _per_call(_nothing, tables, np.zeros((1, 5)))
    print(f"{n} queries a set, one numba thread, best of 5")
    print(f"baseline: a numba call with the pipeline's arguments, a no-op: {1e6 * floor:.1f} us")
    for label, pts in cases.items():
        U = np.empty((n, 5))
        for j, name in enumerate(AXES):
            lo, hi = tables.range(name)
            U[:, j] = axis_coordinate(tables.grid, name, np.clip(pts[name], lo, hi))
        V = lookup_coordinates(tables, pts)
        V[:, 0] = np.clip(V[:, 0], 0.0, 1.0)
        V[:, 4] = np.clip(V[:, 4], 0.0, 1.0)
        zero = np.zeros(n)
        rows = {
            "pipeline (as a lookup runs it)": lambda u=U: tables._interpolate(u, parallel=False),
            "  without the per-line read": lambda u=U: tables._interpolate(
                u, parallel=False, per_line=False
            ),
            "  without the correction": lambda u=U: plain._interpolate(u, parallel=False),
            "  without either": lambda u=U: plain._interpolate(u, parallel=False, per_line=False),
        }
        for name, stage, W, nq in (
            ("landed-side stage alone (5-D)", st.landed, V, 4),
            ("bounce-line stage alone (4-D)", st.bounce_line, np.c_[zero, V[:, 1:]], 1),
            ("burst-threshold stage alone (3-D)", st.burst_threshold,
             np.c_[zero, V[:, 1:4], zero], 1),
        ):  # fmt: skip
            out, src = np.empty((n, nq)), np.empty(n, dtype=np.int8)

            def one_stage(s=stage, w=W, o=out, c=src) -> None:
                _stage_parallel(s[0], s[1], *s[2], w, o, c)

            rows[name] = one_stage
        times = {name: best_of(fn) for name, fn in rows.items()}
        whole = times["pipeline (as a lookup runs it)"]
        print(f"== {label}")
        for name, t in times.items():
            per = 1e6 * t / n
            print(f"  {name:36s} {t:7.3f} s  {per:6.1f} us a query  {t / whole:5.2f}x the pipeline")
        one = _per_call(_pipeline_range, tables, U)
        label_one = "one point, one call"
        print(f"  {label_one:36s} {1e6 * one:6.1f} us  ({one / floor:.1f}x the call floor)")


if __name__ == "__main__":
    main()
