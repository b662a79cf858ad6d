"""The glossary: one name per quantity, with its unit and long name.

Used for solver datasets, the HDF5 tables and exports alike (CF ``units`` and
``long_name`` attributes).
"""

from __future__ import annotations

_GLOSSARY: dict[str, tuple[str, str]] = {
    # name: (units, long_name)
    "Q": ("1", "orifice parameter a c / (B u0 sqrt(gamma))"),
    "R": ("1", "bag-height parameter h0 g / u0^2"),
    "S": ("1", "bag-loading parameter B p_a / (M g)"),
    "k": ("1", "linear fabric stretch coefficient, B = B0 (1 + k (P - 1))"),
    "burst_psi": ("psi", "gauge burst pressure of the orifice patch"),
    "N": ("g", "peak retardation of the load"),
    "sigma": ("1", "ground-impact speed over descent speed"),
    "T1": ("1", "non-dimensional compression time u0 t1 / h0"),
    "P1": ("1", "bag pressure over ambient at ground impact"),
    "residual_energy": ("1", "energy of the air left at impact over descent kinetic energy"),
    "bounces": ("1", "number of rebounds before ground impact"),
    "Q_bounce": (
        "1",
        "orifice parameter of the bounce line (smallest Q landing in one stroke), over eta",
    ),
    "xi": ("1", "landed-side orifice coordinate log(Q/Q_bounce) / log(Q_max/Q_bounce)"),
    "S_line": ("1", "bag-loading parameter S at the lookup side's nodes (the S axis, refined)"),
    "k_line": ("1", "fabric coefficient k at the lookup side's nodes (over the k axis's range)"),
    "eta": (
        "1",
        "lookup burst coordinate burst_psi / cap: cap = burst_threshold_psi up to the "
        "largest burst_psi, bending smoothly above it",
    ),
    "burst_threshold_psi": ("psi", "largest patch burst pressure that still bursts"),
    "N_landed": ("g", "peak retardation on the landed side of the bounce line"),
    "sigma_landed": ("1", "ground-impact speed ratio on the landed side of the bounce line"),
    "T1_landed": ("1", "compression time ratio on the landed side of the bounce line"),
    "residual_energy_landed": ("1", "residual energy on the landed side of the bounce line"),
    "status_landed": ("1", "outcome on the landed side of the bounce line (-1: no landing)"),
    "lookup_grade": (
        "1",
        "lookup error in the landed-side cell over the tolerance, times 10: at its "
        "re-check points, the surplus added, where interpolation_grade is 6-250, and "
        "interpolation_grade elsewhere (254: not checked, no corner lands in one stroke; "
        "255: the lookup fails there)",
    ),
    "interpolation_grade": (
        "1",
        "interpolation error at the landed-side cell's midpoint (and k = 0 / no-patch "
        "face points) over the tolerance, times 10, before the surplus (254: not "
        "checked; 255: the lookup fails there)",
    ),
    "lookup_surplus": (
        "1",
        "interpolation error at the cell check's points, in log(N + 1), sigma^2, log(T1) "
        "and E_res, which the lookup adds back (NaN: not measured)",
    ),
    "k_check": ("1", "fabric stretch k of the cell check's points (first: its first node's face)"),
    "eta_check": ("1", "burst coordinate eta of the cell check's points (first: no patch)"),
    "lifted": ("1", "the bag lifts the load again after impact (1) or not (0)"),
    "status": ("1", "outcome of the integration"),
    "T": ("1", "non-dimensional time u0 t / h0"),
    "P": ("1", "bag pressure over ambient pressure"),
    "y": ("1", "bag height over initial bag height"),
    "dydT": ("1", "non-dimensional load velocity dy/dT (negative downwards)"),
    "retardation": ("g", "retardation of the load"),
}


def variable_attrs(name: str) -> dict[str, str]:
    """CF attributes (``units``, ``long_name``) of a named quantity.

    Parameters
    ----------
    name : str
        A name from the package glossary.

    Returns
    -------
    dict
        ``{"units": ..., "long_name": ...}``.
    """
    units, long_name = _GLOSSARY[name]
    return {"units": units, "long_name": long_name}
