"""The solver's public API: one landing (:func:`solve`) or many (:func:`solve_many`).

Integrates Browning's (1963) eq. (1) for the bag pressure and eq. (2) for the load
motion, with the bursting patch and extensible fabric (base area ``g(P) B0``), by the
compiled integrator of :mod:`.integrate`; the inputs are checked first (bad input
raises ``ValueError`` before any work) and a landing that fails is a :class:`Status`,
never an exception. :class:`Solution` and :class:`Solutions` are the results.

A user's fabric law (:func:`airbag_tables.custom_fabric`) gets its own compiled copy
of the integrator (:func:`_kernels`): the equations stay written once, in
:mod:`airbag_tables.core.model`.

References
----------
A. C. Browning, 'A theoretical study of air bag shock absorbers for parachuted loads',
Royal Aircraft Establishment, Feb. 1963: eqs. (1) and (2), the bursting patch, the
extensible fabric, and Table 1 (the RAE drop tests, the doctest below).
"""

from __future__ import annotations

import collections
import functools
import types
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numba import njit
from numba.core.dispatcher import Dispatcher

from ..core.constants import AMBIENT_PRESSURE_PSI, GROUND_HEIGHT_RATIO
from ..core.glossary import variable_attrs
from ..core.model import LINEAR_FABRIC, FabricLaw, burst_pressure_ratio, retardation
from ..core.validation import (
    DOMAIN,
    broadcast_inputs,
    check_parameter,
    check_positive_int,
    check_scalar,
)
from ..core.variants import VENT_CUSTOM, DischargeLaw, VentLaw
from .integrate import (
    ATOL,
    MAX_STEPS,
    RTOL,
    T_MAX,
    _integrate_batch,
    _integrate_batch_parallel,
    integrate_point,
)
from .options import PLAIN, PLAIN_ROW, check_variants, options_rows
from .state import RESULT_FIELDS
from .status import STATUSES, Status

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "ATOL",
    "MAX_STEPS",
    "RTOL",
    "T_MAX",
    "Solution",
    "Solutions",
    "Status",
    "solve",
    "solve_many",
]

#: The kernel's results of one landing by name (:data:`.state.RESULT_FIELDS`).
_Results = collections.namedtuple("_Results", RESULT_FIELDS)

#: The names under which the model's compiled functions call the fabric law.
_FABRIC_NAMES = ("fabric_area", "fabric_area_slope")


def _rejit(dispatcher: Any, bindings: dict[str, Any]) -> Any:
    """A fresh compilation of ``dispatcher`` with some of its global names rebound.

    Compiled with numpy's error model: a division by zero gives inf or NaN, which the
    integrator rejects like any non-finite step, instead of raising from inside the
    compiled code (a user's law can make the bag's capacity ``g eps + beta g'``
    vanish). Valid divisions round exactly as before.
    """
    py = dispatcher.py_func
    scope = dict(py.__globals__)
    scope.update(bindings)
    func = types.FunctionType(py.__code__, scope, py.__name__, py.__defaults__, py.__closure__)
    return njit(func, error_model="numpy")


def _bind_law(dispatcher: Any, law: dict[str, Any], done: dict[int, Any]) -> Any:
    """``dispatcher``, or its copy compiled against ``law`` if it reaches the fabric law.

    A compiled function reaches the law when it calls ``fabric_area`` or
    ``fabric_area_slope``, or calls a compiled function that does: every such function
    is found by following the global names of the code, so a function added to the
    solver later cannot be left calling the linear law.
    """
    if id(dispatcher) in done:
        return done[id(dispatcher)]
    py = dispatcher.py_func
    bindings: dict[str, Any] = {}
    for name in py.__code__.co_names:
        if name in law:
            bindings[name] = law[name]
            continue
        callee = py.__globals__.get(name)
        if isinstance(callee, Dispatcher):
            bound = _bind_law(callee, law, done)
            if bound is not callee:
                bindings[name] = bound
    done[id(dispatcher)] = _rejit(dispatcher, bindings) if bindings else dispatcher
    return done[id(dispatcher)]


