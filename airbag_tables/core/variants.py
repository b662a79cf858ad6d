"""The variants of the basic bag Browning (1963) proposes: vent laws and discharge laws.

Each variant changes one piece of equations (1)-(2) (the study's proposals in Sections
8.2, 8.3 and 9, and later practice); this module holds the laws as objects, their
checks and the compiled orifice-area factor. The solver (:func:`airbag_tables.solve`)
takes them through its ``vent`` and ``discharge`` options.

Vent laws multiply the orifice parameter in force by an area factor ``f``:
``Q -> f Q`` in eq. (1), after the patch (if any) has burst:

* :func:`double_orifice` (Fig. 24, Section 8.3): ``f = area_ratio`` while the load is
  below ``at_height`` (a fraction of h0), else 1. It is a function of the stroke: on a
  rebound above ``at_height`` the full orifice is back. The switch is an event located
  exactly by the solver.
* :func:`relief_valve` (Section 9, the variable orifice):
  ``f = clip((p - p_open) / (p_full - p_open), 0, 1)`` in gauge pressure: shut below
  ``open_psi``, fully open above ``full_psi``, closing again as the pressure falls.
  Both pressures are events located exactly. Below ambient the valve is shut, so no
  air flows back in on a rebound; a valve that shuts above the pressure that carries
  the load (``S (P - 1) > 1``) traps it on an air spring that never lands
  (``NOT_LANDED``).
* :func:`custom_vent`: ``f = f(P, y)``, a user's function compiled by numba; it should
  be continuous (the solver locates no events of it).

Discharge laws replace the study's ``C_D = 0.9 - 0.3/P``: a constant, or
:func:`custom_discharge` of a user's ``C_D(r)`` (``r`` the upstream/downstream pressure
ratio, evaluated at ``min(r, 1.894)``: the coefficient is frozen when choked, as the
study's is).

References
----------
Browning (1963), Sections 8.2, 8.3 (Fig. 24) and 9; eq. (1).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import njit

from .constants import AMBIENT_PRESSURE_PSI, CRITICAL_PRESSURE_RATIO
from .jit import JIT_OPTIONS

#: The kinds of vent law, as the compiled solver sees them.
VENT_NONE, VENT_DOUBLE_ORIFICE, VENT_RELIEF_VALVE, VENT_CUSTOM = 0, 1, 2, 3
#: Largest discharge coefficient accepted [-] (a well-rounded nozzle is about 1).
DISCHARGE_MAX: float = 1.2


@njit(**JIT_OPTIONS)
def vent_law(P, y):
    """The user's vent law: rebound by the solver for :func:`custom_vent` [-]."""
    return 1.0


@njit(**JIT_OPTIONS)
def vent_area_factor(kind, a, b, below, P, y):
    """Orifice area over its design value for the vent law ``kind`` at ``(P, y)`` [-].

    ``a, b`` are the law's parameters (``area_ratio`` and ``at_height``, or the
    opening and full-open pressure ratios); ``below`` says the load is below the
    double orifice's switch height (a phase of the solver, set at the event).
    """
    if kind == VENT_DOUBLE_ORIFICE:
        return a if below else 1.0
    if kind == VENT_RELIEF_VALVE:
        return min(1.0, max(0.0, (P - a) / (b - a)))
    if kind == VENT_CUSTOM:
        return vent_law(P, y)
    return 1.0


@dataclass(frozen=True)
class VentLaw:
    """A vent law: how the orifice area varies (module docstring).

    Parameters
    ----------
    name : str
        Label used in reports.
    kind : int
        One of ``VENT_DOUBLE_ORIFICE``, ``VENT_RELIEF_VALVE``, ``VENT_CUSTOM``.
    a, b : float
        ``area_ratio`` [-] and ``at_height`` [-]; or the opening and full-open
        pressures as ratios to ambient [-]; unused for a custom law.
    func : numba function ``(P, y) -> float`` or None
        The custom law.
    """

    name: str
    kind: int
    a: float = 0.0
    b: float = 0.0
    func: Callable[[float, float], float] | None = None


def _finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        msg = f"`{name}` must be finite, got {value!r}"
        raise ValueError(msg)
    return value


