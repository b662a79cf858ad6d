"""The public functions of eq. (1), alpha, beta and eps, against closed forms written here.

Browning (1963), eq. (1): ``dP/dT = -(alpha(P) Q + beta(P) dy/dT) / (eps(P) y)`` with
``beta = P^(1/gamma)``, ``eps = P^(1/gamma - 1)/gamma`` and the orifice law
``alpha = C_D sqrt(2 gamma/(gamma - 1) (P^(1 - 1/gamma) - 1))``, ``C_D = 0.9 - 0.3/P``,
choked above the critical ratio 1.894 with ``C_D`` held at its value there. The closed
forms below use ``math`` only, not the package.
"""

from __future__ import annotations

import math

import pytest

from airbag_tables.core.model import alpha, beta, derivatives, eps

GAMMA = 1.4
PC = 1.894


def _subsonic(P: float) -> float:
    return (0.9 - 0.3 / P) * math.sqrt(2 * GAMMA / (GAMMA - 1) * (P ** (1 - 1 / GAMMA) - 1))


@pytest.mark.parametrize("P", [1.0001, 1.05, 1.3, 1.6, 1.89])
def test_alpha_subsonic_is_the_orifice_law(P: float) -> None:
    assert alpha(P) == pytest.approx(_subsonic(P), rel=1e-13)


@pytest.mark.parametrize("P", [1.9, 2.5, 4.0, 10.0])
def test_alpha_choked_grows_from_its_critical_value(P: float) -> None:
    expected = _subsonic(PC) * (P / PC) ** ((GAMMA + 1) / (2 * GAMMA))
    assert alpha(P) == pytest.approx(expected, rel=1e-13)


def test_alpha_at_ambient_and_at_the_critical_ratio() -> None:
    assert alpha(1.0) == 0.0
    # (0.9 - 0.3/1.894) sqrt(7 (1.894^(2/7) - 1)) = 0.7416 x 1.1839, worked by hand
    assert alpha(PC) == pytest.approx(0.8779, abs=2e-4)
    # continuous where the flow chokes
    assert alpha(PC * (1 + 1e-12)) == pytest.approx(alpha(PC * (1 - 1e-12)), rel=1e-10)


@pytest.mark.parametrize("P", [0.99, 0.8, 0.6])
def test_alpha_inflow_is_the_same_law_reversed(P: float) -> None:
    # ambient air is the reservoir: C_D at the ratio 1/P, density of the bag air
    expected = (
        (0.9 - 0.3 * P)
        * P ** (1 / GAMMA)
        * math.sqrt(2 * GAMMA / (GAMMA - 1) * (1 - P ** (1 - 1 / GAMMA)))
    )
    assert alpha(P) == pytest.approx(-expected, rel=1e-13)
    # choked inflow below 1/1.894: the flow no longer grows
    assert alpha(0.3) == pytest.approx(alpha(0.4), rel=1e-13)
    assert alpha(0.3) == pytest.approx(alpha(1 / PC), rel=1e-12)


@pytest.mark.parametrize("P", [0.5, 1.0, 1.7, 3.0, 9.0])
def test_beta_and_eps_closed_forms(P: float) -> None:
    assert beta(P) == pytest.approx(P ** (1 / GAMMA), rel=1e-15)
    assert eps(P) == pytest.approx(P ** (1 / GAMMA - 1) / GAMMA, rel=1e-15)
    # eps is d beta / dP (central difference, step 1e-6 of P)
    h = 1e-6 * P
    slope = (P + h) ** (1 / GAMMA) - (P - h) ** (1 / GAMMA)
    assert eps(P) == pytest.approx(slope / (2 * h), rel=1e-8)


@pytest.mark.parametrize(("P", "y", "v"), [(1.2, 0.8, -0.9), (2.7, 0.3, -0.4), (0.8, 0.95, 0.3)])
def test_the_three_functions_compose_to_equations_1_and_2(P: float, y: float, v: float) -> None:
    # inextensible fabric (k = 0): the integrator's right-hand side is eq. (1) written
    # with these functions, and eq. (2)
    Q, R, S = 1.4, 0.2, 12.0
    dP, dy, dv = derivatives(P, y, v, Q, R, S, 0.0, False)
    assert dP == pytest.approx(-(alpha(P) * Q + beta(P) * v) / (eps(P) * y), rel=1e-13)
    assert dy == v
    assert dv == pytest.approx(R * (S * (P - 1) - 1), rel=1e-14)


@pytest.mark.parametrize("cd", [-1.0, 0.6, 1.0])  # the study's law (cd <= 0), constants
@pytest.mark.parametrize("drag", [False, True])
def test_no_flow_at_ambient_off_the_bag(cd: float, drag: bool) -> None:
    # At equal pressures inside and out no air flows (alpha(1) = 0 for every discharge
    # law), so off the bag, its volume fixed, the pressure stays at ambient: the rule
    # that sets it to 1 in flight (solver/events.py, EV_EQUALISED) rests on this.
    from airbag_tables.core.model import derivatives_with

    assert alpha(1.0) == 0.0
    for k in (0.0, 0.3):
        assert derivatives(1.0, 1.4, 0.2, 0.7, 0.2, 10.0, k, True) == (0.0, 0.2, -0.2)
        dP, _, _ = derivatives_with(1.0, 1.4, 0.2, 0.7, 0.2, 10.0, k, True, cd, drag)
        assert dP == 0.0
