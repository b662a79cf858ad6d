"""The compiled solver against an independent rtol = 1e-11 integration (tests/reference.py).

Target (issue 2): relative error in N, absolute error in sigma and T1 at most 1e-4.
N is compared relative to max(|N|, 1 g), since a peak retardation near 0 g has no
meaningful relative error. T1 of a landing after rebounds is long (10 to 100) and is
compared relative to T1: its absolute error grows with the length of the history.
"""

from __future__ import annotations

import numpy as np
import pytest

from airbag_tables import solve, solve_many

from .reference import reference_solve

TOL = 1e-4


def _sample(n: int, q_low: float, seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    Q = np.exp(rng.uniform(np.log(q_low), np.log(4.0), n))
    R = np.exp(rng.uniform(np.log(0.03), np.log(0.6), n))
    S = np.exp(rng.uniform(np.log(1.5), np.log(40.0), n))
    k = rng.uniform(0.0, 0.5, n)
    burst = rng.uniform(0.0, 10.0, n)
    return Q, R, S, k, burst


def _compare(points: tuple[np.ndarray, ...], refs: list) -> dict[str, np.ndarray]:
    out = solve_many(*points)
    landed = np.array([r.landed for r in refs])
    assert np.array_equal(landed, out.success), "landed / not landed differ from the reference"
    bounces = np.array([r.bounces for r in refs])
    assert np.array_equal(bounces[landed], out.bounces[landed]), "bounce counts differ"
    rN = np.array([r.N for r in refs])[landed]
    rs = np.array([r.sigma for r in refs])[landed]
    rT = np.array([r.T1 for r in refs])[landed]
    one_stroke = bounces[landed] == 0
    return {
        "N": np.abs(out.N[landed] - rN) / np.maximum(np.abs(rN), 1.0),
        "sigma": np.abs(out.sigma[landed] - rs),
        "T1": np.abs(out.T1[landed] - rT) / np.where(one_stroke, 1.0, rT),
        "P_max": np.array([r.P_max for r in refs]),
        "one_stroke": one_stroke,
    }


#: Right-hand-side evaluations the reference may spend on one point of the default
#: sample (about 0.3 s); points it cannot finish within them are left out.
REFERENCE_BUDGET = 12_000


def test_against_reference_wide_sample() -> None:
    # 280 random points over S 1.5-40, k 0-0.5, burst 0-10 psi, Q 0.3-4, R 0.03-0.6:
    # the useful region and well beyond it, choked and unchoked, many rebounds. To keep
    # the default suite fast, the points that the *reference* cannot finish within its
    # work budget (long rebound histories, where it takes seconds each) are left to the
    # slow test below; the filter never looks at the package's results, and at most
    # 40 of the 280 may go (27 do).
    points = _sample(280, 0.3, seed=20261213)
    refs = [reference_solve(*p, max_nfev=REFERENCE_BUDGET) for p in zip(*points, strict=True)]
    kept = np.array([r.finished for r in refs])
    assert kept.sum() >= 240, f"only {kept.sum()} of 280 points within the reference's budget"
    err = _compare(tuple(p[kept] for p in points), [r for r in refs if r.finished])
    assert np.mean(err["P_max"] > 1.894) > 0.2, "sample must cover choked flow"
    assert np.mean(err["P_max"] < 1.894) > 0.2, "sample must cover unchoked flow"
    assert np.count_nonzero(~err["one_stroke"]) >= 40, "sample must include rebounds"
    for name in ("N", "sigma", "T1"):
        assert err[name].max() <= TOL, f"{name}: max error {err[name].max():.2e}"


@pytest.mark.slow
def test_against_reference_bouncing_region() -> None:
    # Small orifices: many rebounds, long histories (the reference takes minutes).
    points = _sample(80, 0.05, seed=7)
    err = _compare(points, [reference_solve(*p) for p in zip(*points, strict=True)])
    assert np.count_nonzero(~err["one_stroke"]) >= 20
    for name in ("N", "sigma", "T1"):
        assert err[name].max() <= TOL, f"{name}: max error {err[name].max():.2e}"


@pytest.mark.slow  # the reference takes about a minute on the first bag
def test_long_flights_against_reference() -> None:
    # Bags whose load flies off the bag for long (8 and 7 rebounds): the bag fills to
    # ambient in flight, where the inflow goes as sqrt(1 - P) (solver.events,
    # EV_EQUALISED). Stepping across that square root had left T1 0.4 % off here.
    for Q, R, S in ((0.108, 0.059, 30.48), (0.163, 0.325, 21.99)):
        ref = reference_solve(Q, R, S)
        sol = solve(Q, R, S)
        assert sol.bounces == ref.bounces
        assert sol.T1 == pytest.approx(ref.T1, rel=TOL)
        assert sol.sigma == pytest.approx(ref.sigma, abs=TOL)


def test_custom_fabric_against_reference() -> None:
    # A non-linear user law, g = 1 + 0.3 (P - 1) - 0.05 (P - 1)^2, in both integrators.
    from airbag_tables import custom_fabric

    law = custom_fabric(
        lambda P: 1 + 0.3 * (P - 1) - 0.05 * (P - 1) ** 2, lambda P: 0.3 - 0.1 * (P - 1)
    )
    for Q, R, S in [(1.4, 0.18, 13.3), (0.9, 0.3, 5.0), (2.0, 0.1, 2.0)]:
        ref = reference_solve(
            Q,
            R,
            S,
            area=lambda P: 1 + 0.3 * (P - 1) - 0.05 * (P - 1) ** 2,
            slope=lambda P: 0.3 - 0.1 * (P - 1),
        )
        sol = solve(Q, R, S, fabric=law)
        assert sol.N == pytest.approx(ref.N, rel=TOL)
        assert sol.sigma == pytest.approx(ref.sigma, abs=TOL)
        assert sol.T1 == pytest.approx(ref.T1, abs=TOL)