def double_orifice(area_ratio: float, at_height: float) -> VentLaw:
    """The double orifice of Fig. 24: the area becomes ``area_ratio`` of it below ``at_height``.

    Parameters
    ----------
    area_ratio : float
        Orifice area in the latter stroke over the design area, ``>= 0`` [-].
    at_height : float
        Height ratio ``y`` below which the smaller area holds; the solver checks
        ``residual_stroke < at_height < 1`` [-].

    Returns
    -------
    VentLaw

    Examples
    --------
    >>> double_orifice(0.5, 0.6).name
    'double orifice 0.5 below y = 0.6'
    """
    r, ys = _finite("area_ratio", area_ratio), _finite("at_height", at_height)
    if r < 0.0:
        msg = f"`area_ratio` must be >= 0, got {area_ratio!r}"
        raise ValueError(msg)
    if not 0.0 < ys < 1.0:
        msg = f"`at_height` must be in (residual_stroke, 1), got {at_height!r}"
        raise ValueError(msg)
    return VentLaw(f"double orifice {r:g} below y = {ys:g}", VENT_DOUBLE_ORIFICE, r, ys)


def relief_valve(open_psi: float, full_psi: float) -> VentLaw:
    """A relief valve: shut below ``open_psi``, fully open above ``full_psi`` (gauge).

    Parameters
    ----------
    open_psi : float
        Gauge pressure at which the valve starts to open, ``>= 0`` [psi].
    full_psi : float
        Gauge pressure at which it is fully open, ``> open_psi`` [psi].

    Returns
    -------
    VentLaw
    """
    po, pf = _finite("open_psi", open_psi), _finite("full_psi", full_psi)
    if po < 0.0:
        msg = f"`open_psi` must be >= 0 psi, got {open_psi!r}"
        raise ValueError(msg)
    if not po < pf:
        msg = f"`open_psi` must be < `full_psi` = {full_psi!r} psi, got {open_psi!r}"
        raise ValueError(msg)
    return VentLaw(
        f"relief valve {po:g}-{pf:g} psi",
        VENT_RELIEF_VALVE,
        1.0 + po / AMBIENT_PRESSURE_PSI,
        1.0 + pf / AMBIENT_PRESSURE_PSI,
    )


def custom_vent(f: Callable[[float, float], float], name: str = "custom vent") -> VentLaw:
    """A vent law from a user's area factor ``f(P, y)`` (compiled by numba).

    Parameters
    ----------
    f : callable
        ``(P, y) -> float``, the orifice area over its design value, ``>= 0``; plain
        arithmetic on floats, continuous in P and y [-].
    name : str, optional
        Label used in reports.

    Returns
    -------
    VentLaw
    """
    try:
        fj = njit(f)
        f1 = float(fj(1.0, 1.0))
    except Exception as exc:  # numba raises several error types on a bad function
        msg = f"vent law {name!r} could not be compiled by numba: {exc}"
        raise ValueError(msg) from exc
    if not (math.isfinite(f1) and f1 >= 0.0):
        msg = f"vent law {name!r} must give a finite area factor >= 0, got f(1, 1) = {f1!r}"
        raise ValueError(msg)
    return VentLaw(name, VENT_CUSTOM, func=fj)


@dataclass(frozen=True)
class DischargeLaw:
    """A discharge law ``C_D(r)`` of the upstream/downstream pressure ratio ``r``.

    Parameters
    ----------
    name : str
        Label used in reports.
    func : numba function ``(r) -> float``
        The law [-].
    """

    name: str
    func: Callable[[float], float]


def check_discharge_value(value: float, what: str = "`discharge`") -> float:
    """``value`` as a float if it is a discharge coefficient in (0, 1.2]."""
    c = float(value)
    if not (math.isfinite(c) and 0.0 < c <= DISCHARGE_MAX):
        msg = f"{what} must be in (0, {DISCHARGE_MAX}], got {value!r}"
        raise ValueError(msg)
    return c


def custom_discharge(f: Callable[[float], float], name: str = "custom discharge") -> DischargeLaw:
    """A discharge law from a user's ``C_D(r)``, compiled by numba as ``custom_fabric`` is.

    Parameters
    ----------
    f : callable
        ``r -> C_D`` for the pressure ratio ``1 <= r <= 1.894`` [-]; values must lie in
        ``(0, 1.2]`` there (checked on 33 points).
    name : str, optional
        Label used in reports.

    Returns
    -------
    DischargeLaw

    Examples
    --------
    >>> law = custom_discharge(lambda r: 0.9 - 0.3 / r, "study")
    >>> round(law.func(1.5), 6)
    0.7
    """
    try:
        fj = njit(f)
        values = [float(fj(r)) for r in np.linspace(1.0, CRITICAL_PRESSURE_RATIO, 33)]
    except Exception as exc:  # numba raises several error types on a bad function
        msg = f"discharge law {name!r} could not be compiled by numba: {exc}"
        raise ValueError(msg) from exc
    for r, c in zip(np.linspace(1.0, CRITICAL_PRESSURE_RATIO, 33), values, strict=True):
        check_discharge_value(c, f"discharge law {name!r} at r = {r:.4g}")
    return DischargeLaw(name, fj)