@functools.cache
def _kernels(
    law: FabricLaw, discharge: DischargeLaw | None = None, vent: VentLaw | None = None
) -> tuple[Any, Any, Any]:
    """The integrator, batch integrator and retardation compiled for a fabric law.

    The tabulated linear law uses the package's own functions, which numba caches on
    disk. Any other law gets a private copy of every compiled function that reaches
    ``fabric_area``/``fabric_area_slope`` (:func:`_bind_law`), with those two names
    bound to the law (compiled once per law and process): the equations stay written
    once, in :mod:`airbag_tables.core.model`. A custom discharge law (``discharge``)
    and a custom vent law (``vent``) are bound the same way, to the names
    ``discharge_law`` and ``vent_law``.
    """
    names: dict[str, Any] = {}
    if law is not LINEAR_FABRIC:
        names.update(zip(_FABRIC_NAMES, (law.area, law.slope), strict=True))
    if discharge is not None:
        names["discharge_law"] = discharge.func
    if vent is not None and vent.kind == VENT_CUSTOM:
        names["vent_law"] = vent.func
    if not names:
        return integrate_point, _integrate_batch, retardation
    done: dict[int, Any] = {}
    bound = (_bind_law(f, names, done) for f in (integrate_point, _integrate_batch, retardation))
    return tuple(bound)  # type: ignore[return-value]


@dataclass(frozen=True)
class Solution:
    """Result of one landing (:func:`solve`).

    Attributes
    ----------
    Q, R, S, k, burst_psi : float
        Inputs: orifice, height and loading parameters [-], fabric parameter [-],
        patch burst pressure [psi].
    N : float
        Peak retardation [g]; NaN unless the load landed.
    sigma : float
        Ground-impact speed over descent speed [-].
    T1 : float
        Non-dimensional compression time, ``u0 t1 / h0`` [-].
    P1 : float
        Bag pressure over ambient at impact [-].
    residual_energy : float
        Energy of the air left at impact over the descent kinetic energy [-].
    bounces : int
        Times the load came to rest and rebounded before reaching the ground.
    lifted : bool
        The bag lifts the load again after impact (retardation at impact >= 0,
        i.e. ``P1 >= 1 + 1/S`` for inextensible fabric).
    T_peak : float
        Time of the peak retardation [-].
    P_peak : float
        Bag pressure over ambient at the peak retardation [-] (it sets the peak fabric
        hoop tension).
    N_flow : float
        Largest retardation at a pressure maximum with the orifice open [g]; NaN when
        the pressure peaks only at the patch burst or at ground impact. ``N`` is the
        largest of this, the retardation at the burst and the one at impact.
    status : Status
        Outcome; ``success`` is true when the load landed.
    n_steps, n_fev : int
        Steps taken and right-hand-side evaluations.
    history : xarray.Dataset or None
        Time history when requested.
    """

    Q: float
    R: float
    S: float
    k: float
    burst_psi: float
    N: float
    sigma: float
    T1: float
    P1: float
    residual_energy: float
    bounces: int
    lifted: bool
    T_peak: float
    P_peak: float
    N_flow: float
    status: Status
    n_steps: int
    n_fev: int
    history: Any = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        """True when the load reached the ground."""
        return self.status.landed

    @property
    def message(self) -> str:
        """Meaning of :attr:`status`."""
        return self.status.message

    def to_dict(self) -> dict[str, Any]:
        """Plain-type dictionary of the scalar results (for JSON)."""
        # the inputs, then the integrator's results but for its history length
        results = (f for f in RESULT_FIELDS if f != "n_hist")
        names = ("Q", "R", "S", "k", "burst_psi", *results)
        out = {name: getattr(self, name) for name in names}
        out["status"] = self.status.name
        out["message"] = self.message
        return out


