"""The lookup and inverse design on the shipped table."""

from __future__ import annotations

import itertools
import shutil

import numpy as np
import pytest

from airbag_tables import Source, Status, open_tables, solve, solve_many
from airbag_tables.core.limits import LOOKUP_TOLERANCE, N_ERROR_FLOOR_G
from airbag_tables.table.check import cell_midpoints
from airbag_tables.table.coords import CAP_BEND, burst_caps
from airbag_tables.table.grid import AXES, DEFAULT_GRID
from airbag_tables.table.location import packaged_table
from airbag_tables.table.schema import GRADE_SCALE, GRADE_UNCHECKED, SCHEMA_VERSION

from .conftest import burst_cap_psi, check_rough_point_is_solved
from .sampling import (
    burst_thresholds,
    lookup_coordinates,
    measure,
    random_points,
    region_sample,
)


@pytest.fixture(scope="module")
def tables():
    return open_tables()


def test_shipped_table_matches_the_package(tables) -> None:
    # its numbers are this code's: tests/test_fingerprint.py
    assert tables.path == packaged_table()
    assert int(tables.dataset.attrs["schema_version"]) == SCHEMA_VERSION
    assert tables.grid.digest == DEFAULT_GRID.digest


def test_shipped_table_equals_fresh_solves(tables) -> None:
    # shipped data never drifts from the code: 300 random cells solved again
    rng = np.random.default_rng(2026)
    cells = rng.choice(DEFAULT_GRID.size, 300, replace=False)
    idx = np.unravel_index(cells, DEFAULT_GRID.shape)
    pts = [a.array[i] for a, i in zip(DEFAULT_GRID.axes, idx, strict=True)]
    sol = solve_many(*pts)
    ds = tables.dataset
    np.testing.assert_array_equal(ds.status.values[idx], sol.status)
    np.testing.assert_array_equal(ds.bounces.values[idx], sol.bounces)
    for name in ("N", "sigma", "T1", "P1", "residual_energy"):
        np.testing.assert_array_equal(ds[name].values[idx], getattr(sol, name).astype(np.float32))


