"""The equations of Browning's vented cylindrical air bag: (1), (2), (1g) and (2g).

This module is the only place where the model's equations are written. Every function
is compiled with numba so that the integrator in :mod:`airbag_tables.solver` calls them
without Python overhead; each one can also be called from Python with floats.

Non-dimensional variables (the study's notation):

* ``P`` bag pressure / ambient pressure [-]
* ``y`` bag height / initial bag height [-]
* ``v = dy/dT`` with ``T = u0 t / h0`` [-]
* ``Q`` orifice parameter, ``R`` bag-height parameter, ``S`` bag-loading parameter [-]

Orifice flow
------------
Out of the bag (``P >= 1``) the study's law holds exactly: subsonic for
``P < 1.894`` with ``C_D = 0.9 - 0.3/P``, choked above with ``C_D`` held at its
1.894 value. Into the bag (``P < 1``, which happens on rebounds) the same isentropic
orifice law is applied with the roles of bag and atmosphere exchanged: ambient air at
rest is the reservoir, the jet expands isentropically to the bag pressure, the
discharge coefficient is the study's law evaluated at the pressure ratio
upstream/downstream ``1/P`` (``C_D = 0.9 - 0.3 P``), and the inflow chokes when
``P < 1/1.894``. Bag air keeps the adiabatic relation ``rho = rho_a P^(1/gamma)``
throughout (the mixing loss of the incoming jet is neglected, as heat transfer is).
The resulting ``alpha(P)`` is continuous and odd-like about ``P = 1``: negative
values mean inflow.

Extensible fabric
-----------------
The base area is ``B = g(P) B0``. A fabric law is a pair of compiled functions
``g(P, k)`` and ``dg(P, k) = dg/dP``; ``k`` is the law's parameter. The linear law
``g = 1 + k (P - 1)`` is the tabulated one; ``k = 0`` is the inextensible bag of the
basic theory, for which (1g) and (2g) reduce exactly to (1) and (2).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from numba import njit

from .constants import (
    AMBIENT_PRESSURE_LBF_FT2,
    AMBIENT_PRESSURE_PSI,
    CRITICAL_PRESSURE_RATIO,
    GAMMA,
    GROUND_HEIGHT_RATIO,
)
from .jit import JIT_OPTIONS

_INV_GAMMA = 1.0 / GAMMA
_FLOW_COEF = 2.0 * GAMMA / (GAMMA - 1.0)
_CHOKE_EXPONENT = (GAMMA + 1.0) / (2.0 * GAMMA)
_PC = CRITICAL_PRESSURE_RATIO


@njit(**JIT_OPTIONS)
def discharge_coefficient(pressure_ratio: float) -> float:
    """Orifice discharge coefficient of the study.

    .. math:: C_D = 0.9 - 0.3 / r

    Parameters
    ----------
    pressure_ratio : float
        Upstream over downstream pressure, ``r >= 1`` [-].

    Returns
    -------
    float
        Discharge coefficient [-].
    """
    return 0.9 - 0.3 / pressure_ratio


@njit(**JIT_OPTIONS)
def _subsonic_outflow(P: float, b: float) -> float:
    # b = P^(1/gamma), so P^(1 - 1/gamma) = P / b
    return discharge_coefficient(P) * math.sqrt(max(0.0, _FLOW_COEF * (P / b - 1.0)))


@njit(**JIT_OPTIONS)
def _subsonic_inflow(P: float, b: float) -> float:
    return discharge_coefficient(1.0 / P) * b * math.sqrt(max(0.0, _FLOW_COEF * (1.0 - P / b)))


_ALPHA_CRIT = float(_subsonic_outflow(_PC, _PC**_INV_GAMMA))
#: The flow functions at the critical ratio with ``C_D = 1`` (for other discharge laws).
_PHI_CRIT = math.sqrt(_FLOW_COEF * (_PC / _PC**_INV_GAMMA - 1.0))
_PHI_IN_CHOKED = (1.0 / _PC) ** _INV_GAMMA * math.sqrt(
    _FLOW_COEF * (1.0 - (1.0 / _PC) / (1.0 / _PC) ** _INV_GAMMA)
)
_ALPHA_IN_CHOKED = float(_subsonic_inflow(1.0 / _PC, (1.0 / _PC) ** _INV_GAMMA))


@njit(**JIT_OPTIONS)
def _alpha(P: float, b: float) -> float:
    if P >= _PC:
        return _ALPHA_CRIT * (P / _PC) ** _CHOKE_EXPONENT
    if P >= 1.0:
        return _subsonic_outflow(P, b)
    if P > 1.0 / _PC:
        return -_subsonic_inflow(P, b)
    return -_ALPHA_IN_CHOKED


@njit(**JIT_OPTIONS)
def alpha(P: float) -> float:
    """Orifice mass-flow function ``alpha(P)`` of eq. (1); positive out of the bag.

    .. math::
        \\alpha = C_D(P) \\sqrt{\\tfrac{2\\gamma}{\\gamma-1}(P^{1-1/\\gamma}-1)},
        \\quad 1 \\le P \\le 1.894

        \\alpha = \\alpha(1.894)\\,(P/1.894)^{(\\gamma+1)/(2\\gamma)}, \\quad P > 1.894

    The public form of the flow term that :func:`derivatives` evaluates (the same
    function, :func:`_alpha`).

    Parameters
    ----------
    P : float
        Bag pressure / ambient pressure [-].

    Returns
    -------
    float
        Non-dimensional mass flow out of the bag per unit ``Q`` [-]; negative for
        inflow (``P < 1``), see the module notes for the inflow model.

    References
    ----------
    Browning (1963), eq. (1) and the orifice law that follows it.
    """
    return _alpha(P, P**_INV_GAMMA)


@njit(**JIT_OPTIONS)
def beta(P: float) -> float:
    """Bag air density over ambient, ``beta(P) = P^(1/gamma)``, of eq. (1).

    Parameters
    ----------
    P : float
        Bag pressure / ambient pressure [-].

    Returns
    -------
    float
        ``beta`` [-]. :func:`derivatives` evaluates the same power inline.

    References
    ----------
    Browning (1963), eq. (1): the adiabatic relation ``rho = rho_a P^(1/gamma)``.
    """
    return P**_INV_GAMMA


@njit(**JIT_OPTIONS)
def eps(P: float) -> float:
    """``eps(P) = P^(1/gamma - 1) / gamma = d beta / dP``, of eq. (1).

    Parameters
    ----------
    P : float
        Bag pressure / ambient pressure [-].

    Returns
    -------
    float
        ``eps`` [-]. :func:`derivatives` evaluates it inline as
        ``beta / (gamma P)``, which equals this to rounding.

    References
    ----------
    Browning (1963), eq. (1).
    """
    return P ** (_INV_GAMMA - 1.0) * _INV_GAMMA


@njit(**JIT_OPTIONS)
def linear_area(P: float, k: float) -> float:
    """Linear (Hookean, first-order) fabric law ``g(P) = 1 + k (P - 1)`` [-]."""
    return 1.0 + k * (P - 1.0)


@njit(**JIT_OPTIONS)
def linear_area_slope(P: float, k: float) -> float:
    """Slope of the linear fabric law, ``g'(P) = k`` [-]."""
    return k