@dataclass(frozen=True)
class Solutions:
    """Results of :func:`solve_many`, numpy arrays of the broadcast input shape.

    Float results (``N``, ``sigma``, ``T1``, ``P1``, ``residual_energy``, ``P_peak``,
    ``N_flow``) are NaN where ``status`` says the load did not land; ``status`` holds
    :class:`Status` codes.
    """

    Q: np.ndarray
    R: np.ndarray
    S: np.ndarray
    k: np.ndarray
    burst_psi: np.ndarray
    N: np.ndarray
    sigma: np.ndarray
    T1: np.ndarray
    P1: np.ndarray
    residual_energy: np.ndarray
    bounces: np.ndarray
    lifted: np.ndarray
    status: np.ndarray
    n_steps: np.ndarray
    P_peak: np.ndarray
    N_flow: np.ndarray

    @property
    def success(self) -> np.ndarray:
        """Boolean array: the load reached the ground."""
        return self.status <= Status.LANDED_AFTER_BOUNCE

    def to_dataset(self) -> xr.Dataset:
        """The results as an ``xarray.Dataset`` along one ``point`` dimension."""
        import xarray as xr

        data = {}
        for name in (
            "Q",
            "R",
            "S",
            "k",
            "burst_psi",
            "N",
            "sigma",
            "T1",
            "P1",
            "residual_energy",
            "bounces",
            "lifted",
            "status",
        ):
            data[name] = xr.Variable(
                ("point",), np.ravel(getattr(self, name)), variable_attrs(name)
            )
        return xr.Dataset(data)


def _fabric_for(k_given: bool, fabric: FabricLaw | None) -> FabricLaw:
    if fabric is None:
        return LINEAR_FABRIC
    if not isinstance(fabric, FabricLaw):
        msg = (
            f"invalid `fabric` {fabric!r}; pass None (linear law with `k`) or a "
            "FabricLaw from airbag_tables.custom_fabric"
        )
        raise ValueError(msg)
    if k_given and fabric is not LINEAR_FABRIC:
        msg = (
            "`k` is the parameter of the linear fabric law; leave it at 0 when passing "
            "a custom `fabric`"
        )
        raise ValueError(msg)
    return fabric


def _check_options(rtol: float, atol: float, t_max: float, max_steps: int) -> None:
    check_scalar("rtol", rtol, low=1e-13, high=1e-2)
    check_scalar("atol", atol, low=1e-15, high=1e-2)
    check_scalar("t_max", t_max, low=1e-6, high=1e6)
    check_positive_int("max_steps", max_steps)


def _check_point(Q: Any, R: Any, S: Any, k: Any, burst_psi: Any) -> tuple[float, ...]:
    """``(Q, R, S, k, burst_psi)`` as floats, each checked against its domain."""
    return (
        check_parameter("Q", Q),
        check_parameter("R", R),
        check_parameter("S", S),
        check_parameter("k", k),
        check_parameter("burst_psi", burst_psi),
    )


def _solution(point: tuple[float, ...], values: tuple, status: Status, history: Any) -> Solution:
    """The :class:`Solution` of one landing from its inputs and the kernel's results
    (the tuple of :data:`.state.RESULT_FIELDS`)."""
    res = _Results._make(values)
    landed = status.landed
    Q, R, S, k, burst_psi = point
    nan = np.nan
    fields = {
        "Q": Q,
        "R": R,
        "S": S,
        "k": k,
        "burst_psi": burst_psi,
        "N": res.N if landed else nan,
        "sigma": res.sigma,
        "T1": res.T1,
        "P1": res.P1,
        "residual_energy": res.residual_energy,
        "bounces": res.bounces,
        "lifted": res.lifted,
        "T_peak": res.T_peak if landed else nan,
        "P_peak": res.P_peak if landed else nan,
        "N_flow": res.N_flow if landed else nan,
        "status": status,
        "n_steps": res.n_steps,
        "n_fev": res.n_fev,
        "history": history,
    }
    # the frozen dataclass's __init__ without its 19 object.__setattr__ calls (4.8 us
    # -> 1 us a solve: the inversions' inner loops make thousands); same instance
    sol = object.__new__(Solution)
    sol.__dict__.update(fields)
    return sol