def _float32_copy(x: np.ndarray) -> np.ndarray:
    """``x`` as the lookup holds it: its log rounded to float32."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.exp(np.log(x).astype(np.float32).astype(np.float64))


def test_lookup_reproduces_the_landed_table_nodes(tables) -> None:
    # at a node of the landed-side table, Q = Q_b (Q_max / Q_b)^xi, the lookup returns
    # the stored cell (up to float32 storage and the log transform)
    ds = tables.dataset
    # the point placed on the lookup's own copies of log Q_b and log b* (float32; the
    # file holds them in float64): sigma at the bounce line goes as a square root of
    # the distance from it, and next to the burst threshold the values are steep in the
    # burst pressure, so a few 1e-8 in either moves them by a few 1e-6
    qb = _float32_copy(ds.Q_bounce.values)
    bt = _float32_copy(ds.burst_threshold_psi.values)
    q_max = DEFAULT_GRID.axis("Q").values[-1]
    b_max = DEFAULT_GRID.axis("burst_psi").values[-1]
    # a line's burst pressure: eta times the cap; above b_max (on lines with b* > b_max
    # the cap bends up to 1.25 b_max) the line lies beyond the table's burst range,
    # where no lookup is asked
    burst = ds.eta.values * np.vectorize(burst_cap_psi)(bt, b_max, CAP_BEND)[..., None]
    lines = np.argwhere(np.isfinite(qb) & (burst <= b_max))[::997]
    n_valid = 0
    for line in lines:
        i, j, m, e = line
        R, k = DEFAULT_GRID.axis("R").values[i], DEFAULT_GRID.line_k[m]
        S = DEFAULT_GRID.line_s[j]  # the lookup side's loading nodes
        b = burst[i, j, m, e]
        q = qb[tuple(line)]
        Q = np.minimum(q * (q_max / q) ** ds.xi.values, q_max)
        res = tables.lookup(Q, R, S, k, b, refine=False)
        sel = (slice(None), *line)
        ok = res.valid
        n_valid += int(ok.sum())
        for name in ("N", "sigma", "T1"):
            np.testing.assert_allclose(
                getattr(res, name)[ok], ds[f"{name}_landed"].values[sel][ok], rtol=1e-6, atol=1e-7
            )
    assert n_valid > 0.5 * len(lines) * ds.sizes["xi"]


def _measure(tables, n, seed, refine):
    return measure(tables, n, seed=seed, refine=refine)


@pytest.fixture(scope="module")
def default_errors(tables):
    return _measure(tables, 400, seed=5, refine=True)


def test_lookup_accuracy_against_direct_solves(default_errors) -> None:
    # Off-grid points whose direct solve is a useful bag (5 <= N <= 14, sigma <= 0.5,
    # T1 <= 3), over all S, k and burst: the 99th percentiles (docs/measurements.md:
    # measured on 2,000 points).
    err = default_errors
    assert err["valid"].mean() > 0.97
    tol = LOOKUP_TOLERANCE
    for name in ("N", "sigma", "T1"):
        assert np.percentile(err[name], 99) <= tol[name], name
    solved = err["source"][err["valid"]] == Source.SOLVED
    # docs/measurements.md: 17 % of useful bags are solved (23 % before the smooth burst cap, 34 %
    # when every cell the interpolation alone is rough in was solved, before the re-check)
    assert 0.1 < solved.mean() < 0.35


def test_interpolated_points_alone_meet_the_tolerance(default_errors) -> None:
    # The percentile over the points the lookup interpolates: the solved ones have no
    # error at all and would flatter it.
    err = default_errors
    solved = err["source"][err["valid"]] == Source.SOLVED
    tol = LOOKUP_TOLERANCE
    for name in ("N", "sigma", "T1"):
        assert np.percentile(err[name][~solved], 99) <= tol[name], name


def test_table_only_lookup_accuracy(tables) -> None:
    # The same measurement without the refinement. Measured (docs/measurements.md, an
    # early release):
    # medians 0.02 % in N, 0.0001 in sigma, 0.0005 in T1; p99 3.3 %, 0.053, 0.033 over
    # all S (this release: 0.78 %, 0.015, 0.018). These bounds are that early
    # measurement with a margin for the smaller sample, so a worse table or
    # interpolator fails here; and the cells it marks rough hold most of the tail.
    err = _measure(tables, 300, seed=5, refine=False)
    assert np.median(err["N"]) < 0.001
    assert np.median(err["sigma"]) < 0.0005
    assert np.median(err["T1"]) < 0.002
    assert np.percentile(err["N"], 99) < 0.06
    assert np.percentile(err["sigma"], 99) < 0.07
    assert np.percentile(err["T1"], 99) < 0.06
    tol = LOOKUP_TOLERANCE
    src = err["source"][err["valid"]]
    bad = (err["N"] > tol["N"]) | (err["sigma"] > tol["sigma"]) | (err["T1"] > tol["T1"])
    # (the surplus also mends points outside rough cells, and the re-check grades the
    # table with it: 89-93 % of the tail in them, measured, 97 % before the surplus)
    assert np.mean(src[bad] == Source.ROUGH) > 0.85
    assert np.mean(src == Source.ROUGH) < 0.6


def test_the_burst_cap_is_the_threshold_below_b_max_and_bends_smoothly_above() -> None:
    # The cap (the burst pressure at eta = 1) against its definition written out in
    # the tests: b* itself up to b_max, then a bend of continuous slope and curvature,
    # never below b_max nor above b*, tending to (1 + CAP_BEND) b_max.
    b_max = 10.0
    b = np.concatenate([np.linspace(0.5, 40.0, 397), [10.0, 1e3, 1e300]])
    cap = burst_caps(b, b_max)
    ref = np.array([burst_cap_psi(x, b_max, CAP_BEND) for x in b])
    np.testing.assert_allclose(cap, ref, rtol=1e-14, atol=0)
    below = b <= b_max
    assert np.array_equal(cap[below], b[below])
    assert np.all(cap[~below] >= b_max)
    assert np.all(cap[~below] <= b[~below])
    assert cap[-1] == pytest.approx((1 + CAP_BEND) * b_max, rel=1e-12)
    # one-sided first and second differences at b_max agree (C2): the old min() had a
    # slope of 1 below and 0 above
    h = 1e-3
    lo, mid, hi = burst_caps(np.array([b_max - h, b_max, b_max + h]), b_max)
    assert (mid - lo) / h == pytest.approx((hi - mid) / h, abs=1e-3)
    d2_hi = (burst_caps(np.array([b_max + 2 * h]), b_max)[0] - 2 * hi + mid) / h**2
    assert abs(d2_hi) < 0.1  # 0 on the linear side; O(h / CAP_BEND^2) on the bend
    assert burst_caps(np.array([3.0]), 0.0)[0] == 0.0  # a grid without a patch


def test_where_the_burst_threshold_passes_b_max_the_table_alone_is_accurate(tables) -> None:
    # Useful bags on lines whose burst threshold b* lies near the grid's largest burst
    # pressure (8-12.5 psi, b_max 10): with eta over min(b*, b_max) the table alone
    # kinked there (3,000 useful bags: 9.1 % of these outside the tolerance, T1 p99
    # 0.026); over the smooth cap none was (T1 p99 0.0049). Against direct solves.
    pts = region_sample(tables, 2500, seed=23, region="useful")
    bstar = burst_thresholds(tables, pts)
    near = (bstar >= 8.0) & (bstar < 12.5)
    pts = {a: v[near] for a, v in pts.items()}
    assert near.sum() >= 300
    sol = solve_many(*(pts[a] for a in AXES))
    look = tables.lookup(*(pts[a] for a in AXES), refine=False)
    ok = look.valid
    assert ok.mean() > 0.98
    tol = LOOKUP_TOLERANCE
    err = {
        "N": np.abs(look.N / sol.N - 1)[ok],
        "sigma": np.abs(look.sigma - sol.sigma)[ok],
        "T1": np.abs(look.T1 - sol.T1)[ok],
    }
    for name, e in err.items():
        assert np.percentile(e, 99) <= tol[name], (name, np.percentile(e, 99))
        assert e.max() <= 2 * tol[name], (name, e.max())


def test_at_the_top_of_the_burst_axis_the_lookup_is_graded_as_just_under_it(tables) -> None:
    # On lines whose burst threshold lies above 10 psi, the table's largest burst
    # pressure lies inside a cell along eta. Checked at points above 10 psi, outside the
    # table, such a cell failed and a lookup solved every query in it: 95 % of the
    # one-stroke landings of this plane at exactly 10 psi, against 11 % at 9.7 psi. The
    # check now takes such points in the cell's part under 10 psi. The points not solved
    # are within the tolerance of direct solves (p99; max within twice it).
    q, r = np.meshgrid(np.geomspace(0.3, 4.0, 40), np.geomspace(0.05, 0.5, 40))
    q, r = q.ravel(), r.ravel()
    b_max = DEFAULT_GRID.axis("burst_psi").values[-1]
    share = {}
    for burst in (0.97 * b_max, b_max):
        look = tables.lookup(q, r, 13.3, 0.0, burst, refine=False)
        with np.errstate(invalid="ignore"):
            drawn = look.valid & (look.N >= 3.0) & (look.N <= 25.0)
        assert drawn.sum() > 400
        share[burst] = np.mean(look.source[drawn] == Source.ROUGH)
    assert share[b_max] < 0.3, share
    assert share[b_max] < share[0.97 * b_max] + 0.15, share
    served = drawn & (look.source != Source.ROUGH)
    sol = solve_many(q[served], r[served], 13.3, 0.0, b_max)
    ok = sol.status == Status.LANDED
    assert ok.mean() > 0.9
    tol = LOOKUP_TOLERANCE
    err = {
        "N": np.abs(look.N[served] / sol.N - 1)[ok],
        "sigma": np.abs(look.sigma[served] - sol.sigma)[ok],
        "T1": np.abs(look.T1[served] - sol.T1)[ok],
    }
    for name, e in err.items():
        assert np.percentile(e, 99) <= tol[name], (name, np.percentile(e, 99))
        assert e.max() <= 2 * tol[name], (name, e.max())


@pytest.fixture(scope="module")
def plain(tables):
    """The shipped table without the check points' surplus: its interpolation alone,
    graded as such."""
    from pathlib import Path

    from airbag_tables.table.lookup import Tables

    ds = tables.dataset
    plain = ds.drop_vars("lookup_surplus").assign(lookup_grade=ds["interpolation_grade"])
    return Tables.from_dataset(plain, Path("plain"))


def test_cell_grades_are_the_midpoint_errors(tables, plain) -> None:
    # The stored interpolation grade of a cell against independent solves at its check
    # points: its midpoint, and on the k = 0 and no-patch faces the face's midpoint too
    # (the grade is the largest error over them), of the interpolation before the
    # surplus (which makes the table exact there: the next test). Cells picked among
    # those on the k = 0 face and among the rest.
    cells, points, _ = cell_midpoints(tables)
    grade = tables.dataset["interpolation_grade"].values
    assert grade.shape == tables.cell_shape
    key = np.ravel_multi_index(tuple(cells.T), tables.cell_shape)
    rng = np.random.default_rng(3)
    unique = np.unique(key)
    on_k0 = np.unravel_index(unique, tables.cell_shape)[3] == 0
    pick = np.concatenate(
        [
            rng.choice(unique[on_k0], 150, replace=False),
            rng.choice(unique[~on_k0], 150, replace=False),
        ]
    )
    tol = LOOKUP_TOLERANCE
    checked, faces = 0, 0
    for cell in pick:
        rows = np.flatnonzero(key == cell)
        g = grade.flat[cell]
        bags = {a: points[a][rows] for a in AXES}
        if not (g < 250 and np.all(np.isfinite(bags["Q"]))):
            continue
        if not np.all(tables.inside(bags)):  # Q, or a face point's burst, beyond the table
            continue
        look = plain.lookup(*(bags[a] for a in AXES), refine=False)
        ratio = []
        for i in range(rows.size):
            sol = solve(
                bags["Q"][i], bags["R"][i], bags["S"][i], k=bags["k"][i],
                burst_psi=bags["burst_psi"][i],
            )  # fmt: skip
            ratio.append(
                max(
                    abs(look.N[i] - sol.N) / max(abs(sol.N), N_ERROR_FLOOR_G) / tol["N"],
                    abs(look.sigma[i] - sol.sigma) / tol["sigma"],
                    abs(look.T1[i] - sol.T1) / tol["T1"],
                )
            )
        assert abs(g - np.ceil(GRADE_SCALE * max(ratio))) <= 1, (cell, g, ratio)
        checked += 1
        faces += rows.size > 1
    assert checked > 150
    assert faces > 60
    # every cell with a one-stroke landing at a corner is checked, the others are not
    # (in the default table every cell has one), and no grade is beyond the codes
    lands = tables.dataset["status_landed"].values == Status.LANDED
    for ax in range(lands.ndim):
        lands = np.logical_or(np.delete(lands, -1, axis=ax), np.delete(lands, 0, axis=ax))
    np.testing.assert_array_equal(grade == GRADE_UNCHECKED, ~lands)
    assert np.all((grade <= 250) | (grade >= GRADE_UNCHECKED))


def _recheck_coordinates(tables, cell: np.ndarray) -> np.ndarray:
    """The re-check points of ``cell`` in lookup coordinates, worked out here: 1/4 or
    3/4 of the way along each axis, alternating from one cell to the next, the opposite
    point, and their projections on the k = 0 and no-patch faces for a cell on them."""
    nodes = tables.stages.landed[2]
    first = np.where((cell + np.arange(5)) % 2 == 0, 0.25, 0.75)
    on = [ax for ax in (3, 4) if len(nodes[ax]) > 1 and nodes[ax][0] == 0.0 and cell[ax] == 0]
    out = []
    for t in (first, 1.0 - first):
        w = np.array(
            [
                nd[i] if len(nd) == 1 else nd[i] + t[ax] * (nd[i + 1] - nd[i])
                for ax, (nd, i) in enumerate(zip(nodes, cell, strict=True))
            ]
        )
        for r in range(len(on) + 1):
            for faces in itertools.combinations(on, r):
                wf = w.copy()
                wf[list(faces)] = 0.0
                out.append(wf)
    return np.array(out)


def _k_face_coordinates(tables, cell: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The middles of ``cell``'s k faces checked with its re-check, in lookup coordinates,
    worked out here, for a cell whose cell above along k is not re-checked: its first k
    node's face past the first cell along k and its last node's face, each with its
    projection on the no-patch face for a cell on it; and that they lie on faces
    (outside the table, they do not count)."""
    nodes = tables.stages.landed[2]
    mid = np.array([nd[i] if len(nd) == 1 else 0.5 * (nd[i] + nd[i + 1])
                    for nd, i in zip(nodes, cell, strict=True)])  # fmt: skip
    out = []
    for j in (cell[3], cell[3] + 1):
        if j == 0:  # the k = 0 face: checked with the midpoints
            continue
        w = mid.copy()
        w[3] = nodes[3][j]
        out.append(w)
        if cell[4] == 0 and len(nodes[4]) > 1 and nodes[4][0] == 0.0:
            wf = w.copy()
            wf[4] = 0.0
            out.append(wf)
    return np.array(out).reshape(-1, 5), np.ones(len(out), dtype=bool)