#: The discharge law :func:`derivatives_with` uses when given no constant: the study's.
#: The solver compiles a copy with this name bound to a user's law
#: (:func:`airbag_tables.core.variants.custom_discharge`).
discharge_law = discharge_coefficient

#: The fabric law the compiled model functions use: the tabulated linear law. The
#: solver compiles a separate copy of the model and integrator with these two names
#: bound to a user's law (``airbag_tables.solver.api._kernels``).
fabric_area = linear_area
fabric_area_slope = linear_area_slope


@njit(**JIT_OPTIONS)
def derivatives(P, y, v, Q, R, S, k, airborne):
    """Right-hand side of equations (1g) and (2g).

    .. math::
        \\frac{dP}{dT} = -\\frac{\\alpha Q + g \\beta\\, dy/dT}{(g\\epsilon + \\beta g') y},
        \\qquad \\frac{d^2y}{dT^2} = R\\,(-1 + g (P-1) S)

    Parameters
    ----------
    P, y, v : float
        Pressure ratio, height ratio and ``dy/dT`` [-].
    Q, R, S : float
        Orifice (0 while the patch holds), height and loading parameters [-].
    k : float
        Parameter of the fabric law (:data:`fabric_area`) [-].
    airborne : bool
        The load has risen above the full bag height (``y > 1``): the bag hangs at
        full height under it, off the ground, so it exerts no force; its volume is
        fixed and only the orifice flow changes its pressure.

    Returns
    -------
    tuple of float
        ``(dP/dT, dy/dT, d2y/dT2)`` [-].
    """
    b = P**_INV_GAMMA
    gp = fabric_area(P, k)
    capacity = gp * b * _INV_GAMMA / P + b * fabric_area_slope(P, k)
    flow = _alpha(P, b) * Q if Q > 0.0 else 0.0
    if airborne:
        return -flow / capacity, v, -R
    return -(flow + gp * b * v) / (capacity * y), v, R * (gp * (P - 1.0) * S - 1.0)


