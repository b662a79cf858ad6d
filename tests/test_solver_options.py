"""The solver's variant options (SPEC section 13) against the independent reference and
against closed forms.

* With every option at its default the results are bit-identical to those of the solver
  before the options existed: ``tests/data/accuracy_sample_before_options.npz`` holds
  that solver's ``solve_many`` results over the accuracy sample of
  tests/test_solver_accuracy.py (written by the commit before the options, 9d2dcb9).
  Since the bag's pressure is set to ambient in flight (``EV_EQUALISED`` in
  ``solver/events.py``) the landings after rebounds whose load flew off the bag differ
  from those (23 of the 280, in sigma, T1, P1 and the residual energy, and one in
  ``N_flow``, within the accuracy target); every other result is bit-identical still.
* Each option against tests/reference.py (DOP853 at rtol = 1e-11, the variants written
  there from the SPEC), to the accuracy target of the default solver (1e-4; the
  largest errors measured are printed by ``-s``).
* Closed forms: a sealed pre-pressurised bag is an adiabatic spring (``P y^gamma = P0``,
  energy conserved, the peak from the energy integral); with canopy drag its energy
  obeys the linear equation ``d(v^2)/dy = 2 R (f(y) + v^2)``; a double orifice of ratio 1
  and a relief valve open from 0 psi are the plain bag; a ``custom_discharge`` of the
  study's law is the study's law.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from airbag_tables import (
    Status,
    custom_discharge,
    custom_vent,
    double_orifice,
    relief_valve,
    solve,
    solve_many,
)

from .reference import reference_solve
from .test_solver_accuracy import _sample

TOL = 1e-4
#: T1 of a landing after rebounds, relative: the rebound histories are sensitive (on one
#: point of the pre-pressure sample the reference's own T1 moves by 1.4e-2 between
#: rtol 1e-11 and 1e-13, and the package's is 1.1e-4 from the first).
TOL_T1_REBOUND = 2e-4
GAMMA = 1.4
BEFORE = Path(__file__).parent / "data" / "accuracy_sample_before_options.npz"
#: The fields of Solutions compared bit for bit.
FIELDS = ("N", "sigma", "T1", "P1", "residual_energy", "P_peak", "N_flow", "status", "bounces")


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind == "f":
        return a.tobytes() == b.astype(a.dtype).tobytes()
    return np.array_equal(a, b)


@pytest.mark.parametrize("explicit", [False, True])
def test_defaults_bit_identical_to_before_the_options(explicit: bool) -> None:
    ref = np.load(BEFORE)
    # the stored inputs, not a fresh draw: numpy's exp and log may differ in the last
    # bit between CPUs (SIMD dispatch), and the sample is drawn through them
    points = tuple(ref[name] for name in ("Q", "R", "S", "k", "burst_psi"))
    drawn = _sample(280, 0.3, seed=20261213)
    for p, d in zip(points, drawn, strict=True):
        np.testing.assert_allclose(d, p, rtol=1e-15, err_msg="the accuracy sample changed")
    kw = {}
    if explicit:
        kw = {
            "discharge": None,
            "residual_stroke": 0.15,
            "prepressure_psi": 0.0,
            "vent": None,
            "parachute_drag": False,
        }
    out = solve_many(*points, **kw)
    # bit for bit but on some landings after rebounds (their flights: module notes)
    moved = out.n_steps != ref["n_steps"]
    for name in FIELDS:
        a, b = getattr(out, name), ref[name]
        moved |= ~((a == b) | (np.isnan(a) & np.isnan(b))) if a.dtype.kind == "f" else a != b
    assert moved.sum() < 40  # 23 since EV_EQUALISED
    assert np.all(ref["status"][moved] == Status.LANDED_AFTER_BOUNCE)
    for name in FIELDS:
        assert _same_bits(getattr(out, name)[~moved], ref[name][~moved]), name
    for name in ("N", "status", "bounces"):
        assert _same_bits(getattr(out, name), ref[name]), name
    np.testing.assert_allclose(out.T1[moved], ref["T1"][moved], rtol=TOL_T1_REBOUND)
    for name in ("sigma", "P1", "residual_energy", "N_flow"):
        np.testing.assert_allclose(getattr(out, name)[moved], ref[name][moved], rtol=TOL)
    if explicit:  # the options given explicitly at their defaults: the defaults' bits
        plain = solve_many(*points)
        for name in FIELDS:
            assert _same_bits(getattr(out, name), getattr(plain, name)), name
    one = solve(*(float(p[7]) for p in points[:3]), k=float(points[3][7]),
                burst_psi=float(points[4][7]), **kw)  # fmt: skip
    assert one.N == ref["N"][7] or (math.isnan(one.N) and math.isnan(ref["N"][7]))


#: Each option as the package and as the reference take it.
OPTIONS = {
    "discharge=1.0": ({"discharge": 1.0}, {"discharge": 1.0}),
    "discharge=0.6": ({"discharge": 0.6}, {"discharge": 0.6}),
    "residual_stroke=0": ({"residual_stroke": 0.0}, {"residual_stroke": 0.0}),
    "residual_stroke=0.3": ({"residual_stroke": 0.3}, {"residual_stroke": 0.3}),
    "prepressure_psi=1.5": ({"prepressure_psi": 1.5}, {"prepressure_psi": 1.5}),
    "double_orifice(0.4, 0.5)": (
        {"vent": double_orifice(0.4, 0.5)},
        {"vent": ("double", 0.4, 0.5)},
    ),
    "relief_valve(0.5, 4)": ({"vent": relief_valve(0.5, 4.0)}, {"vent": ("relief", 0.5, 4.0)}),
    "parachute_drag": ({"parachute_drag": True}, {"drag": True}),
}


def _option_sample(n: int, seed: int) -> tuple[np.ndarray, ...]:
    # the accuracy test's distribution; patches weaker than 1.5 psi raised to 2 psi so
    # that every point is valid with the pre-pressure too
    Q, R, S, k, burst = _sample(n, 0.3, seed)
    burst = np.where((burst > 0.0) & (burst <= 1.5), 2.0, burst)
    return Q, R, S, k, burst


def _errors(points, out, refs) -> dict[str, float]:
    landed = np.array([r.landed for r in refs])
    assert np.array_equal(landed, out.success), "landed / not landed differ from the reference"
    bounces = np.array([r.bounces for r in refs])[landed]
    assert np.array_equal(bounces, out.bounces[landed]), "bounce counts differ"
    rN, rs, rT = (np.array([getattr(r, f) for r in refs])[landed] for f in ("N", "sigma", "T1"))
    one = bounces == 0
    eT = np.abs(out.T1[landed] - rT) / np.where(one, 1.0, rT)
    return {
        "N": float(np.max(np.abs(out.N[landed] - rN) / np.maximum(np.abs(rN), 1.0))),
        "sigma": float(np.max(np.abs(out.sigma[landed] - rs))),
        "T1": float(np.max(eT[one], initial=0.0)),
        "T1_rebound": float(np.max(eT[~one], initial=0.0)),
        "landed": int(landed.sum()),
    }


@pytest.mark.parametrize("name", list(OPTIONS))
def test_option_against_reference(name: str) -> None:
    ours, theirs = OPTIONS[name]
    points = _option_sample(40, seed=314)
    refs = [reference_solve(*p, max_nfev=12_000, **theirs) for p in zip(*points, strict=True)]
    kept = np.array([r.finished for r in refs])
    assert kept.sum() >= 30, f"only {kept.sum()} of 40 points within the reference's budget"
    sub = tuple(p[kept] for p in points)
    err = _errors(sub, solve_many(*sub, **ours), [r for r in refs if r.finished])
    print(f"{name}: {err}")
    assert err["landed"] >= 15
    for key in ("N", "sigma", "T1"):
        assert err[key] <= TOL, f"{name}, {key}: max error {err[key]:.2e}"
    assert err["T1_rebound"] <= TOL_T1_REBOUND


@pytest.mark.slow  # two custom laws compiled afresh: about 20 s
def test_custom_laws_against_reference() -> None:
    # one compiled copy each (about 10 s): a falling discharge law and a valve-like
    # continuous vent law, against the reference given the same Python functions
    def cd(r):
        return 0.95 - 0.1 * (r - 1.0)

    def vent(P, y):
        return 0.3 + 0.7 * min(1.0, max(0.0, y))

    points = _option_sample(12, seed=2718)
    for ours, theirs in (
        ({"discharge": custom_discharge(cd)}, {"discharge": cd}),
        ({"vent": custom_vent(vent)}, {"vent": vent}),
    ):
        refs = [reference_solve(*p, max_nfev=12_000, **theirs) for p in zip(*points, strict=True)]
        kept = np.array([r.finished for r in refs])
        sub = tuple(p[kept] for p in points)
        err = _errors(sub, solve_many(*sub, **ours), [r for r in refs if r.finished])
        print(err)
        for key in ("N", "sigma", "T1"):
            assert err[key] <= TOL
        assert err["T1_rebound"] <= TOL_T1_REBOUND


@pytest.mark.slow  # a custom law compiled afresh: about 10 s
def test_custom_discharge_of_the_study_law_is_the_study_law() -> None:
    points = _option_sample(40, seed=11)
    plain = solve_many(*points)
    law = solve_many(*points, discharge=custom_discharge(lambda r: 0.9 - 0.3 / r))
    assert np.array_equal(plain.status, law.status)
    ok = plain.success
    # the same equations with the coefficient factored differently: rounding-level
    # differences grow to the integrator's tolerance, not beyond
    assert np.max(np.abs(law.N[ok] - plain.N[ok]) / np.maximum(np.abs(plain.N[ok]), 1)) < 1e-5
    assert np.max(np.abs(law.sigma[ok] - plain.sigma[ok])) < 1e-5


@pytest.mark.parametrize(
    "vent", [double_orifice(1.0, 0.5), relief_valve(0.0, 1e-9)], ids=["ratio 1", "valve 0 psi"]
)
def test_neutral_vents_reproduce_the_plain_bag(vent) -> None:
    points = _option_sample(60, seed=5)
    plain = solve_many(*points)
    vented = solve_many(*points, vent=vent)
    assert np.array_equal(plain.status, vented.status)
    ok = plain.status == Status.LANDED
    assert ok.sum() >= 20
    for name in ("N", "sigma", "T1"):
        a, b = getattr(plain, name)[ok], getattr(vented, name)[ok]
        # two integrations at rtol = 1e-7 whose steps differ after the switch: they
        # agree to the solver's accuracy (about 3e-5 against the reference)
        assert np.max(np.abs(a - b) / np.maximum(np.abs(a), 1.0)) < TOL, name


def _sealed_peak(R: float, S: float, P0: float, drag: bool) -> tuple[float, float]:
    """Deepest compression and peak retardation of a sealed bag, from the energy integral."""

    def f(y):  # retardation without drag, P = P0 y^-gamma
        return S * (P0 * y**-GAMMA - 1.0) - 1.0

    if not drag:  # v^2/2 = 1/2 + R * int_1^y f

        def u(y):
            U = S * P0 * (y ** (1 - GAMMA) - 1.0) / (1 - GAMMA) - (S + 1.0) * (y - 1.0)
            return 1.0 + 2.0 * R * U
    else:  # u e^{-2Ry} = e^{-2R} - int_y^1 2 R f(s) e^{-2Rs} ds

        def u(y):
            integral = quad(lambda s: 2 * R * f(s) * math.exp(-2 * R * s), y, 1.0)[0]
            return (math.exp(-2 * R) - integral) * math.exp(2 * R * y)

    y_min = brentq(u, 1e-3, 1.0 - 1e-12, xtol=1e-15)
    return y_min, f(y_min)  # v = 0 there: no drag


@pytest.mark.parametrize("drag", [False, True])
def test_sealed_prepressurised_bag_energy_integral(drag: bool) -> None:
    R, S, p0 = 0.4, 6.0, 2.0
    P0 = 1.0 + p0 / 14.7
    sol = solve(0.0, R, S, prepressure_psi=p0, parachute_drag=drag, history=True)
    assert sol.status == Status.SEALED_REBOUND
    h = sol.history
    P, y, v = h.P.values, h.y.values, h.dydT.values
    # adiabatic: P y^gamma = P0 all along
    assert np.max(np.abs(P * y**GAMMA / P0 - 1.0)) < 1e-6
    y_min, N = _sealed_peak(R, S, P0, drag)
    assert abs(float(h.retardation.max()) - N) / N < 1e-5
    assert abs(y.min() - y_min) < 1e-6
    if not drag:  # energy: v^2/2 - R (S P0 y^(1-g)/(1-g) - (S+1) y) is constant
        E = 0.5 * v**2 - R * (S * P0 * y ** (1 - GAMMA) / (1 - GAMMA) - (S + 1) * y)
        assert np.max(np.abs(E - E[0])) < 1e-6
    else:  # the linear energy equation, checked on the way down
        down = v < 0
        for yy, vv in list(zip(y[down], v[down], strict=True))[:: max(1, down.sum() // 8)]:
            integral = quad(
                lambda s: 2 * R * (S * (P0 * s**-GAMMA - 1) - 1) * math.exp(-2 * R * s), yy, 1
            )[0]
            expect = (math.exp(-2 * R) - integral) * math.exp(2 * R * yy)
            assert abs(vv**2 - expect) < 1e-6


def test_full_stroke_lands_with_finite_pressure() -> None:
    sol = solve(1.38, 0.179, 22.2, residual_stroke=0.0, history=True)
    assert sol.status == Status.LANDED
    assert np.isfinite(sol.P1)
    assert sol.P1 > 1.0
    assert sol.residual_energy == 0.0
    assert sol.history.y.values[-1] == pytest.approx(1e-9, abs=1e-15)
    assert sol.n_steps < 1000


def test_broadcast_options_match_single_solves() -> None:
    p0 = np.array([0.0, 1.0, 3.0])
    y_g = np.array([[0.0], [0.15], [0.4]])
    many = solve_many(1.2, 0.25, 12.0, prepressure_psi=p0, residual_stroke=y_g)
    assert many.N.shape == (3, 3)
    for i in range(3):
        for j in range(3):
            one = solve(1.2, 0.25, 12.0, prepressure_psi=p0[j], residual_stroke=y_g[i, 0])
            assert many.N[i, j] == one.N
            assert many.T1[i, j] == one.T1


def test_relief_valve_that_holds_the_load_is_a_status() -> None:
    # 2 psi trapped under a light load carries more than its weight: it never lands
    sol = solve(1.38, 0.179, 22.2, vent=relief_valve(2.0, 5.0))
    assert sol.status == Status.NOT_LANDED
    assert math.isnan(sol.N)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"prepressure_psi": -1.0}, ["`prepressure_psi`", "-1.0", ">= 0"]),
        ({"residual_stroke": 1.0}, ["`residual_stroke`", "1.0", "[0, 1)"]),
        ({"residual_stroke": -0.1}, ["`residual_stroke`", "-0.1", "[0, 1)"]),
        ({"discharge": 0.0}, ["`discharge`", "0.0", "(0, 1.2]"]),
        ({"discharge": 1.5}, ["`discharge`", "1.5", "(0, 1.2]"]),
        ({"burst_psi": 2.0, "prepressure_psi": 3.0}, ["`burst_psi`", "2.0", "3.0"]),
        ({"vent": "valve"}, ["`vent`", "'valve'"]),
        (
            {"residual_stroke": 0.5, "vent": double_orifice(0.5, 0.4)},
            ["`at_height`", "0.4", "(residual_stroke = 0.5, 1)"],
        ),
    ],
)
def test_bad_options_raise_before_any_work(kwargs, words) -> None:
    for call in (solve, solve_many):
        with pytest.raises(ValueError, match=r".") as exc:
            call(1.0, 0.2, 10.0, **kwargs)
        for w in words:
            assert w in str(exc.value), (w, str(exc.value))


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: double_orifice(-0.1, 0.5), ["`area_ratio`", "-0.1", ">= 0"]),
        (lambda: double_orifice(0.5, 1.0), ["`at_height`", "1.0", "(residual_stroke, 1)"]),
        (lambda: relief_valve(3.0, 3.0), ["`open_psi`", "3.0", "< `full_psi`"]),
        (lambda: relief_valve(-1.0, 3.0), ["`open_psi`", "-1.0", ">= 0"]),
        (lambda: custom_discharge(lambda r: 1.5), ["1.5", "(0, 1.2]"]),
        (lambda: custom_discharge(lambda r: 0.0 * r), ["0.0", "(0, 1.2]"]),
    ],
)
def test_bad_laws_raise(make, words) -> None:
    with pytest.raises(ValueError, match=r".") as exc:
        make()
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))
