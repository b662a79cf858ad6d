"""Random bags of a region and the lookup's errors there: a sample both the tests and
the accuracy benchmark draw (``python -m benchmarks.lookup_accuracy``).

Points are drawn over the whole table (log-uniform in Q, R, S; uniform in k and burst)
and kept where a direct solve lies in the region:

* ``"useful"``: the study's useful region (5 <= N <= 14, sigma <= 0.5, T1 <= 3);
* ``"landed"``: the landed side a data chart draws, one-stroke landings with
  N in :data:`airbag_tables.core.limits.CHART_N_RANGE` (3-25 g).

The lookup is compared with those direct solves.
"""

from __future__ import annotations

import numpy as np

from airbag_tables import Status, solve_many
from airbag_tables.core.limits import CHART_N_RANGE, USEFUL
from airbag_tables.table.grid import AXES

REGIONS: tuple[str, ...] = ("useful", "landed")


def in_region(sol, region: str) -> np.ndarray:
    """True where direct solves ``sol`` lie in ``region`` (module doc)."""
    landed = sol.status == Status.LANDED
    if region == "useful":
        return landed & USEFUL.contains(sol.N, sol.sigma, sol.T1)
    if region == "landed":
        lo, hi = CHART_N_RANGE
        with np.errstate(invalid="ignore"):
            return landed & (sol.bounces == 0) & (sol.N >= lo) & (sol.N <= hi)
    msg = f"region must be one of {REGIONS}, got {region!r}"
    raise ValueError(msg)


def random_points(tables, n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """``n`` random points over the whole table: log-uniform along the log-scaled axes
    (Q, R, S), uniform along the others (k, burst)."""
    pts = {}
    for a in tables.grid.axes:
        lo, hi = a.values[0], a.values[-1]
        pts[a.name] = (
            np.exp(rng.uniform(np.log(lo), np.log(hi), n))
            if a.scale == "log"
            else rng.uniform(lo, hi, n)
        )
    return pts


def region_sample(
    tables, n: int, seed: int, fixed=None, region: str = "useful"
) -> dict[str, np.ndarray]:
    """``n`` random points whose direct solve lies in ``region``.

    ``fixed`` maps axis names to values held fixed (``{"k": 0.0, "burst_psi": 0.0}``).
    """
    fixed = fixed or {}
    rng = np.random.default_rng(seed)
    pts: dict[str, list[np.ndarray]] = {a: [] for a in AXES}
    have = 0
    while have < n:
        m = 20 * n if region == "useful" else 4 * n
        draw = {}
        for a in tables.grid.axes:
            lo, hi = a.values[0], a.values[-1]
            if a.name in fixed:
                draw[a.name] = np.full(m, float(fixed[a.name]))
            elif a.scale == "log":
                draw[a.name] = np.exp(rng.uniform(np.log(lo), np.log(hi), m))
            else:
                draw[a.name] = rng.uniform(lo, hi, m)
        ok = in_region(solve_many(*(draw[a] for a in AXES)), region)
        for a in AXES:
            pts[a].append(draw[a][ok])
        have += int(ok.sum())
    return {a: np.concatenate(v)[:n] for a, v in pts.items()}


def burst_thresholds(tables, pts: dict[str, np.ndarray]) -> np.ndarray:
    """The table's burst threshold ``b*`` [psi] at bags ``pts`` (its interpolation over
    R, S, k, as a lookup reads it)."""
    from airbag_tables.table.interpolation import _stage_parallel

    n = pts["Q"].size
    V = np.stack([np.zeros(n), np.log(pts["R"]), np.log(pts["S"]), pts["k"], np.zeros(n)], -1)
    out, src = np.empty((n, 1)), np.empty(n, dtype=np.int8)
    bt = tables.stages.burst_threshold
    _stage_parallel(bt[0], bt[1], *bt[2], V, out, src)
    return np.exp(out[:, 0])


def lookup_coordinates(tables, pts: dict[str, np.ndarray]) -> np.ndarray:
    """The lookup's coordinates of bags ``pts``, through the table's own burst threshold
    and bounce line (as a lookup maps them; the inverse is
    :func:`airbag_tables.table.check.bags_at`): shape (n, 5), ``xi``, log R, log S, k,
    ``eta``, unclipped (``xi`` < 0 or NaN beyond the bounce line, ``eta`` > 1 for a
    patch that never bursts)."""
    from airbag_tables.table.coords import burst_caps, xi_of
    from airbag_tables.table.interpolation import _stage_parallel

    st = tables.stages
    n = pts["Q"].size
    V = np.stack([np.zeros(n), np.log(pts["R"]), np.log(pts["S"]), pts["k"], np.zeros(n)], -1)
    out, src = np.empty((n, 1)), np.empty(n, dtype=np.int8)
    qb = st.bounce_line
    cap = burst_caps(burst_thresholds(tables, pts), st.b_max)
    with np.errstate(invalid="ignore", divide="ignore"):
        V[:, 4] = np.where(pts["burst_psi"] > 0, pts["burst_psi"] / cap, 0.0)
    eta = V[:, 4].copy()
    V[:, 4] = np.clip(eta, 0.0, 1.0)
    _stage_parallel(qb[0], qb[1], *qb[2], V, out, src)
    V[:, 0] = xi_of(np.log(pts["Q"]), out[:, 0], st.log_q_max)
    V[:, 4] = eta
    return V


def measure(
    tables, n: int, seed: int = 11, refine: bool = True, fixed=None, region: str = "useful"
) -> dict[str, np.ndarray]:
    """Errors of the lookup at ``n`` points of ``region``: N relative, sigma and T1
    absolute; with the points' S and the lookup's sources."""
    pts = region_sample(tables, n, seed, fixed, region)
    sol = solve_many(*(pts[a] for a in AXES))
    look = tables.lookup(*(pts[a] for a in AXES), refine=refine)
    valid = look.valid
    return {
        "valid": valid,
        "source": look.source,
        "S": pts["S"][valid],
        "N": np.abs(look.N / sol.N - 1)[valid],
        "sigma": np.abs(look.sigma - sol.sigma)[valid],
        "T1": np.abs(look.T1 - sol.T1)[valid],
    }