@njit(**JIT_OPTIONS)
def _alpha_with(P, b, cd):
    # alpha(P) with a constant discharge coefficient cd > 0, or with discharge_law
    # (cd <= 0) evaluated at the upstream/downstream ratio, frozen at 1.894 when choked.
    if P >= 1.0:
        c = cd if cd > 0.0 else discharge_law(min(P, _PC))
        if P >= _PC:
            return c * _PHI_CRIT * (P / _PC) ** _CHOKE_EXPONENT
        return c * math.sqrt(max(0.0, _FLOW_COEF * (P / b - 1.0)))
    c = cd if cd > 0.0 else discharge_law(min(1.0 / P, _PC))
    if P > 1.0 / _PC:
        return -c * b * math.sqrt(max(0.0, _FLOW_COEF * (1.0 - P / b)))
    return -c * _PHI_IN_CHOKED


@njit(**JIT_OPTIONS)
def canopy_drag(v, drag):
    """Canopy drag on the load over its weight, ``-v |v|`` when ``drag`` (else 0) [-].

    The canopy's drag equals the weight at the descent speed (``v = -1``) and goes as
    the speed squared, against the motion: ``(dy/dT)^2`` upwards while the load
    descends (a canopy left inflated, one of the later variants), downwards on a rebound.
    """
    return -v * abs(v) if drag else 0.0


@njit(**JIT_OPTIONS)
def derivatives_with(P, y, v, Q, R, S, k, airborne, cd, drag):
    """:func:`derivatives` with another discharge law and, optionally, canopy drag.

    .. math::
        \frac{d^2y}{dT^2} = R\\,(-1 + g (P-1) S - v |v|)

    Parameters
    ----------
    P, y, v, Q, R, S, k, airborne
        As in :func:`derivatives`.
    cd : float
        Constant discharge coefficient (``> 0``), or ``<= 0`` for the law
        :data:`discharge_law` of the pressure ratio (the study's unless rebound),
        evaluated at ``min(r, 1.894)`` as the study freezes its law when choked [-].
    drag : bool
        The canopy stays inflated during the stroke (:func:`canopy_drag`).

    Returns
    -------
    tuple of float
        ``(dP/dT, dy/dT, d2y/dT2)`` [-].
    """
    b = P**_INV_GAMMA
    gp = fabric_area(P, k)
    capacity = gp * b * _INV_GAMMA / P + b * fabric_area_slope(P, k)
    flow = _alpha_with(P, b, cd) * Q if Q > 0.0 else 0.0
    d = canopy_drag(v, drag)
    if airborne:
        return -flow / capacity, v, R * (d - 1.0)
    return -(flow + gp * b * v) / (capacity * y), v, R * (gp * (P - 1.0) * S - 1.0 + d)


@njit(**JIT_OPTIONS)
def retardation_rate(P, v, dP, a, S, k, drag):
    """Time derivative of :func:`retardation` plus :func:`canopy_drag` [g per unit T].

    ``S (g' (P - 1) + g) dP/dT - 2 |v| d2y/dT2`` with drag, ``S (g'(P-1) + g) dP/dT``
    without; zero where the retardation peaks.
    """
    rate = S * (fabric_area_slope(P, k) * (P - 1.0) + fabric_area(P, k)) * dP
    return rate - 2.0 * abs(v) * a if drag else rate


