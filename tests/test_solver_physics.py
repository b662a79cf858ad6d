"""Analytic checks of the solver: conservation laws of a sealed bag, convergence, events."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from airbag_tables import Status, custom_fabric, solve, solve_many

from .reference import reference_solve

GAMMA = 1.4


def _sealed_energy(h, R: float, S: float) -> np.ndarray:
    # load kinetic + potential energy, gas internal energy P V/(gamma-1) and the work
    # against the atmosphere p_a V, all over the descent kinetic energy / 2.
    y, P, v = h.y.values, h.P.values, h.dydT.values
    return 0.5 * v**2 + R * y + R * S * (P * y / (GAMMA - 1) + y)


@pytest.mark.parametrize(("R", "S"), [(0.2, 10.0), (0.05, 30.0), (0.5, 2.0)])
def test_sealed_bag_conserves_energy(R: float, S: float) -> None:
    # Q = 0: a sealed bag is an adiabatic spring. The load compresses it, comes to
    # rest and is thrown back up (SEALED_REBOUND); energy is conserved throughout.
    sol = solve(0.0, R, S, history=True, rtol=1e-9, atol=1e-11)
    assert sol.status is Status.SEALED_REBOUND
    E = _sealed_energy(sol.history, R, S)
    assert np.max(np.abs(E - E[0])) < 1e-7 * abs(E[0])
    # adiabatic: P y^gamma = 1 (mass conservation in a sealed rigid-area bag)
    h = sol.history
    np.testing.assert_allclose(h.P.values * h.y.values**GAMMA, 1.0, rtol=1e-7)


def test_sealed_heavy_load_lands_on_the_spring() -> None:
    # A heavy load on a sealed bag hits the ground; the energy equation gives the
    # impact speed exactly: 1/2 s^2 = 1/2 + R (1 - y1) - R S int_y1^1 (P - 1) dy, P = y^-gamma.
    R, S = 0.3, 0.8
    sol = solve(0.0, R, S)
    assert sol.status is Status.LANDED
    work, _ = quad(lambda y: y**-GAMMA - 1.0, 0.15, 1.0)
    sigma = np.sqrt(2 * (0.5 + R * 0.85 - R * S * work))
    assert sol.sigma == pytest.approx(sigma, abs=1e-6)
    assert sol.P1 == pytest.approx(0.15**-GAMMA, rel=1e-6)


def test_sealed_extensible_bag_conserves_mass_and_energy() -> None:
    # Sealed and extensible: mass conservation gives P^(1/gamma) g(P) y = 1, and the
    # motion is conservative in y with force R (g(P)(P-1)S - 1).
    R, S, k = 0.2, 8.0, 0.4
    sol = solve(0.0, R, S, k=k, history=True, rtol=1e-9, atol=1e-11)
    h = sol.history
    P, y, v = h.P.values, h.y.values, h.dydT.values
    g = 1 + k * (P - 1)
    np.testing.assert_allclose(P ** (1 / GAMMA) * g * y, 1.0, rtol=1e-7)
    # potential: U(y) = int_y^1 R (g(P)(P-1)S - 1) dy' along the mass-conservation curve
    from scipy.optimize import brentq

    def P_of(yy: float) -> float:
        return brentq(lambda p: p ** (1 / GAMMA) * (1 + k * (p - 1)) * yy - 1.0, 1e-6, 1e3)

    def U(yy: float) -> float:
        return quad(lambda s: R * ((1 + k * (P_of(s) - 1)) * (P_of(s) - 1) * S - 1), yy, 1.0)[0]

    for i in np.linspace(0, len(y) - 1, 12).astype(int):
        assert 0.5 * v[i] ** 2 + U(y[i]) == pytest.approx(0.5, abs=1e-7)


def test_results_converge_when_tolerance_tightens() -> None:
    pts = (
        np.array([1.38, 0.8, 2.5, 1.1]),
        np.array([0.179, 0.3, 0.1, 0.25]),
        np.array([22.2, 3.0, 10.0, 6.0]),
        np.array([0.0, 0.25, 0.5, 0.0]),
        np.array([0.0, 5.0, 0.0, 10.0]),
    )
    default = solve_many(*pts)
    tight = solve_many(*pts, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(default.N, tight.N, rtol=5e-5)
    np.testing.assert_allclose(default.sigma, tight.sigma, atol=5e-5)
    np.testing.assert_allclose(default.T1, tight.T1, atol=5e-5)


def test_peak_is_between_steps_not_the_largest_sample() -> None:
    sol = solve(1.38, 0.179, 22.2, history=True)
    h = sol.history
    # the recorded peak point sits where dP/dT = 0; N is the retardation there
    i = int(np.argmax(h.retardation.values))
    assert h.T.values[i] == pytest.approx(sol.T_peak, abs=1e-12)
    assert sol.N == pytest.approx(22.2 * (h.P.values[i] - 1) - 1, rel=1e-12)


def test_burst_is_located_exactly() -> None:
    # Before the burst the bag is sealed: P y^gamma = 1 exactly, so the burst height
    # is (1 + burst/14.7)^(-1/gamma); the history passes through P = P_burst exactly.
    burst = 5.0
    sol = solve(1.4, 0.2, 12.0, burst_psi=burst, history=True)
    P_b = 1 + burst / 14.7
    h = sol.history
    j = int(np.argmin(np.abs(h.P.values - P_b)))
    assert h.P.values[j] == pytest.approx(P_b, rel=1e-12)
    assert h.y.values[j] == pytest.approx(P_b ** (-1 / GAMMA), rel=1e-6)


def test_strong_patch_that_never_bursts() -> None:
    # A light load cannot reach 10 psi gauge: the sealed bag throws it back.
    sol = solve(1.5, 0.3, 40.0, burst_psi=10.0)
    assert sol.status is Status.SEALED_REBOUND
    assert not sol.success
    assert np.isnan(sol.N)
    assert np.isnan(sol.sigma)


def test_small_orifice_bounces_then_lands() -> None:
    sol = solve(0.2, 0.3, 20.0)
    assert sol.status is Status.LANDED_AFTER_BOUNCE
    assert sol.bounces >= 1
    assert sol.T1 > 3


def test_a_flight_is_ballistic_and_the_bag_fills_to_ambient() -> None:
    # Off the bag the load is in free fall (eq. (2) without the bag's force): it lands
    # on the bag again after 2 v/R at the speed it left it. The bag, its volume fixed,
    # fills to ambient through the orifice (eq. (1) with the bag at rest) in the finite
    # time of the quadrature below, the inflow going as sqrt(1 - P), and stays there,
    # exactly. A long flight costs few steps: a parabola and a constant pressure are
    # exact in a Runge-Kutta step (here 5 flights of 7-28 time units; stepping across
    # the square root once took 2,769 steps over them, solver/events.py).
    from .reference import GAMMA, _alpha

    Q, R, S = 0.108, 0.059, 30.48
    sol = solve(Q, R, S, history=True)
    T, P, y, v = (sol.history[x].values for x in ("T", "P", "y", "dydT"))
    off = np.flatnonzero((y[:-1] == 1.0) & (v[:-1] > 0))  # the events set y = 1 exactly
    on = np.flatnonzero((y == 1.0) & (v < 0))
    assert sol.bounces == 8
    assert len(off) >= 5

    def fill_time(P0: float) -> float:  # dT = eps(P) dP / (-alpha(P) Q), eps = dbeta/dP
        def dT(u: float) -> float:  # P = 1 - u^2 takes out the square root
            p = 1.0 - u * u
            return 2.0 * u * (p ** (1 / GAMMA - 1) / GAMMA) / (-_alpha(p) * Q)

        return quad(dT, 0.0, np.sqrt(1.0 - P0), limit=200)[0]

    filled = 0
    for i in off:
        j = on[on > i][0]
        flight = 2.0 * v[i] / R
        assert T[j] - T[i] == pytest.approx(flight, rel=1e-9)
        assert v[j] == pytest.approx(-v[i], rel=1e-9)
        assert j - i <= 40, f"a flight of {flight:.3g} took {j - i} steps"
        t_fill = fill_time(P[i])
        if t_fill < 0.9 * flight:
            after = (T > T[i] + 1.1 * t_fill) & (T <= T[j])
            assert np.all(P[after] == 1.0), "the bag stays at ambient"
            filled += 1
    assert filled >= 5
    # and the landing after the flights is the tight-tolerance integration's
    tight = solve(Q, R, S, rtol=1e-11, atol=1e-13)
    assert sol.T1 == pytest.approx(tight.T1, rel=1e-4)
    assert sol.sigma == pytest.approx(tight.sigma, rel=1e-4)


def test_k_zero_is_the_basic_theory_of_the_reference() -> None:
    # With k = 0 the extensible equations reduce to the basic theory's (g = 1, g' = 0):
    # against the independent integration of eqs. (1) and (2) (tests/reference.py)
    ref = reference_solve(1.38, 0.179, 22.2, k=0.0)
    a = solve(1.38, 0.179, 22.2, k=0.0)
    assert a.N == pytest.approx(ref.N, rel=1e-4)
    assert a.sigma == pytest.approx(ref.sigma, abs=1e-4)
    assert a.T1 == pytest.approx(ref.T1, abs=1e-4)


@pytest.mark.slow  # a custom law compiled afresh: about 9 s
def test_k_zero_is_the_inextensible_bag_of_the_basic_theory() -> None:
    # With k = 0 the extensible equations must reduce to the basic theory's: g(P) = 1,
    # g'(P) = 0. Written here as a fabric law of its own, the rigid bag runs through the
    # solver with these two functions in place of the linear law: identical to the
    # last bit in every regime (one stroke, rebounds, a bursting patch).
    rigid = custom_fabric(lambda P: 1.0, lambda P: 0.0, name="inextensible")
    fields = ("N", "sigma", "T1", "P1", "residual_energy", "bounces", "status", "n_steps")
    for Q, R, S, burst in [(1.38, 0.179, 22.2, 0.0), (0.2, 0.3, 20.0, 0.0), (1.4, 0.2, 12.0, 5.0)]:
        a = solve(Q, R, S, k=0.0, burst_psi=burst)
        b = solve(Q, R, S, burst_psi=burst, fabric=rigid)
        assert [getattr(a, f) for f in fields] == [getattr(b, f) for f in fields]


def test_small_k_approaches_the_basic_theory_linearly() -> None:
    # g = 1 + k (P - 1) is first order in k, and so are the results near k = 0: the
    # change from k = 0 halves with k, and k = 0 is its limit (k is not ignored).
    base = solve(1.38, 0.179, 22.2, k=0.0, rtol=1e-11, atol=1e-13)
    d = [
        np.array([s.N - base.N, s.sigma - base.sigma, s.T1 - base.T1])
        for s in (solve(1.38, 0.179, 22.2, k=kk, rtol=1e-11, atol=1e-13) for kk in (2e-3, 1e-3))
    ]
    assert np.all(np.abs(d[1]) > 1e-5), "k = 1e-3 must change N, sigma and T1"
    np.testing.assert_allclose(d[0] / d[1], 2.0, rtol=0.01)


def test_residual_energy_and_lift_from_p1() -> None:
    sol = solve(0.9, 0.1, 3.0)
    P1 = sol.P1
    mu = 2 * 0.15 * (1 + 2.5 * P1 - 3.5 * P1 ** (5 / 7))
    assert sol.residual_energy == pytest.approx(0.1 * 3.0 * mu, rel=1e-12)
    assert sol.lifted == (P1 >= 1 + 1 / 3.0)


def test_time_limit_gives_not_landed_status() -> None:
    sol = solve(0.1, 0.1, 30.0, t_max=5.0)
    assert sol.status is Status.NOT_LANDED
    assert "time limit" in sol.message
    assert np.isnan(sol.sigma)


def test_patch_bursts_at_the_sealed_peak_pressure() -> None:
    # Before it bursts the bag is sealed, so it bursts iff the sealed spring's peak
    # pressure exceeds the burst pressure. The peak follows from energy conservation:
    # 1/2 + R (1 - y) = R S int_y^1 (y'^-gamma - 1) dy' at the deepest compression y.
    from scipy.optimize import brentq

    R, S = 0.2, 10.0

    def energy(y: float) -> float:
        work = (y ** (1 - GAMMA) - 1) / (GAMMA - 1) - (1 - y)
        return 0.5 + R * (1 - y) - R * S * work

    y_min = brentq(energy, 0.16, 0.999)
    b_star = (y_min**-GAMMA - 1) * 14.7
    # the crossing lies inside an integration step, before the pressure maximum
    assert solve(1.5, R, S, burst_psi=b_star * (1 - 1e-4)).status is not Status.SEALED_REBOUND
    assert solve(1.5, R, S, burst_psi=b_star * (1 + 1e-4)).status is Status.SEALED_REBOUND