def _under_the_top_burst(tables, cell: np.ndarray, W: np.ndarray, bags: dict, bags_at) -> dict:
    """The bags at points ``W`` of ``cell``, a point whose burst pressure lies above
    the table's largest (where the line's cap bends beyond it) taken instead at the same
    fraction of the way along eta through the cell's part under it, where there is one."""
    nd = tables.stages.landed[2][4]
    lo, hi = nd[cell[4]], nd[cell[4] + 1]
    V = W.copy()
    for i in np.flatnonzero(bags["burst_psi"] > tables.stages.b_max):
        eta_top = min(hi, W[i, 4] * tables.stages.b_max / bags["burst_psi"][i] * (1 - 1e-12))
        if eta_top > lo:
            V[i, 4] = lo + (W[i, 4] - lo) / (hi - lo) * (eta_top - lo)
    return bags_at(tables, V)


def test_rechecked_cells_are_graded_by_the_served_table(tables) -> None:
    # A cell the interpolation alone is rough in was solved again at two re-check
    # points; its lookup grade is the error there of the table as a lookup serves it
    # (the surplus added), against independent solves here. A re-check point above the
    # table's largest burst pressure is taken at the same fraction of the cell's part
    # under it. A re-check point outside the table fails its cell (255), as a midpoint
    # outside does, unless it lies on a face. Every cell not re-checked keeps its
    # interpolation grade.
    from airbag_tables.table.check import bags_at
    from airbag_tables.table.interpolation import ROUGH_GRADE

    ds = tables.dataset
    first, grade = ds["interpolation_grade"].values, ds["lookup_grade"].values
    rechecked = (first > ROUGH_GRADE) & (first <= 250)
    # a re-checked cell's k faces grade the cells beside it along k too (the faces they
    # share); an unchecked cell is graded by those faces alone
    above, below = np.zeros_like(rechecked), np.zeros_like(rechecked)
    above[:, :, :, :-1] = rechecked[:, :, :, 1:]
    below[:, :, :, 1:] = rechecked[:, :, :, :-1]
    alone = ~rechecked & ~above & ~below
    np.testing.assert_array_equal(grade[alone], first[alone])
    beside = ~rechecked & (above | below) & (first != GRADE_UNCHECKED)
    assert np.all(grade[beside] >= first[beside])
    assert np.any(grade[beside] > first[beside])
    # the surplus mends a quarter of them (docs/measurements.md: 26 %)
    assert 0.15 < np.mean(grade[rechecked] <= ROUGH_GRADE) < 0.6
    cells = np.argwhere(rechecked & ~above)  # graded by their own points alone
    rng = np.random.default_rng(8)
    tol = LOOKUP_TOLERANCE
    graded, on_face, outside = 0, 0, 0
    for cell in cells[rng.permutation(len(cells))[:3000]]:
        if graded >= 150 and outside >= 3:
            break
        W = _recheck_coordinates(tables, cell)
        face = np.arange(len(W)) % (len(W) // 2) > 0  # each point, then its face points
        on_k0_or_no_patch = len(W) > 2
        Wk, on_k = _k_face_coordinates(tables, cell)
        W, face = np.concatenate([W, Wk]), np.concatenate([face, on_k])
        bags = _under_the_top_burst(tables, cell, W, bags_at(tables, W), bags_at)
        with np.errstate(invalid="ignore"):
            inside = np.isfinite(bags["Q"]) & tables.inside(bags)
        g = grade[tuple(cell)]
        if np.any(~inside & ~face):
            assert g == 255, (cell, g)
            outside += 1
            continue
        if not inside.all():
            continue
        look = tables.lookup(*(bags[a] for a in AXES), refine=False)
        sols = [
            solve(*(float(bags[a][i]) for a in AXES[:3]), k=bags["k"][i], burst_psi=b)
            for i, b in enumerate(bags["burst_psi"])
        ]
        if not (look.valid.all() and all(s.status == Status.LANDED for s in sols)):
            continue
        ratio = max(
            max(
                abs(look.N[i] - s.N) / max(abs(s.N), N_ERROR_FLOOR_G) / tol["N"],
                abs(look.sigma[i] - s.sigma) / tol["sigma"],
                abs(look.T1[i] - s.T1) / tol["T1"],
            )
            for i, s in enumerate(sols)
        )
        assert abs(g - min(np.ceil(GRADE_SCALE * ratio), 250)) <= 1, (cell, g, ratio)
        graded += 1
        on_face += on_k0_or_no_patch
    assert graded >= 150
    assert on_face > 25
    assert outside >= 3


def _complete_cells(surplus: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Cells whose every check point has a surplus (the midpoint; on the k = 0 and
    no-patch faces the face's and their edge's too), worked out from the stored array."""
    i0, i1, i2, kc, ec = cells.T
    has = np.isfinite(surplus[..., 0])
    ok = has[i0, i1, i2, kc + 1, ec + 1]
    ok &= (kc > 0) | has[i0, i1, i2, 0, ec + 1]
    ok &= (ec > 0) | has[i0, i1, i2, kc + 1, 0]
    ok &= (kc > 0) | (ec > 0) | has[i0, i1, i2, 0, 0]
    return ok


def test_the_surplus_makes_the_check_points_exact(tables, plain) -> None:
    # The table alone returns the direct solve at every check point of a cell whose
    # check points all landed (the surplus forms reproduce each of them), and the
    # interpolation before it did not: 3,000 random check points, a third of them on
    # the k = 0 or no-patch faces, solved here.
    cells, points, faces = cell_midpoints(tables)
    surplus = tables.dataset["lookup_surplus"].values
    assert surplus.shape == (*tables.cell_shape[:3], *(n + 1 for n in tables.cell_shape[3:]), 4)
    with np.errstate(invalid="ignore"):
        inside = np.isfinite(points["Q"]) & (points["Q"] >= tables.range("Q")[0])
    usable = inside & _complete_cells(surplus, cells)
    face = faces.any(axis=1)
    assert np.all(points["k"][faces[:, 0]] == 0)
    assert np.all(points["burst_psi"][faces[:, 1]] == 0)
    rng = np.random.default_rng(29)
    pick = np.concatenate(
        [
            rng.choice(np.flatnonzero(usable & face), 1000, replace=False),
            rng.choice(np.flatnonzero(usable & ~face), 2000, replace=False),
        ]
    )
    bags = [points[a][pick] for a in AXES]
    sol = solve_many(*bags)
    look = tables.lookup(*bags, refine=False)
    before = plain.lookup(*bags, refine=False)
    landed = (sol.status == 0) & look.valid
    assert landed.mean() > 0.95
    # the surplus is stored to 14 significant bits (6e-5 of itself): sigma, from sigma^2,
    # is then off by up to about 1.4e-5 where it is small, and N, from log(N + 1), by
    # more than 2e-5 of itself below 1 g (N's error as the check grades it)
    N_scale = np.maximum(np.abs(sol.N), N_ERROR_FLOOR_G)
    assert (np.abs(look.N - sol.N) / N_scale)[landed].max() < 2e-5
    assert np.abs(look.sigma - sol.sigma)[landed].max() < 1e-4
    assert np.abs(look.T1 - sol.T1)[landed].max() < 2e-5
    assert np.abs(look.residual_energy - sol.residual_energy)[landed].max() < 1e-5
    assert np.percentile((np.abs(before.N - sol.N) / N_scale)[landed], 90) > 1e-3


def test_the_surplus_is_continuous_across_cell_faces(tables, plain) -> None:
    # Points a hair (1e-7 of the axis's span) on either side of a landed-side cell face,
    # and of a cell's middle (where the cells whose shares are interpolated change),
    # along each of the five axes, at random places: the correction (the values with
    # the surplus less those without, in log(N + 1), sigma^2 and log(T1)) is the same on
    # both sides, while the interpolation itself may step there (where a stencil shifts
    # or a line is read differently). The surplus applied cell by cell, each cell's own
    # shares alone, stepped by N p99 0.4-0.9 %, up to 9 %. (N is kept at least the
    # burst instant's retardation, and sigma^2 at least 0: a few points where that
    # bites on one side only are allowed.)
    from airbag_tables.table.check import bags_at

    rng = np.random.default_rng(37)
    nodes = tables.stages.landed[2]
    n = 3000
    for ax, where in itertools.product(range(5), ("face", "middle")):
        nd = nodes[ax]
        W = np.stack([rng.uniform(x[0], x[-1], n) for x in nodes], axis=-1)
        j = rng.integers(1, len(nd) - 1, n)
        face = nd[j] if where == "face" else 0.5 * (nd[j] + nd[j + 1])
        h = 1e-7 * (nd[-1] - nd[0])
        sides = []
        for d in (-h, h):
            W[:, ax] = face + d
            sides.append(bags_at(tables, W))
        with np.errstate(invalid="ignore"):
            # (Q in the table's range; the burst too: where b* > b_max, the cap bends up
            # to 1.25 b_max, and eta near 1 lies beyond the table's burst range)
            inside = [np.isfinite(b["Q"]) & tables.inside(b) for b in sides]
        ok = inside[0] & inside[1]
        corr = []
        for b in sides:
            args = [b[a][ok] for a in AXES]
            w, p = tables.lookup(*args, refine=False), plain.lookup(*args, refine=False)
            corr.append(
                (
                    np.log((w.N + 1) / (p.N + 1)),
                    w.sigma**2 - p.sigma**2,
                    np.log(w.T1 / p.T1),
                )
            )
        v = np.isfinite(corr[0][0]) & np.isfinite(corr[1][0])
        assert v.sum() > 0.3 * n
        moved = 0
        for q in range(3):
            step = np.abs(corr[1][q] - corr[0][q])[v]
            assert np.mean(step > 1e-6) < 0.01, (ax, where, q)
            moved = max(moved, np.percentile(np.abs(corr[0][q][v]), 90))
        assert moved > 1e-4  # the surplus is at work here


@pytest.mark.parametrize(
    ("fixed", "gain"),
    [(None, 0.8), ({"k": 0.0, "burst_psi": 0.0}, 0.9)],
    ids=["landed side", "basic theory's plane"],
)
def test_the_surplus_lowers_the_table_only_error(tables, plain, fixed, gain) -> None:
    # Off the check points, on an independent random sample of one-stroke landings with
    # 3 <= N <= 25 g, the table alone with the surplus against its interpolation alone,
    # both against direct solves, over the landed side and on the k = 0, no-patch plane
    # (where the midpoint's surplus spread evenly, without the face forms, made it
    # worse). Measured: docs/measurements.md, "Lookup accuracy and speed".
    from .sampling import region_sample

    pts = region_sample(tables, 1500, seed=31, fixed=fixed, region="landed")
    args = [pts[a] for a in AXES]
    sol = solve_many(*args)
    look, before = tables.lookup(*args, refine=False), plain.lookup(*args, refine=False)
    ok = look.valid & before.valid
    assert ok.mean() > 0.97
    err = {}
    for name, res in (("with", look), ("without", before)):
        err[name] = (
            np.abs(res.N / sol.N - 1)[ok],
            np.abs(res.sigma - sol.sigma)[ok],
            np.abs(res.T1 - sol.T1)[ok],
        )
    for q, name in enumerate(("N", "sigma", "T1")):
        p99 = [np.percentile(err[w][q], 99) for w in ("with", "without")]
        assert p99[0] < gain * p99[1], (name, p99)


def test_rough_points_are_solved(tables) -> None:
    # one rough cell's midpoint: the default lookup returns the direct solve there
    check_rough_point_is_solved(tables)


def test_bounce_region_is_flagged_not_smeared(tables) -> None:
    # Q = 0.2, R = 0.3, S = 20: the load rebounds five times before landing.
    res = tables.lookup(0.2, 0.3, 20.0)
    assert res.source == Source.BOUNCES
    assert np.isnan(res.N)
    assert not res.valid
    direct = tables.lookup(0.2, 0.3, 20.0, direct=True)
    sol = solve(0.2, 0.3, 20.0)
    assert direct.source == Source.SOLVED
    assert float(direct.sigma) == pytest.approx(sol.sigma, rel=1e-12)


def test_no_value_is_served_for_a_bag_that_rebounds(tables) -> None:
    # 40,000 random bags over the whole table, solved directly: the default lookup
    # gives a value only where the load lands in one stroke, but for bags on the table's
    # bounce line (within 1e-3 in xi), where the table's line and the solver's differ
    # by a hair (both measured: one rebound, the same sigma as the served value). Before
    # the cell check covered every cell a lookup reads, 13 of these were served values
    # (N 9-84 g), 11 of them away from the line (xi 0.006-0.035, N 37-84 g, in cells
    # outside the chart range); with the whole check, the other 2 (xi 3e-5 and 1.2e-4).
    pts = random_points(tables, 40_000, np.random.default_rng(41))
    sol = solve_many(*(pts[a] for a in AXES))
    look = tables.lookup(*(pts[a] for a in AXES))
    one_stroke = (sol.status == Status.LANDED) & (sol.bounces == 0)
    assert look.valid.sum() > 15_000
    wrong = np.flatnonzero(look.valid & ~one_stroke)
    xi = lookup_coordinates(tables, {a: pts[a][wrong] for a in AXES})[:, 0]
    assert wrong.size <= 3, wrong.size
    assert np.all((xi >= 0.0) & (xi < 1e-3)), xi
    assert np.all(sol.bounces[wrong] == 1)
    assert np.all(np.abs(look.sigma[wrong] - sol.sigma[wrong]) < LOOKUP_TOLERANCE["sigma"])


def test_bags_just_beyond_the_tables_bounce_line_are_solved(tables) -> None:
    # 2,000 random useful bags (each lands in one stroke, by a direct solve): those the
    # table alone places beyond its interpolated bounce line by at most
    # BEYOND_LINE_SOLVED in xi are solved by the default lookup and get the direct
    # solve's values (4 of them here, at xi -0.050 to -0.010); refine=False flags them.
    from airbag_tables.table.lookup import BEYOND_LINE_SOLVED

    pts = region_sample(tables, 2000, seed=11, region="useful")
    bags = [pts[a] for a in AXES]
    plain = tables.lookup(*bags, refine=False)
    xi = lookup_coordinates(tables, pts)[:, 0]
    band = (plain.source == Source.BOUNCES) & (xi < 0) & (xi >= -BEYOND_LINE_SOLVED)
    assert band.sum() >= 3
    look = tables.lookup(*(b[band] for b in bags))
    sol = solve_many(*(b[band] for b in bags))
    assert np.all(sol.status == Status.LANDED)
    assert np.all(look.source == Source.SOLVED)
    np.testing.assert_allclose(look.N, sol.N, rtol=1e-12)
    np.testing.assert_allclose(look.sigma, sol.sigma, rtol=1e-12)
    one = tables.lookup(*(float(b[band][0]) for b in bags))  # the one-point path too
    assert int(one.source) == Source.SOLVED
    assert float(one.N) == pytest.approx(sol.N[0], rel=1e-12)
    # random bags in the same band: those that do not land in one stroke stay flagged
    pts = random_points(tables, 20_000, np.random.default_rng(3))
    bags = [pts[a] for a in AXES]
    xi = lookup_coordinates(tables, pts)[:, 0]
    plain = tables.lookup(*bags, refine=False)
    band = (plain.source == Source.BOUNCES) & (xi < 0) & (xi >= -BEYOND_LINE_SOLVED)
    look = tables.lookup(*(b[band] for b in bags))
    sol = solve_many(*(b[band] for b in bags))
    lands = (sol.status == Status.LANDED) & (sol.bounces == 0)
    assert lands.sum() >= 3
    assert (~lands).sum() >= 50
    assert np.all(look.source[lands] == Source.SOLVED)
    assert np.all(look.source[~lands] == Source.BOUNCES)
    assert np.all(np.isnan(look.N[~lands]))


def test_out_of_range_names_axis_value_and_range(tables) -> None:
    with pytest.raises(ValueError, match=r"`S` = 80 is outside the table's range 1.5 to 40"):
        tables.lookup(1.0, 0.2, 80.0)
    res = tables.lookup(1.0, 0.2, 80.0, direct=True)
    assert res.source == Source.SOLVED
    assert float(res.N) == pytest.approx(solve(1.0, 0.2, 80.0).N, rel=1e-12)


def test_lookup_bad_input_and_broadcasting(tables) -> None:
    with pytest.raises(ValueError, match="`R` must be finite and > 0"):
        tables.lookup(1.0, -0.2, 10.0)
    with pytest.raises(ValueError, match="shapes do not broadcast"):
        tables.lookup(np.ones(3), np.full(2, 0.2), 10.0)
    res = tables.lookup(np.array([[1.0], [1.5]]), np.array([0.15, 0.2, 0.25]), 10.0, k=0.25)
    assert res.N.shape == (2, 3)


def test_invert_round_trip(tables) -> None:
    inv = tables.invert(13.3, 6.0, 0.3)
    sol = solve(inv.Q, inv.R, 13.3)
    assert abs(sol.N - 6.0) <= 0.01
    assert abs(sol.sigma - 0.3) <= 0.001
    for c in inv.candidates:
        s = solve(c.Q, c.R, 13.3)
        assert abs(s.N - 6.0) <= 0.01
        assert abs(s.sigma - 0.3) <= 0.001
    assert inv.best.T1 <= 3
    assert not inv.best.bounced


def test_invert_extensible_and_strong_patch(tables) -> None:
    inv = tables.invert(8.0, 8.0, 0.35, k=0.25, burst_psi=5.0)
    sol = solve(inv.Q, inv.R, 8.0, k=0.25, burst_psi=5.0)
    assert abs(sol.N - 8.0) <= 0.01
    assert abs(sol.sigma - 0.35) <= 0.001


def test_orifice_and_height_inversions(tables) -> None:
    qs = tables.orifice_for(0.179, 6.0, 13.3)
    assert qs
    for c in qs:
        assert solve(c.Q, 0.179, 13.3).N == pytest.approx(6.0, abs=0.01)
    rs = tables.height_for(1.38, 6.0, 13.3)
    assert rs
    for c in rs:
        assert solve(1.38, c.R, 13.3).N == pytest.approx(6.0, abs=0.01)


def test_shortest_bag_meets_the_limits(tables) -> None:
    c = tables.shortest_bag(13.3, 8.0, 0.3)
    s = solve(c.Q, c.R, 13.3)
    assert s.N <= 8.0 + 0.01
    assert s.sigma <= 0.3 + 0.001
    assert s.T1 <= 3.0
    # a 5 % shorter bag meets the limits with no orifice on the table's Q axis
    lower = solve_many(DEFAULT_GRID.axis("Q").array, 0.95 * c.R, 13.3)
    assert not np.any((lower.N <= 8.0) & (lower.sigma <= 0.3) & (lower.T1 <= 3.0))


def test_axes_order_is_the_grid_order(tables) -> None:
    assert tuple(tables.dataset.N.dims) == AXES


def test_default_table_is_opened_once_per_file_version(tmp_path, monkeypatch) -> None:

    import airbag_tables.table.lookup as tm

    assert tm.default_tables() is tm.default_tables()
    copy = tmp_path / "t.h5"
    shutil.copy(packaged_table(), copy)
    monkeypatch.setenv("AIRBAG_TABLES_FILE", str(copy))
    first = tm.default_tables()
    assert first.path == copy
    import os

    os.utime(copy, ns=(0, 10**9))  # "rebuilt": another modification time
    assert tm.default_tables() is not first


def _mixed_stencils(tables, pts) -> np.ndarray:
    """Points whose centred 4 x 4 x 4 x 4 stencil of (R, S, k, eta) lines (off the
    nodes) holds both a line on which every orifice lands and one with a bounce line
    inside the table, and no line without one: worked out here from ``Q_bounce``."""
    from airbag_tables.table.coords import every_orifice_lands

    from .sampling import lookup_coordinates

    q_b = tables.dataset["Q_bounce"].values
    q_min, q_max = tables.range("Q")
    floor = every_orifice_lands(q_b, q_min)
    with np.errstate(invalid="ignore"):
        bounce = (q_b > q_min * (1 + 1e-9)) & (q_b < q_max)
    V = lookup_coordinates(tables, pts)
    V[:, 4] = np.clip(V[:, 4], 0.0, 1.0)
    starts = []
    for ax, nd in enumerate(tables.stages.landed[2][1:], start=1):
        i = np.clip(np.searchsorted(nd, V[:, ax], side="right") - 1, 0, len(nd) - 2)
        starts.append(np.clip(i - 1, 0, len(nd) - 4))
    out = np.zeros(len(V), dtype=bool)
    for p in range(len(V)):
        block = tuple(slice(s[p], s[p] + 4) for s in starts)
        f, g = floor[block], bounce[block]
        out[p] = f.any() and g.any() and bool(np.all(f | g))
    return out


def test_mixed_stencils_are_read_line_by_line(tables) -> None:
    # Where the (R, S, k, eta) stencil mixes lines with a bounce line and lines on which
    # every orifice lands, the lookup reads each line at the point's own orifice (in
    # that line's xi) instead of at one common xi, which is a different orifice on each
    # kind of line. On 800 random one-stroke landings with 3-25 g, table only: the
    # points read differently are those mixed stencils (worked out independently from
    # the stored bounce lines), nearly all of them (a few fall back where a cell is not
    # usable), every other point is read exactly as before, and against direct solves
    # the N error of the per-line read is well below the common-xi read's (measured:
    # 29 % of the points, p99 8.5 -> 2.1 %), and so is sigma's, continued by odd
    # reflection beyond a line's bounce line (p99 0.034 -> 0.0087; held at the bounce
    # line instead, as N is: 0.041).
    from airbag_tables.table.coords import axis_coordinate

    from .sampling import region_sample

    pts = region_sample(tables, 800, seed=23, region="landed")
    U = np.stack([axis_coordinate(tables.grid, a, pts[a]) for a in AXES], axis=-1)
    lines, src = tables._interpolate(np.ascontiguousarray(U), parallel=False)
    common, src_c = tables._interpolate(np.ascontiguousarray(U), parallel=False, per_line=False)
    np.testing.assert_array_equal(src, src_c)
    expected = _mixed_stencils(tables, pts)
    sol = solve_many(*(pts[a] for a in AXES))
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(common[:, 0])
        changed = valid & np.any(lines != common, axis=1)
        err_lines = np.abs(lines[changed, 0] / sol.N[changed] - 1)
        err_common = np.abs(common[changed, 0] / sol.N[changed] - 1)
    assert not np.any(changed & ~expected)  # only mixed stencils are read line by line
    assert changed.sum() >= 0.9 * (expected & valid).sum()
    assert changed.mean() > 0.2
    np.testing.assert_array_equal(lines[valid & ~expected], common[valid & ~expected])
    assert np.percentile(err_lines, 99) < 0.035
    assert np.percentile(err_lines, 99) < 0.5 * np.percentile(err_common, 99)
    sig_lines = np.abs(lines[changed, 1] - sol.sigma[changed])
    sig_common = np.abs(common[changed, 1] - sol.sigma[changed])
    assert np.percentile(sig_lines, 99) < 0.5 * np.percentile(sig_common, 99)