@njit(**JIT_OPTIONS)
def retardation(P, S, k):
    """Retardation of the load in g while the bag stands on the ground.

    .. math:: n = g(P)\\,(P - 1)\\,S - 1

    Parameters
    ----------
    P : float
        Pressure ratio [-].
    S : float
        Bag-loading parameter [-].
    k : float
        Fabric-law parameter [-].

    Returns
    -------
    float
        Retardation [g]; ``N`` is its maximum over the stroke.
    """
    return fabric_area(P, k) * (P - 1.0) * S - 1.0


@njit(**JIT_OPTIONS)
def residual_energy(P1, R, S, k, y1):
    """Energy of the air left in the bag at impact, over the descent kinetic energy.

    .. math::
        E_{res} = R S \\mu, \\quad
        \\mu = 2 y_1 g(P_1) \\left(1 + \\tfrac{P_1}{\\gamma-1}
        - \\tfrac{\\gamma}{\\gamma-1} P_1^{1/\\gamma}\\right)

    For ``gamma = 1.4`` and ``g = 1`` this is the study's
    ``mu = 2 y1 (1 + 2.5 P1 - 3.5 P1^(5/7))``: the work the gas does on the load
    expanding adiabatically from ``P1`` to ambient.

    Parameters
    ----------
    P1 : float
        Bag pressure ratio at impact [-].
    R, S : float
        Height and loading parameters [-].
    k : float
        Fabric-law parameter [-].
    y1 : float
        Height ratio at impact, 0.15 [-].

    Returns
    -------
    float
        Residual energy fraction [-].

    Notes
    -----
    For extensible fabric the gas volume at impact is ``g(P1) B0 y1 h0`` and the
    expansion is taken at that (stretched) base area; the elastic energy of the fabric
    and the change of area during the expansion are neglected (first order in ``k``).
    """
    c = 1.0 / (GAMMA - 1.0)
    return R * S * 2.0 * y1 * fabric_area(P1, k) * (1.0 + c * P1 - GAMMA * c * P1**_INV_GAMMA)


#: Potential energy of the load over the usable stroke ``(1 - y_g) h0``, per unit R, over
#: its kinetic energy at touchdown: ``2 g (1 - y_g) h0 / u0^2 = 2 (1 - y_g) R``, the
#: study's 1.7 for ``y_g = 0.15`` [-].
STROKE_ENERGY_PER_R: float = 2.0 * (1.0 - GROUND_HEIGHT_RATIO)


def energy_efficiency(sigma: float, R: float) -> float:
    """Energy efficiency of a landing, ``E1 = (1 - sigma^2 + 1.7 R) / (1 + 1.7 R)``.

    The fraction of the load's kinetic and potential energy at touchdown that the bag
    absorbs: the potential energy of the ``(1 - y_g) h0 = 0.85 h0`` stroke is
    :data:`STROKE_ENERGY_PER_R` ``R = 1.7 R`` times the kinetic.

    Parameters
    ----------
    sigma : float
        Ground-impact speed ratio [-].
    R : float
        Height parameter [-].

    Returns
    -------
    float
        ``E1`` [-].
    """
    c = STROKE_ENERGY_PER_R
    return (1.0 - sigma**2 + c * R) / (1.0 + c * R)


def retardation_efficiency(N: float, sigma: float, R: float) -> float:
    """Retardation efficiency ``E2 = 1.7 N R / (1 - sigma^2)``; the closer to 1 the better.

    ``1.7 = 2 (1 - y_g)`` is :data:`STROKE_ENERGY_PER_R` (Browning 1963, Section 8.2).

    Parameters
    ----------
    N : float
        Peak retardation [g].
    sigma : float
        Ground-impact speed ratio [-].
    R : float
        Height parameter [-].

    Returns
    -------
    float
        ``E2`` [-]: the peak over the mean retardation a perfect absorber would need.
    """
    return STROKE_ENERGY_PER_R * N * R / (1.0 - sigma**2)


