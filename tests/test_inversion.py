"""Inversions of the chart database (airbag_tables.table.inversion), tested both ways round.

The reference is the forward model itself: every answer is solved again here with
``solve_many``, and targets come from solving random bags (``forward(invert(x)) == x``).
The one-parameter inversions and the shortest bag are compared with brute-force scans
of a fine grid by ``solve_many``; the unreachable-target messages with the ranges such
a scan finds. Scans use a short time limit: a bag meeting any target here lands within
T1 <= 3, and loads still in the air at the limit just count as not landing.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from airbag_tables import Branch, Candidate, Inversion, Source, open_tables, solve, solve_many
from airbag_tables.cli import main
from airbag_tables.core.limits import USEFUL
from airbag_tables.core.model import burst_pressure_ratio, retardation
from airbag_tables.output.exports import export_design_tables
from airbag_tables.table.inversion import (
    N_TOL,
    SIGMA_TOL,
    Unreachable,
    UnreachableTarget,
    design_tables,
    invert,
)

from .conftest import fresh_python, read_table1

#: Scans stop here: every bag a target or limit here asks for lands by T1 <= 3.
T_SCAN = 6.0


@pytest.fixture(scope="module")
def tables():
    return open_tables()


def floor(S: float, k: float, b: float) -> float:
    """The retardation at the patch burst [g] (-1: no patch)."""
    return float(retardation(burst_pressure_ratio(b), S, k)) if b > 0 else -1.0


def draw_truths(tables, n: int, seed: int) -> dict[str, np.ndarray]:
    """``n`` random useful one-stroke landings (sigma >= 0.05) over the table's whole
    domain, a quarter of the draws at k = 0 and a quarter at burst = 0."""
    rng = np.random.default_rng(seed)
    parts: list[dict[str, np.ndarray]] = []
    got = 0
    while got < n:
        m = 4096
        p = {}
        for a in ("Q", "R", "S"):
            lo, hi = tables.range(a)
            p[a] = np.exp(rng.uniform(math.log(lo), math.log(hi), m))
        for a in ("k", "burst_psi"):
            lo, hi = tables.range(a)
            p[a] = np.where(rng.random(m) < 0.25, lo, rng.uniform(lo, hi, m))
        s = solve_many(p["Q"], p["R"], p["S"], p["k"], p["burst_psi"], t_max=T_SCAN)
        with np.errstate(invalid="ignore"):
            ok = (s.status == 0) & USEFUL.contains(s.N, s.sigma, s.T1) & (s.sigma >= 0.05)
        parts.append({**{a: v[ok] for a, v in p.items()}, "N": s.N[ok], "sigma": s.sigma[ok]})
        got += int(ok.sum())
    return {a: np.concatenate([q[a] for q in parts])[:n] for a in parts[0]}


def check_answers(cands, S, k, b, N, sigma) -> None:
    """Independent direct solves of every answer: one-stroke landings on the target,
    sorted by R, with the branch labels of their kind."""
    assert cands
    s = solve_many(np.array([c.Q for c in cands]), np.array([c.R for c in cands]), S, k, b)
    np.testing.assert_array_equal(s.status, 0)
    assert np.all(np.abs(s.N - N) <= N_TOL)
    assert np.all(np.abs(s.sigma - sigma) <= SIGMA_TOL)
    assert [c.R for c in cands] == sorted(c.R for c in cands)
    near_floor = abs(N - floor(S, k, b)) <= N_TOL
    for c in cands:
        assert c.branch in (Branch.MAIN, Branch.NEAR_BOUNCE, Branch.PATCH_LIMITED)
        assert (c.branch is Branch.PATCH_LIMITED) <= near_floor
        assert c.bounces == 0


def round_trip(tables, truths) -> dict[str, int]:
    counts = {"found": 0, "own": 0, "floor": 0}
    for i in range(len(truths["Q"])):
        S, N, sg, k, b = (float(truths[a][i]) for a in ("S", "N", "sigma", "k", "burst_psi"))
        inv = tables.invert(S, N, sg, k, b)  # raises if missed
        check_answers(inv.candidates, S, k, b, N, sg)
        counts["found"] += 1
        if abs(N - floor(S, k, b)) <= N_TOL:
            counts["floor"] += 1  # every bag on the floor's sigma contour meets it
            continue
        counts["own"] += any(
            abs(math.log(c.Q / truths["Q"][i])) < 1e-3
            and abs(math.log(c.R / truths["R"][i])) < 1e-3
            for c in inv.candidates
        )
    return counts


def test_round_trip_random_truths(tables) -> None:
    # 250 random useful bags over all S, k and burst: every target found, every answer
    # a one-stroke landing on it, the truth's own (Q, R) always among the answers. (Truth
    # 170, S = 4.25, k = 0.098, N = 5.28, sigma = 0.104, has two answers 4 % apart in R
    # where sigma dips to 0.073 along the contour next to the bounce line, the second
    # past the table's end of the contour: found since the search goes on past a zero
    # found at a run's exit.)
    truths = draw_truths(tables, 250, seed=13)
    counts = round_trip(tables, truths)
    assert counts["found"] == 250
    assert counts["own"] + counts["floor"] == 250
    assert counts["floor"] > 10  # strong patches are in the sample


@pytest.mark.slow
def test_round_trip_2000_truths(tables) -> None:
    truths = draw_truths(tables, 2000, seed=2026)
    counts = round_trip(tables, truths)
    assert counts["found"] == 2000
    # measured: the truth's own bag is missing for 3 of about 1,700 (just outside the
    # tolerance band of a patch's floor, where another bag on the same contour is found)
    assert counts["own"] >= 0.995 * (2000 - counts["floor"])


def test_the_study_drops_invert_to_themselves(tables) -> None:
    # Browning Table 1: the (N, sigma) of each RAE drop at its S gives back its (Q, R)
    for row in read_table1():
        s = solve(row["Q"], row["R"], row["S"])
        inv = tables.invert(row["S"], s.N, s.sigma)
        assert any(
            abs(c.Q / row["Q"] - 1) < 1e-4 and abs(c.R / row["R"] - 1) < 1e-4
            for c in inv.candidates
        ), row["drop"]


def contour_sigma(S, k, b, N, R, n_q: int = 2000) -> np.ndarray:
    """sigma where a fine direct scan along Q at each height ``R`` crosses N (linear
    interpolation between the scan's points; NaN where it does not cross)."""
    R = np.atleast_1d(R)
    q = np.geomspace(0.05, 4.0, n_q)
    s = solve_many(q[:, None], R[None, :], S, k, b, t_max=T_SCAN, parallel=True)
    d = np.where(s.status == 0, s.N - N, np.nan)
    out = np.full(R.size, np.nan)
    for j in range(R.size):
        i = np.flatnonzero((d[:-1, j] >= 0) & (d[1:, j] < 0))
        if i.size:
            i = i[0]
            u = d[i, j] / (d[i, j] - d[i + 1, j])
            out[j] = s.sigma[i, j] + u * (s.sigma[i + 1, j] - s.sigma[i, j])
    return out


def test_two_branches_near_the_bounce_line_sorted_and_labelled(tables) -> None:
    # sigma along this N contour dips below the target and comes back within 6 % in R
    # (one table row apart): both bags are returned, the taller one labelled by the
    # rising side of the dip
    S, k, b = 16.662, 0.488, 5.18
    s = solve(1.44482, 0.14101, S, k=k, burst_psi=b)
    inv = tables.invert(S, s.N, s.sigma, k, b)
    check_answers(inv.candidates, S, k, b, s.N, s.sigma)
    assert [c.branch for c in inv.candidates] == [Branch.MAIN, Branch.NEAR_BOUNCE]
    lo, hi = inv.candidates
    assert 1.0 < hi.R / lo.R < 1.1
    # the labels against a brute-force contour: sigma falls through the first, rises
    # through the second
    for c, rising in ((lo, False), (hi, True)):
        below, above = contour_sigma(S, k, b, s.N, np.array([0.995, 1.005]) * c.R, 8000)
        assert bool(above > below) == rising
    assert inv.best in inv.candidates


def test_patch_floor_targets(tables) -> None:
    # N is the retardation at the burst of an 8.7 psi patch: every bag along the sigma
    # contour where N is that floor meets the target; the answers are labelled so
    S, k, b = 10.21, 0.434, 8.70
    s = solve(2.9465, 0.3224, S, k=k, burst_psi=b)
    assert s.N == floor(S, k, b)
    inv = tables.invert(S, s.N, s.sigma, k, b)
    check_answers(inv.candidates, S, k, b, s.N, s.sigma)
    assert all(c.branch is Branch.PATCH_LIMITED for c in inv.candidates)


# --- one parameter given: brute-force scans ---------------------------------------------


def scan_roots(x: np.ndarray, sol, N: float) -> list[tuple[float, float]]:
    """Intervals of a scan where one-stroke landings' N crosses the target."""
    d = np.where(sol.status == 0, sol.N - N, np.nan)
    return [
        (x[i], x[i + 1])
        for i in range(len(x) - 1)
        if np.isfinite(d[i]) and np.isfinite(d[i + 1]) and d[i] * d[i + 1] <= 0
    ]


def random_planes(n: int, seed: int):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        S = float(np.exp(rng.uniform(math.log(1.5), math.log(40))))
        k = float(rng.choice([0.0, rng.uniform(0, 0.5)]))
        b = float(rng.choice([0.0, rng.uniform(0, 10)]))
        N = float(rng.uniform(4, 15))
        if abs(N - floor(S, k, b)) > 0.05:  # the floor's own case is tested apart
            out.append((S, k, b, N, rng))
    return out


def test_orifice_for_against_a_scan(tables) -> None:
    found = 0
    for S, k, b, N, rng in random_planes(12, seed=5):
        R = float(np.exp(rng.uniform(math.log(0.03), math.log(0.6))))
        q = np.geomspace(0.05, 4.0, 1500)
        roots = scan_roots(q, solve_many(q, R, S, k, b, t_max=T_SCAN), N)
        cands = tables.orifice_for(R, N, S, k, b)
        assert len(cands) == len(roots) <= 1  # N falls with the orifice: one at most
        for c, (lo, hi) in zip(cands, roots, strict=True):
            assert lo <= c.Q <= hi
            assert abs(solve(c.Q, R, S, k=k, burst_psi=b).N - N) <= N_TOL
        found += len(cands)
    assert found >= 4


def test_height_for_against_a_scan(tables) -> None:
    found = 0
    for S, k, b, N, rng in random_planes(12, seed=6):
        Q = float(np.exp(rng.uniform(math.log(0.3), math.log(3.0))))
        r = np.geomspace(0.03, 0.6, 1500)
        roots = scan_roots(r, solve_many(Q, r, S, k, b, t_max=T_SCAN), N)
        cands = tables.height_for(Q, N, S, k, b)
        for lo, hi in roots:  # every root of the scan is found ...
            assert any(lo <= c.R <= hi for c in cands)
        for c in cands:  # ... and every answer is one
            assert c.Q == Q
            assert abs(solve(Q, c.R, S, k=k, burst_psi=b).N - N) <= N_TOL
        found += len(cands)
    assert found >= 4


def test_one_parameter_round_trips(tables) -> None:
    s = solve(1.38, 0.179, 22.2)  # RAE drop 1
    (c,) = tables.orifice_for(0.179, s.N, 22.2)
    assert c.Q == pytest.approx(1.38, rel=1e-6)
    assert any(c.R == pytest.approx(0.179, rel=1e-6) for c in tables.height_for(1.38, s.N, 22.2))
    # on a patch's floor every larger orifice gives N: the smallest one is returned
    S, k, b = 10.21, 0.434, 8.70
    (c,) = tables.orifice_for(0.3224, floor(S, k, b), S, k, b)
    assert c.branch is Branch.PATCH_LIMITED
    assert solve(c.Q, 0.3224, S, k=k, burst_psi=b).N == pytest.approx(floor(S, k, b), abs=N_TOL)
    assert solve(c.Q * 0.98, 0.3224, S, k=k, burst_psi=b).N > floor(S, k, b) + 1e-3
    assert tables.orifice_for(0.2, floor(S, k, b) - 1.0, S, k, b) == []


def test_shortest_bag_against_a_scan(tables) -> None:
    q = np.geomspace(0.05, 4.0, 200)
    r = np.geomspace(0.03, 0.6, 200)
    QQ, RR = np.meshgrid(q, r, indexing="ij")
    rng = np.random.default_rng(8)
    checked = 0
    for S, k, b in ((2.9, 0.0, 2.8), (22.7, 0.2, 0.3), (4.4, 0.3, 6.0)):
        N_max, s_max = float(rng.uniform(6, 13)), float(rng.uniform(0.2, 0.48))
        s = solve_many(QQ, RR, S, k, b, t_max=T_SCAN, parallel=True)
        with np.errstate(invalid="ignore"):
            ok = (s.status == 0) & (s.N <= N_max) & (s.sigma <= s_max) & (s.T1 <= 3.0)
        c = tables.shortest_bag(S, N_max, s_max, k, b)
        sol = solve(c.Q, c.R, S, k=k, burst_psi=b)
        assert sol.N <= N_max + N_TOL
        assert sol.sigma <= s_max + SIGMA_TOL
        assert sol.T1 <= 3.0 + 1e-3
        assert c.R <= RR[ok].min() * (1 + 1e-9)  # no bag of the scan is shorter
        checked += 1
    assert checked == 3
    # a 1 % shorter bag meets the limits with no orifice of a fine scan (RAE-like)
    c = tables.shortest_bag(13.3, 8.0, 0.3)
    lower = solve_many(np.geomspace(0.05, 4.0, 3000), 0.99 * c.R, 13.3, t_max=T_SCAN)
    with np.errstate(invalid="ignore"):
        assert not np.any(
            (lower.status == 0) & (lower.N <= 8.0) & (lower.sigma <= 0.3) & (lower.T1 <= 3.0)
        )


# --- unreachable targets ------------------------------------------------------------------


def test_sigma_just_outside_and_just_inside_its_range(tables) -> None:
    with pytest.raises(UnreachableTarget) as err:
        tables.invert(13.3, 6.0, 0.05)
    e = err.value
    assert e.reason is Unreachable.SIGMA_OUT_OF_RANGE
    assert "along the N = 6 g contour sigma ranges from" in str(e)
    ((lo, hi),) = e.ranges
    N, nearest = e.nearest
    assert N == 6.0
    assert nearest == lo
    # the range against a brute-force scan of the N = 6 g contour: its least sigma
    scan = contour_sigma(13.3, 0.0, 0.0, 6.0, np.geomspace(0.03, 0.6, 60), 1500)
    assert lo <= np.nanmin(scan) + 1e-4
    assert np.nanmax(scan) <= hi + 1e-4
    # just outside: raises, and the stated range does not contain the target
    with pytest.raises(UnreachableTarget) as err:
        tables.invert(13.3, 6.0, lo - 0.003)
    assert all(not (a <= lo - 0.003 <= b) for a, b in err.value.ranges)
    # just inside, at either end: found, every answer on the target
    for sigma in (lo + 0.003, hi - 0.003):
        check_answers(tables.invert(13.3, 6.0, sigma).candidates, 13.3, 0, 0, 6.0, sigma)
    # within the tolerance of the end: that bag is the answer
    inv = tables.invert(13.3, 6.0, lo - 0.5 * SIGMA_TOL)
    assert abs(inv.best.sigma - (lo - 0.5 * SIGMA_TOL)) <= SIGMA_TOL


def test_N_beyond_the_table_and_below_a_patch_floor(tables) -> None:
    with pytest.raises(UnreachableTarget) as err:
        tables.invert(13.3, 300.0, 0.3)
    e = err.value
    assert e.reason is Unreachable.N_OUT_OF_RANGE
    ((_, n_hi),) = e.ranges
    assert n_hi < 300
    assert "the largest N found is" in str(e)
    # the largest N a scan of the table's range finds is not above the stated one by
    # more than the scan's own resolution allows (it is reached at Q_min)
    q, r = np.geomspace(0.05, 4.0, 60), np.geomspace(0.03, 0.6, 60)
    s = solve_many(*np.meshgrid(q, r, indexing="ij"), 13.3, t_max=T_SCAN)
    assert np.nanmax(np.where(s.status == 0, s.N, np.nan)) <= n_hi * 1.02
    # the nearest reachable target it gives is reached
    N_near, s_near = e.nearest
    check_answers(tables.invert(13.3, N_near, s_near).candidates, 13.3, 0, 0, N_near, s_near)
    with pytest.raises(UnreachableTarget) as err:
        tables.invert(8.0, 1.0, 0.3, 0.0, 5.0)
    assert err.value.reason is Unreachable.BELOW_PATCH_FLOOR
    assert f"{floor(8.0, 0.0, 5.0):.4g} g" in str(err.value)


def test_the_issues_contradicting_message_is_now_a_bag(tables) -> None:
    # "no bag in the table gives N = 13.95 g with sigma = 0.1527 at S = 1.991, k = 0.1:
    # with that sigma, N ranges from about 6.55 to 16.9 g": there is one
    inv = tables.invert(1.991, 13.95, 0.1527, 0.1)
    check_answers(inv.candidates, 1.991, 0.1, 0.0, 13.95, 0.1527)


def test_shortest_bag_with_limits_no_bag_meets(tables) -> None:
    with pytest.raises(UnreachableTarget, match=r"no bag in the table meets N <= 3 g"):
        tables.shortest_bag(13.3, 3.0, 0.05)


def test_bad_arguments_are_named_before_any_work(tables) -> None:
    cases = [
        (lambda: tables.invert(100.0, 6.0, 0.3), r"`S` = 100 is outside the table's range"),
        (lambda: tables.invert(13.3, math.nan, 0.3), r"`N` must be finite"),
        (lambda: tables.invert(13.3, 6.0, -0.1), r"`sigma` must be finite and >= 0"),
        (lambda: tables.invert(13.3, 6.0, 0.3, k=0.9), r"`k` = 0.9 is outside"),
        (lambda: tables.orifice_for(0.0, 6.0, 13.3), r"`R` must be finite and > 0"),
        (lambda: tables.height_for(9.0, 6.0, 13.3), r"`Q` = 9 is outside the table's range"),
        (lambda: tables.shortest_bag(13.3, -1.0, 0.3), r"`N_max` must be finite and > 0"),
        (lambda: design_tables(tables, S=[3.0, 60.0]), r"`S` = 60 is outside"),
    ]
    for call, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            call()


# --- results for code ---------------------------------------------------------------------


def test_results_convert_to_json(tables) -> None:
    inv = tables.invert(13.3, 6.0, 0.3)
    assert isinstance(inv, Inversion)
    assert isinstance(inv.best, Candidate)
    d = json.loads(json.dumps(inv.to_dict()))
    assert d["best"] == d["candidates"][d["best_index"]]
    assert d["best"]["Q"] == inv.Q
    assert d["best"]["branch"] == inv.best.branch.name
    look = tables.lookup(np.array([1.2, 0.05]), 0.2, 12.0)
    d = json.loads(json.dumps(look.to_dict()))
    assert d["source"] == ["CUBIC", "BOUNCES"]
    assert d["N"][1] is None


def test_cli_invert_lists_every_candidate(capsys) -> None:
    S, k, b = 16.662, 0.488, 5.18
    s = solve(1.44482, 0.14101, S, k=k, burst_psi=b)
    args = ["invert", "--S", str(S), "--N", repr(s.N), "--sigma", repr(s.sigma), "--k", str(k)]
    args += ["--burst-psi", str(b)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "2 bag(s)" in text
    assert "main" in text
    assert "near bounce line" in text
    assert main([*args, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["candidates"]) == 2
    assert {c["branch"] for c in d["candidates"]} == {"MAIN", "NEAR_BOUNCE"}


def test_cli_invert_physical_bag(capsys) -> None:
    # RAE drop 1 (600 lb on a 34 in bag at 24 ft/s): its N and impact speed give back
    # its height (38.5 in) and orifice area (two 4.5 in orifices)
    s = solve(1.3771, 0.17912, 22.244)
    args = ["invert", "--mass", "600 lb", "--descent-speed", "24 ft/s", "--diameter", "34 in"]
    args += ["--N", repr(s.N), "--impact-speed", f"{s.sigma * 24} ft/s", "--json"]
    assert main(args) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["target"]["S"] == pytest.approx(22.244, rel=1e-3)
    best = d["best"]
    assert best["height_ft"] * 12 == pytest.approx(38.5, rel=2e-3)
    assert best["orifice_area_in2"] == pytest.approx(2 * math.pi * 4.5**2 / 4, rel=2e-3)
    assert main(["invert", "--S", "13.3", "--mass", "600 lb", "--N", "6", "--sigma", "0.3"]) == 2
    assert "give either --S or the physical bag" in capsys.readouterr().err


# --- design tables ------------------------------------------------------------------------


def test_design_tables_are_the_inversions(tables, tmp_path) -> None:
    dt = design_tables(tables, S=[3.0, 20.0], N=[5.0, 9.0, 14.0], sigma=[0.1, 0.3, 0.5])
    assert dt.Q.shape == (2, 3, 3)
    filled = empty = 0
    for i, j, m in np.ndindex(*dt.Q.shape):
        S, N, sg = dt.S[i], dt.N[j], dt.sigma[m]
        if np.isfinite(dt.Q[i, j, m]):
            s = solve(dt.Q[i, j, m], dt.R[i, j, m], S)
            assert abs(s.N - N) <= N_TOL
            assert abs(s.sigma - sg) <= SIGMA_TOL
            assert s.T1 == pytest.approx(dt.T1[i, j, m], rel=1e-9)
            assert dt.notes[i, j, m] == ""
            filled += 1
        else:
            assert dt.notes[i, j, m]
            with pytest.raises(UnreachableTarget):
                invert(tables, S, N, sg)
            empty += 1
    assert filled >= 10
    assert empty >= 1
    files, _ = export_design_tables(tables, tmp_path / "csv", S=[6.0], N=[5.0, 10.0])
    names = {p.name for p in files}
    assert {"design_S6_Q.csv", "design_S6_R.csv", "design_S6_T1.csv"} <= names
    assert {"design_about.csv", "design_notes.csv"} <= names
    rows = (tmp_path / "csv" / "design_S6_Q.csv").read_text().splitlines()
    assert rows[1].startswith("N [g] \\ sigma [-],0.1,0.15")
    assert len(rows) == 4  # title, header, N = 5 and 10
    (xlsx,), _ = export_design_tables(
        tables, tmp_path / "d.xlsx", fmt="xlsx", S=[6.0], N=[5.0], sigma=[0.3]
    )
    from openpyxl import load_workbook

    wb = load_workbook(xlsx, read_only=True)
    assert wb.sheetnames == ["about", "S6 Q", "S6 R", "S6 T1", "notes"]


def test_cli_export_design_tables(tmp_path, capsys) -> None:
    out = tmp_path / "dt"
    args = ["export", "--design-tables", "--out", str(out), "--S-values", "10"]
    assert main([*args, "--N-step", "4.5", "--sigma-step", "0.2"]) == 0
    text = capsys.readouterr().out
    assert "design tables: 9 targets at S = 10" in text
    header = (out / "design_S10_R.csv").read_text().splitlines()[1]
    assert header == "N [g] \\ sigma [-],0.1,0.3,0.5"


def test_secant_takes_scipys_steps() -> None:
    # the inversions' secant method is scipy's (root_scalar, method="secant") written
    # out without its import and per-step overhead: the same root to the last bit where
    # scipy's converges, and no root where it does not (too few steps, or a flat step)
    import warnings

    from scipy.optimize import root_scalar

    from airbag_tables.table.inversion.scalar import _secant

    cases = [
        (lambda x: math.exp(x) - 2.0, 0.6, 0.63, 6),
        (lambda x: x**3 - x - 1.0, 1.0, 1.3, 6),
        (lambda x: math.atan(x - 0.7), 0.5, 0.55, 8),
        (lambda x: math.exp(x) - 2.0, 0.1, 0.13, 6),  # too far for 6 steps
        (lambda x: x**3 - x - 1.0, 10.0, 10.5, 3),
        (lambda x: 1.0 if x < 0.5 else -1.0, 0.1, 0.2, 6),  # flat
    ]
    converged = 0
    for f, x0, x1, maxiter in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            r = root_scalar(f, method="secant", x0=x0, x1=x1, xtol=1e-10, maxiter=maxiter)
        ours = _secant(f, x0, x1, xtol=1e-10, maxiter=maxiter)
        assert ours == (r.root if r.converged else None)
        converged += r.converged
    assert converged == 3


def test_a_usual_invert_and_design_need_no_scipy_optimize() -> None:
    # a cold `airbag invert` or `airbag design` pays for every import: the usual target
    # (one crossing, Newton's method converging) and the usual design (shortest bags by
    # Brent's method between rows) load scipy.optimize (0.15-0.3 s) not at all
    code = (
        "import sys\n"
        "from airbag_tables import open_tables, solve\n"
        "inv = open_tables().invert(13.3, 6.0, 0.3)\n"
        "s = solve(inv.Q, inv.R, 13.3)\n"
        "print(abs(s.N - 6.0) <= 0.01 and abs(s.sigma - 0.3) <= 0.001)\n"
        "print('scipy.optimize' in sys.modules)\n"
        "from airbag_tables import design\n"
        "d = design('2500 lb', '4 ft', '3.5 ft', '28 ft/s', 13, '8 ft/s')\n"
        "print(d.recommended is not None, 'scipy.optimize' in sys.modules)\n"
    )
    out = fresh_python(code)
    assert out.split() == ["True", "False", "True", "False"]


def test_brentq_takes_scipys_steps() -> None:
    # the inversions' Brent's method is scipy's brentq written out without its import:
    # the same root to the last bit, over smooth, flat-ended, kinked and noisy
    # functions, and the same errors
    from scipy.optimize import brentq

    from airbag_tables.table.inversion.scalar import _brentq

    def outcome(method, f, a: float, b: float, xtol: float) -> float | str:
        try:
            return method(f, a, b, xtol=xtol)
        except (ValueError, RuntimeError) as exc:  # the same error, where scipy's fails
            return type(exc).__name__

    rng = np.random.default_rng(7)
    compared = 0
    funcs = [
        lambda x: math.exp(x) - 2.0,
        lambda x: x**3 - x - 1.0,
        lambda x: math.atan(40.0 * (x - 0.3)),
        lambda x: abs(x - 0.2) ** 0.5 * math.copysign(1.0, x - 0.2),
        lambda x: math.tanh(x - 0.5) ** 3,
        lambda x: (x - 0.1) * (1.0 + 1e-9 * math.sin(1e6 * x)),
    ]
    for f in funcs:
        for _ in range(20):
            a, b = sorted(rng.uniform(-3.0, 3.0, 2))
            if f(a) * f(b) > 0:
                continue
            for xtol in (1e-8, 1e-10, 2e-12):
                assert outcome(_brentq, f, a, b, xtol) == outcome(brentq, f, a, b, xtol)
                compared += 1
    assert compared >= 150
    for bad in ((lambda x: x * x + 1.0, -1.0, 1.0), (lambda x: math.nan, 0.0, 1.0)):
        with pytest.raises(ValueError, match=r"signs|NaN"):
            _brentq(*bad)
        with pytest.raises(ValueError, match=r"signs|NaN"):
            brentq(*bad)


def test_the_plane_is_the_lookup_at_its_orifices(tables) -> None:
    """The inversion's plane (the lookup placed by each row's span fraction, in one
    compiled call) against the table-only lookup at the plane's own orifices, over
    planes whose bounce line lies inside the table and below its smallest Q. The plane
    reads every point in the common xi of its row (its points are on that row's xi
    nodes; every answer is confirmed by a direct solve), so the reference is the
    lookup's common-xi read (``per_line=False``), also on stencils that mix kinds of
    line; elsewhere that is the public lookup itself (tests/test_tables.py). The plane
    reads the interpolation alone, without the check points' surplus (its margins were
    measured on it), so the reference is the same table without it."""
    from pathlib import Path

    from airbag_tables.table.coords import axis_coordinate
    from airbag_tables.table.grid import AXES
    from airbag_tables.table.inversion.plane import _plane
    from airbag_tables.table.lookup import Tables

    plain = Tables.from_dataset(tables.dataset.drop_vars("lookup_surplus"), Path("plain"))
    rng = np.random.default_rng(11)
    low_rows = 0
    for _ in range(12):
        S = float(np.exp(rng.uniform(math.log(1.6), math.log(38.0))))
        k, b = float(rng.choice([0.0, rng.uniform(0, 0.5)])), float(rng.uniform(0, 10))
        p = _plane(tables, S, k, b)
        R = np.broadcast_to(p.R[:, None], p.lq.shape)
        bags = dict(zip(AXES, np.broadcast_arrays(np.exp(p.lq), R, S, k, b), strict=True))
        U = np.stack([axis_coordinate(tables.grid, a, bags[a].ravel()) for a in AXES], -1)
        U[:, 0] = p.lq.ravel()  # exactly the plane's orifices
        ref, source = plain._interpolate(U, parallel=False, per_line=False)
        ref_valid = (source <= Source.SOLVED).reshape(p.lq.shape)
        qb = tables.bounce_line(p.R, S, k, b)
        low_rows += int(np.sum(qb < tables.range("Q")[0]))
        valid = np.isfinite(p.N)
        np.testing.assert_array_equal(valid, ref_valid & np.isfinite(qb)[:, None])
        for j, name in enumerate(("N", "sigma", "T1")):
            np.testing.assert_allclose(
                getattr(p, name)[valid], ref[:, j].reshape(p.lq.shape)[valid], rtol=1e-9
            )
    assert low_rows > 0  # the rows that start at the table's smallest Q were covered