def solve(
    Q: float,
    R: float,
    S: float,
    *,
    k: float = 0.0,
    burst_psi: float = 0.0,
    fabric: FabricLaw | None = None,
    discharge: float | DischargeLaw | None = None,
    residual_stroke: float = GROUND_HEIGHT_RATIO,
    prepressure_psi: float = 0.0,
    vent: VentLaw | None = None,
    parachute_drag: bool = False,
    history: bool = False,
    rtol: float = RTOL,
    atol: float = ATOL,
    t_max: float = T_MAX,
    max_steps: int = MAX_STEPS,
) -> Solution:
    """Integrate one landing of Browning's vented air bag.

    Parameters
    ----------
    Q : float
        Orifice parameter ``a c / (B u0 sqrt(gamma))``, ``>= 0`` (0: no orifice) [-].
    R : float
        Bag-height parameter ``h0 g / u0^2``, ``> 0`` [-].
    S : float
        Bag-loading parameter ``B p_a / (M g)``, ``> 0`` [-].
    k : float, optional
        Stretch of the linear fabric law ``g = 1 + k (P - 1)``, ``>= 0``; 0 is
        inextensible fabric [-].
    burst_psi : float, optional
        Gauge burst pressure of the orifice patch, ``>= 0``; 0 is the very weak patch
        of the basic theory [psi].
    fabric : FabricLaw, optional
        A user's fabric law from :func:`airbag_tables.custom_fabric` instead of the
        linear one (then ``k`` must stay 0).
    discharge : float or DischargeLaw, optional
        The orifice's discharge coefficient: None for the study's
        ``C_D = 0.9 - 0.3/P`` (frozen at its 1.894 value when choked), a constant in
        ``(0, 1.2]``, or a law from :func:`airbag_tables.custom_discharge` [-].
    residual_stroke : float, optional
        Height ratio ``y_g`` at which the load reaches the ground, ``0 <= y_g < 1``;
        the study's 0.15 (the packed bag's lost stroke). ``N``, ``sigma``, ``T1``, ``P1``
        and ``residual_energy`` are taken there [-]. Eq. (1) is singular at ``y = 0``
        (``dP/dT`` has ``y`` in its denominator): for ``y_g = 0`` the ground event is
        ``y = 1e-9`` (:data:`~airbag_tables.solver.options.Y_FLOOR`), located on the
        step's continuous extension as the 0.15 of the study is. Approaching it the
        pressure is stiff (it relaxes, ever faster, to where the outflow matches the
        shrinking volume), so both tolerances are tightened 100-fold and the height
        is controlled relative to itself (about twice the steps; the accuracy is then
        that of the study's stroke, tests/test_solver_options.py). The last
        ``1e-9 h0`` is crossed at the impact speed (added to ``T1``) and the residual
        energy there is 0.
    prepressure_psi : float, optional
        Gauge pressure in the bag at first contact, ``>= 0``; the bag is sealed until
        contact, so ``P(0) = 1 + p0/14.7``; a patch must burst above it [psi].
    vent : VentLaw, optional
        How the orifice area varies: :func:`airbag_tables.double_orifice`,
        :func:`airbag_tables.relief_valve` or :func:`airbag_tables.custom_vent`;
        None is one fixed orifice. The patch composes with each (no flow until it
        bursts).
    parachute_drag : bool, optional
        The canopy stays inflated during the stroke: its drag, the weight at the
        descent speed going as the speed squared, adds ``(dy/dT)^2`` to the
        retardation while the load descends
        (:func:`airbag_tables.core.model.derivatives_with`).
    history : bool, optional
        Also return the time history (every step, the peak and the impact) as
        :attr:`Solution.history`, an ``xarray.Dataset``.
    rtol, atol : float, optional
        Integrator tolerances [-].
    t_max : float, optional
        Non-dimensional time limit [-].
    max_steps : int, optional
        Step limit.

    Returns
    -------
    Solution
        Results with a :class:`Status`. A load that does not land is a status, not an
        exception.

    Raises
    ------
    ValueError
        If an argument is non-finite or out of its domain (before any work).

    Examples
    --------
    RAE drop 1 of Table 1 (printed N = 7.53, sigma = 0.233, T1 = 2.10):

    >>> sol = solve(1.38, 0.179, 22.2)
    >>> round(sol.N, 2), round(sol.sigma, 3), round(sol.T1, 2)
    (7.51, 0.233, 2.09)
    """
    point = _check_point(Q, R, S, k, burst_psi)
    law = _fabric_for(point[3] != 0.0, fabric)
    plain = (
        discharge is None
        and vent is None
        and parachute_drag is False
        and type(residual_stroke) is float
        and residual_stroke == GROUND_HEIGHT_RATIO
        and type(prepressure_psi) in (float, int)
        and prepressure_psi == 0.0
    )
    if plain:  # the study's bag: no checks to make, the default row
        var, opts = PLAIN, PLAIN_ROW
    else:
        y_g = np.asarray(check_scalar("residual_stroke", residual_stroke))
        p0 = np.asarray(check_scalar("prepressure_psi", prepressure_psi))
        var = check_variants(discharge, y_g, p0, vent, parachute_drag, np.asarray(point[4]))
        p0_ratio = 1.0 + p0 / AMBIENT_PRESSURE_PSI
        opts = options_rows(1, y_g, p0_ratio, var.cd, var.drag, var.vent)[0]
    _check_options(rtol, atol, t_max, max_steps)
    cap = 2 * max_steps + 8 if history else 1
    hist = np.empty((cap, 4))
    options = (float(rtol), float(atol), float(t_max), int(max_steps), history, hist, opts)
    kernels = _kernels(law, var.discharge_law, var.vent_law)
    code, values = kernels[0](*point[:4], burst_pressure_ratio(point[4]), *options)
    status = STATUSES[code]
    hist_ds = None
    if history:
        n_hist = min(_Results._make(values).n_hist, cap)
        hist_ds = _history_dataset(hist[:n_hist], point[2], point[3], law, status, var.drag)
    return _solution(point, values, status, hist_ds)