def hoop_tension_lbf_in(
    P_peak: float,
    diameter_ft: float,
    k: float = 0.0,
    pressure_lbf_ft2: float = AMBIENT_PRESSURE_LBF_FT2,
) -> float:
    """Peak fabric hoop tension of a cylindrical bag (no bulging) [lbf/in].

    ``H = (P_peak - 1) p_a D / 24`` with ``p_a`` in lbf/ft^2 and ``D`` in ft; for a
    stretching bag ``D`` is the stretched diameter ``D0 sqrt(g(P_peak))``. For an
    inextensible bag in the study's air ``P_peak - 1 = (N + 1)/S``, which gives the
    study's ``H = 88 (N + 1) D / S``.

    Parameters
    ----------
    P_peak : float
        Bag pressure ratio at the peak retardation [-].
    diameter_ft : float
        Unstretched bag diameter [ft].
    k : float, optional
        Linear fabric-law parameter [-].
    pressure_lbf_ft2 : float, optional
        Ambient pressure ``p_a`` of the landing site; the study's 2116.8 by default
        [lbf/ft^2].

    Returns
    -------
    float
        Hoop tension per unit height of fabric [lbf/in].
    """
    stretched = diameter_ft * math.sqrt(linear_area(P_peak, k))
    return (P_peak - 1.0) * pressure_lbf_ft2 * stretched / 24.0


@njit(**JIT_OPTIONS)
def burst_pressure_ratio(burst_psi: float) -> float:
    """Bag pressure ratio at which a patch of gauge strength ``burst_psi`` bursts.

    Parameters
    ----------
    burst_psi : float
        Gauge burst pressure of the orifice patch [psi]; 0 is the very weak patch of
        the basic theory.

    Returns
    -------
    float
        ``1 + burst_psi / 14.7`` [-].
    """
    return 1.0 + burst_psi / AMBIENT_PRESSURE_PSI


@dataclass(frozen=True)
class FabricLaw:
    """A fabric area law ``B = g(P) B0`` for extensible bags.

    Parameters
    ----------
    name : str
        Label used in reports.
    area : numba function ``(P, k) -> float``
        ``g(P, k)`` [-]; must equal 1 at ``P = 1``.
    slope : numba function ``(P, k) -> float``
        ``dg/dP`` [-].
    """

    name: str
    area: Callable[[float, float], float]
    slope: Callable[[float, float], float]


#: The tabulated law: linear (Hookean) fabric, ``g = 1 + k (P - 1)``.
LINEAR_FABRIC = FabricLaw("linear", linear_area, linear_area_slope)


def custom_fabric(
    area: Callable[[float], float],
    slope: Callable[[float], float],
    name: str = "custom",
) -> FabricLaw:
    """Build a fabric law from a user's ``g(P)`` and ``g'(P)``.

    Parameters
    ----------
    area : callable
        ``g(P)``, base area over its unstretched value [-]; plain arithmetic on a
        float so that numba can compile it; ``g(1)`` must be 1.
    slope : callable
        ``dg/dP`` [-].
    name : str, optional
        Label used in reports.

    Returns
    -------
    FabricLaw
        A law accepted by :func:`airbag_tables.solve` through its ``fabric`` argument.

    Raises
    ------
    ValueError
        If numba cannot compile the functions or ``g(1) != 1``.

    Examples
    --------
    >>> law = custom_fabric(lambda P: 1.0 + 0.2 * (P - 1.0), lambda P: 0.2)
    >>> round(law.area(1.5, 0.0), 6)
    1.1
    """
    try:
        area_jit = njit(area)
        slope_jit = njit(slope)

        @njit
        def g(P, k):
            return area_jit(P)

        @njit
        def dg(P, k):
            return slope_jit(P)

        g1, dg1 = float(g(1.0, 0.0)), float(dg(1.0, 0.0))
    except Exception as exc:  # numba raises several error types on a bad function
        msg = (
            f"fabric law {name!r} could not be compiled by numba: {exc}; "
            "write g(P) and g'(P) as plain arithmetic on a float"
        )
        raise ValueError(msg) from exc
    if not (math.isfinite(g1) and abs(g1 - 1.0) <= 1e-9):
        msg = (
            f"fabric law {name!r} must have g(1) = 1 (area unstretched at ambient), "
            f"got g(1) = {g1!r}"
        )
        raise ValueError(msg)
    if not math.isfinite(dg1):
        msg = f"fabric law {name!r} has a non-finite slope g'(1) = {dg1!r}"
        raise ValueError(msg)
    return FabricLaw(name, g, dg)