def _history_dataset(
    hist: np.ndarray, S: float, k: float, law: FabricLaw, status: Status, drag: bool
) -> xr.Dataset:
    import xarray as xr

    T, P, y, v = hist.T
    on_bag = y <= 1.0
    retard = _kernels(law)[2]  # the model's retardation, bound to this fabric law
    ret = np.array([retard(p, S, k) for p in P])
    if drag:  # the canopy's drag, as core.model.canopy_drag
        ret = ret - v * np.abs(v)
    ret = np.where(on_bag, ret, -1.0)
    ds = xr.Dataset(
        {
            "P": ("T", P, variable_attrs("P")),
            "y": ("T", y, variable_attrs("y")),
            "dydT": ("T", v, variable_attrs("dydT")),
            "retardation": ("T", ret, variable_attrs("retardation")),
        },
        coords={"T": ("T", T, variable_attrs("T"))},
    )
    ds.attrs["status"] = status.name
    return ds


def solve_many(
    Q: Any,
    R: Any,
    S: Any,
    k: Any = 0.0,
    burst_psi: Any = 0.0,
    *,
    fabric: FabricLaw | None = None,
    discharge: float | DischargeLaw | None = None,
    residual_stroke: Any = GROUND_HEIGHT_RATIO,
    prepressure_psi: Any = 0.0,
    vent: VentLaw | None = None,
    parachute_drag: bool = False,
    rtol: float = RTOL,
    atol: float = ATOL,
    t_max: float = T_MAX,
    max_steps: int = MAX_STEPS,
    parallel: bool = False,
) -> Solutions:
    """Integrate many landings; arguments broadcast like numpy arrays.

    Parameters
    ----------
    Q, R, S, k, burst_psi : array_like
        As in :func:`solve` [-] (``burst_psi`` in [psi]); shapes must broadcast.
    fabric : FabricLaw, optional
        A custom fabric law (then ``k`` must be 0).
    discharge, vent, parachute_drag
        The variants, as in :func:`solve`, one for the whole batch.
    residual_stroke, prepressure_psi : array_like
        As in :func:`solve`; they broadcast with the parameters.
    rtol, atol, t_max, max_steps
        Integrator options, as in :func:`solve`.
    parallel : bool, optional
        Spread the points over numba's threads (linear fabric law only; a custom law
        runs on one thread). Leave it off inside worker processes that already share
        the cores, as the table build's are.

    Returns
    -------
    Solutions
        Arrays of the broadcast shape. A point that fails carries its status and NaN
        results; it never stops the rest of the batch.

    Raises
    ------
    ValueError
        If a value is non-finite or out of domain, or the shapes do not broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> out = solve_many(np.array([1.0, 1.5]), 0.2, 15.0)
    >>> out.N.shape, [s.name for s in map(Status, out.status)]
    ((2,), ['LANDED', 'LANDED'])
    """
    arrays = broadcast_inputs(
        {"Q": Q, "R": R, "S": S, "k": k, "burst_psi": burst_psi},
        domains=DOMAIN,
    )
    law = _fabric_for(bool(np.any(arrays["k"] != 0.0)), fabric)
    y_g = np.asarray(residual_stroke, dtype=np.float64)
    p0 = np.asarray(prepressure_psi, dtype=np.float64)
    var = check_variants(discharge, y_g, p0, vent, parachute_drag, arrays["burst_psi"])
    if y_g.ndim or p0.ndim:  # the options broadcast with the parameters
        try:
            *values, y_g, p0 = np.broadcast_arrays(*arrays.values(), y_g, p0)
        except ValueError:
            msg = (
                f"`residual_stroke` {y_g.shape} and `prepressure_psi` {p0.shape} must "
                f"broadcast with the parameters' shape {arrays['Q'].shape}"
            )
            raise ValueError(msg) from None
        arrays = dict(zip(arrays, values, strict=True))
    _check_options(rtol, atol, t_max, max_steps)
    shape = arrays["Q"].shape
    flat = {name: np.ascontiguousarray(a, dtype=np.float64).ravel() for name, a in arrays.items()}
    n = flat["Q"].size
    out_f = np.empty((7, n))
    out_i = np.empty((4, n), dtype=np.int64)
    P_burst = burst_pressure_ratio(flat["burst_psi"])
    inputs = (flat["Q"], flat["R"], flat["S"], flat["k"], P_burst)
    if y_g.ndim == 0:  # one row for the batch
        opts = options_rows(1, y_g, 1.0 + p0 / AMBIENT_PRESSURE_PSI, var.cd, var.drag, var.vent)
    else:
        y_b, p_b = y_g.ravel(), p0.ravel()
        opts = options_rows(n, y_b, 1.0 + p_b / AMBIENT_PRESSURE_PSI, var.cd, var.drag, var.vent)
    options = (float(rtol), float(atol), float(t_max), int(max_steps), out_f, out_i, opts)
    kernels = _kernels(law, var.discharge_law, var.vent_law)
    plain = law is LINEAR_FABRIC and kernels[1] is _integrate_batch
    kernel = _integrate_batch_parallel if parallel and plain else kernels[1]
    kernel(*inputs, *options)
    return _solutions(arrays, out_f, out_i, shape)


def _solutions(
    arrays: dict[str, np.ndarray], out_f: np.ndarray, out_i: np.ndarray, shape: tuple
) -> Solutions:
    """The :class:`Solutions` of a batch from its inputs and the kernel's outputs."""
    return Solutions(
        Q=arrays["Q"],
        R=arrays["R"],
        S=arrays["S"],
        k=arrays["k"],
        burst_psi=arrays["burst_psi"],
        N=out_f[0].reshape(shape),
        sigma=out_f[1].reshape(shape),
        T1=out_f[2].reshape(shape),
        P1=out_f[3].reshape(shape),
        residual_energy=out_f[4].reshape(shape),
        P_peak=out_f[5].reshape(shape),
        N_flow=out_f[6].reshape(shape),
        bounces=out_i[1].reshape(shape).astype(np.int32),
        lifted=out_i[2].reshape(shape).astype(bool),
        status=out_i[0].reshape(shape).astype(np.int8),
        n_steps=out_i[3].reshape(shape).astype(np.int32),
    )
