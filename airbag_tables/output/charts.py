"""Charts (matplotlib, imported only here), PNG or SVG by the file suffix.

* :func:`data_chart`: the study's data chart for one loading S (and fabric stretch k
  and patch burst pressure): contours of N, sigma and T1 over the (Q, R) plane, the
  useful-bag region shaded and the bounce line marked.
* :func:`useful_regions_chart`: the useful-bag regions of several S overlaid.
* :func:`orifice_chart`: N, sigma and T1 against Q at fixed R and S.
* :func:`sensitivity_chart`: N and sigma contours over load x descent speed.
* :func:`residual_energy_chart`: the residual-energy 30 % curves.
* :func:`height_speed_chart`: bag height against descent speed for constant R.
* :func:`max_load_chart`: largest load per bag against diameter at 350 lb/ft^2.
* :func:`history_chart`: the time history of one landing.

Every function returns the figure and writes it when ``out`` is given.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.limits import DEFAULT_LOADINGS, USEFUL
from ..core.units import IN2_PER_FT2

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..solver import Solution
    from ..table.lookup import Tables
    from ..workflows.orifice_study import OrificeStudy
    from ..workflows.residual_energy import ResidualEnergyCurves
    from ..workflows.sensitivity import Sensitivity

#: Contour levels of the data chart.
N_LEVELS: tuple[float, ...] = (3, 4, 5, 6, 8, 10, 12, 14, 17, 20)
SIGMA_LEVELS: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
T1_LEVELS: tuple[float, ...] = (1.0, 1.5, 2.0, 3.0)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, out: str | Path | None) -> Any:
    if out is not None:
        suffix = Path(out).suffix.lower()
        if suffix not in (".png", ".svg"):
            msg = f"`out` must be a .png or .svg file, got {str(out)!r}"
            raise ValueError(msg)
        fig.savefig(out, dpi=130)
    return fig


def _label_spots(cset: Any, frac: float, xlim: tuple, ylim: tuple, placed: list) -> list:
    """One label point per contour level, on log axes: on the level's longest segment,
    as near the log-height ``frac`` of the axes as the labels already ``placed`` (axes
    fractions, updated) allow without overlapping; a level with no free spot is skipped.
    """
    lx, ly = np.log(xlim[1] / xlim[0]), np.log(ylim[1] / ylim[0])
    spots = []
    for segs in cset.allsegs:
        segs = [sg for sg in segs if len(sg) > 4]
        if not segs:
            continue
        seg = max(segs, key=len)
        fx = np.log(seg[:, 0] / xlim[0]) / lx
        fy = np.log(seg[:, 1] / ylim[0]) / ly
        inside = (fx > 0.04) & (fx < 0.93) & (fy > 0.03) & (fy < 0.97)
        for i in np.flatnonzero(inside)[np.argsort(np.abs(fy[inside] - frac))]:
            if all(math.hypot(fx[i] - x, fy[i] - y) > 0.11 for x, y in placed):
                placed.append((fx[i], fy[i]))
                spots.append((float(seg[i, 0]), float(seg[i, 1])))
                break
    return spots


def data_chart_values(
    tables: Tables, S: float, k: float = 0.0, burst_psi: float = 0.0, *, resolution: int = 160
) -> tuple[np.ndarray, np.ndarray, Any]:
    """The values a data chart draws: the default lookup over the table's (Q, R) plane.

    Parameters
    ----------
    tables : Tables
        An opened table.
    S : float
        Bag-loading parameter [-].
    k : float, optional
        Linear fabric stretch [-].
    burst_psi : float, optional
        Patch burst pressure, gauge [psi].
    resolution : int, optional
        Points along each axis, log-spaced over the table's Q and R ranges.

    Returns
    -------
    QQ, RR : ndarray, shape (resolution, resolution)
        Orifice and bag-height parameters [-] (R along the first axis).
    Lookup
        The lookup at those points.
    """
    q_lo, q_hi = tables.range("Q")
    r_lo, r_hi = tables.range("R")
    QQ, RR = np.meshgrid(np.geomspace(q_lo, q_hi, resolution), np.geomspace(r_lo, r_hi, resolution))
    return QQ, RR, tables.lookup(QQ, RR, S, k, burst_psi)


def data_chart(
    tables: Tables,
    S: float,
    k: float = 0.0,
    burst_psi: float = 0.0,
    *,
    resolution: int = 160,
    out: str | Path | None = None,
) -> Any:
    """The study's data chart for one loading.

    Parameters
    ----------
    tables : Tables
        An opened table.
    S : float
        Bag-loading parameter [-].
    k : float, optional
        Linear fabric stretch [-].
    burst_psi : float, optional
        Patch burst pressure, gauge [psi].
    resolution : int, optional
        Lookup points along each axis of the (Q, R) plane.
    out : path, optional
        Write the figure there (PNG or SVG by the suffix).

    Returns
    -------
    matplotlib.figure.Figure
        With one axes; contour sets for N, sigma and T1 at :data:`N_LEVELS`,
        :data:`SIGMA_LEVELS` and :data:`T1_LEVELS`.
    """
    plt = _pyplot()
    q_lo, q_hi = tables.range("Q")
    r_lo, r_hi = tables.range("R")
    QQ, RR, res = data_chart_values(tables, S, k, burst_psi, resolution=resolution)
    fig, ax = plt.subplots(figsize=(10.5, 6.4), constrained_layout=True)
    useful = res.useful.astype(float)
    ax.contourf(QQ, RR, useful, levels=[0.5, 1.5], colors=["#d8ecd0"])
    bounced = (~res.valid).astype(float)
    ax.contourf(QQ, RR, bounced, levels=[0.5, 1.5], colors=["#eeeeee"])
    R_line = np.geomspace(r_lo, r_hi, 4 * resolution)
    Q_line = tables.bounce_line(R_line, S, k, burst_psi)
    Q_line[Q_line <= q_lo * (1 + 1e-9)] = np.nan  # every tabulated orifice lands there
    ax.plot(Q_line, R_line, color="k", lw=2.0)
    cN = ax.contour(QQ, RR, res.N, levels=N_LEVELS, colors="tab:red", linewidths=1.0)
    cs = ax.contour(
        QQ, RR, res.sigma, levels=SIGMA_LEVELS, colors="tab:blue", linewidths=1.0, linestyles="--"
    )
    cT = ax.contour(
        QQ, RR, res.T1, levels=T1_LEVELS, colors="tab:green", linewidths=1.0, linestyles=":"
    )
    # labels along a separate guide per set (automatic placement piles them up where
    # the contours crowd at the chart's edges)
    placed: list = []
    for cset, fmt, frac in ((cN, "N=%g", 0.35), (cT, "T1=%g", 0.55), (cs, "sigma=%g", 0.75)):
        spots = _label_spots(cset, frac, (q_lo, q_hi), (r_lo, r_hi), placed)
        if spots:
            # not inline: cutting gaps on log axes removes long stretches of line
            for text in ax.clabel(cset, fmt=fmt, fontsize=7, manual=spots, inline=False):
                text.set_bbox({"facecolor": "white", "edgecolor": "none", "alpha": 0.75,
                               "pad": 0.6})  # fmt: skip
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("orifice parameter Q = a c / (B u0 sqrt(gamma)) [-]")
    ax.set_ylabel("bag-height parameter R = h0 g / u0² [-]")
    ax.set_title(f"Data chart, S = {S:g}, k = {k:g}, patch burst {burst_psi:g} psi")
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax.legend(
        handles=[
            Line2D([], [], color="tab:red", label="peak retardation N [g]"),
            Line2D([], [], color="tab:blue", ls="--", label="impact speed ratio sigma [-]"),
            Line2D([], [], color="tab:green", ls=":", label="compression time T1 [-]"),
            Line2D([], [], color="k", lw=2, label="bounce line"),
            Patch(
                color="#d8ecd0",
                label=(
                    f"useful bags: {USEFUL.N_min:g} ≤ N ≤ {USEFUL.N_max:g}, "
                    f"sigma ≤ {USEFUL.sigma_max:g}, T1 ≤ {USEFUL.T1_max:g}"
                ),
            ),
            Patch(color="#eeeeee", label="rebounds before landing (not tabulated)"),
        ],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize=8,
        framealpha=0.9,
    )
    ax.set_xlim(q_lo, q_hi)
    ax.set_ylim(r_lo, r_hi)
    return _save(fig, out)


def useful_regions_chart(
    tables: Tables,
    S: Sequence[float] = DEFAULT_LOADINGS,
    k: float = 0.0,
    burst_psi: float = 0.0,
    *,
    resolution: int = 160,
    out: str | Path | None = None,
) -> Any:
    """The useful-bag regions of several loadings overlaid on the (Q, R) plane.

    Parameters
    ----------
    tables : Tables
        An opened table.
    S : sequence of float, optional
        Loading parameters [-]; :data:`.limits.DEFAULT_LOADINGS` by default.
    k, burst_psi : float, optional
        Fabric stretch [-] and patch burst pressure [psi].
    resolution : int, optional
        Lookup points along each axis.
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        One filled region and outline per S.
    """
    plt = _pyplot()
    from matplotlib.patches import Patch

    Q = np.geomspace(*tables.range("Q"), resolution)
    R = np.geomspace(*tables.range("R"), resolution)
    QQ, RR = np.meshgrid(Q, R)
    fig, ax = plt.subplots(figsize=(9.5, 6.4), constrained_layout=True)
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, len(S)))
    handles = []
    for s, c in zip(S, colors, strict=True):
        useful = tables.lookup(QQ, RR, s, k, burst_psi).useful.astype(float)
        if useful.any():
            ax.contourf(QQ, RR, useful, levels=[0.5, 1.5], colors=[c], alpha=0.25)
            ax.contour(QQ, RR, useful, levels=[0.5], colors=[c], linewidths=1.6)
        handles.append(Patch(facecolor=c, alpha=0.5, edgecolor=c, label=f"S = {s:g}"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("orifice parameter Q [-]")
    ax.set_ylabel("bag-height parameter R [-]")
    ax.set_title(
        f"Useful bags ({USEFUL.N_min:g} ≤ N ≤ {USEFUL.N_max:g}, sigma ≤ {USEFUL.sigma_max:g}, "
        f"T1 ≤ {USEFUL.T1_max:g}), k = {k:g}, burst {burst_psi:g} psi"
    )
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    ax.set_xlim(Q[0], Q[-1])
    ax.set_ylim(R[0], R[-1])
    return _save(fig, out)


def orifice_chart(study: OrificeStudy, *, out: str | Path | None = None) -> Any:
    """N, sigma and T1 against Q at fixed R and S (:func:`airbag_tables.orifice_study`).

    Parameters
    ----------
    study : OrificeStudy
        The solved variation.
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes sharing the Q axis; the bouncing region and the useful range shaded.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 8.0), sharex=True, constrained_layout=True)
    limits = {
        "N": (USEFUL.N_min, USEFUL.N_max),
        "sigma": (None, USEFUL.sigma_max),
        "T1": (None, USEFUL.T1_max),
    }
    labels = {
        "N": "peak retardation N [g]",
        "sigma": "impact speed ratio sigma [-]",
        "T1": "compression time T1 [-]",
    }
    for ax, name in zip(axes, ("N", "sigma", "T1"), strict=True):
        y = getattr(study, name)
        ax.plot(study.Q, y, color="k", lw=1.5)
        if np.isfinite(study.Q_bounce):
            ax.axvspan(study.Q[0], study.Q_bounce, color="#eeeeee", label="rebounds before landing")
            ax.axvline(study.Q_bounce, color="k", lw=1.0, ls="--", label="bounce line")
        for j, span in enumerate(study.useful_ranges):
            ax.axvspan(*span, color="#d8ecd0", label="useful bags" if j == 0 else None)
        for v in limits[name]:
            if v is not None:
                ax.axhline(v, color="tab:red", lw=0.8, ls=":")
        ax.set_ylabel(labels[name])
        ax.grid(True, which="both", alpha=0.3)
    axes[2].set_yscale("log")
    axes[2].set_xscale("log")
    axes[2].set_xlabel("orifice parameter Q [-]")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(
        f"Variation of Q at R = {study.R:g}, S = {study.S:g}, k = {study.k:g}, "
        f"burst {study.burst_psi:g} psi (dotted: useful-bag limits)"
    )
    return _save(fig, out)


def sensitivity_chart(sens: Sensitivity, *, out: str | Path | None = None) -> Any:
    """Contours of N and sigma over load x descent speed for one bag.

    Parameters
    ----------
    sens : Sensitivity
        The result of :func:`airbag_tables.sensitivity`.
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: N [g] and sigma [-] against speed factor (x) and load factor (y).
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 5.0), constrained_layout=True)
    U, M = np.meshgrid(sens.speed_factor, sens.load_factor)
    b = sens.bag
    for ax, values, title, fmt in (
        (axes[0], sens.N, "peak retardation N [g]", "%.1f"),
        (axes[1], sens.sigma, "impact speed ratio sigma [-]", "%.2f"),
    ):
        cf = ax.contourf(U, M, values, levels=12, cmap="viridis")
        cs = ax.contour(U, M, values, levels=cf.levels, colors="k", linewidths=0.6)
        ax.clabel(cs, fmt=fmt, fontsize=7)
        ax.plot([1.0], [1.0], marker="+", color="w", ms=12, mew=2)
        ax.set_xlabel(f"descent speed / {b.descent_speed_ft_s:.3g} ft/s [-]")
        ax.set_ylabel(f"load / {b.mass_lb:.4g} lb [-]")
        ax.set_title(title)
    fig.suptitle(
        f"Sensitivity of one bag: D = {b.diameter_ft:.3g} ft, h0 = {b.height_ft:.3g} ft, "
        f"orifice {b.orifice_area_ft2 * IN2_PER_FT2:.3g} in^2 (+: nominal)"
    )
    return _save(fig, out)


def residual_energy_chart(curves: ResidualEnergyCurves, *, out: str | Path | None = None) -> Any:
    """The residual-energy curves: largest R against S, one line per N.

    Parameters
    ----------
    curves : ResidualEnergyCurves
        The result of :func:`airbag_tables.residual_energy_curves`.
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Solid lines: computed impact pressure; dashed: the study's estimate.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 6.0), constrained_layout=True)
    colors = plt.cm.plasma(np.linspace(0.0, 0.85, curves.N.size))
    for j, (n, c) in enumerate(zip(curves.N, colors, strict=True)):
        ax.plot(curves.S, curves.R_max_study[:, j], color=c, ls="--", lw=1.0)
        r = np.where(np.isinf(curves.R_max[:, j]), np.nan, curves.R_max[:, j])
        ax.plot(curves.S, r, color=c, lw=2.0, marker="o", ms=3, label=f"N = {n:g} g")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bag-loading parameter S [-]")
    ax.set_ylabel(f"largest R with residual energy ≤ {curves.limit:g} [-]")
    ax.set_title(
        f"Residual-energy {curves.limit:.0%} curves, k = {curves.k:g}, burst "
        f"{curves.burst_psi:g} psi\nsolid: computed impact pressure (absent where the limit "
        "does not bind); dashed: the study's estimate P1 = peak pressure",
        fontsize=10,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return _save(fig, out)


def height_speed_chart(
    R: Sequence[float] = (0.05, 0.1, 0.15, 0.2, 0.3, 0.4),
    speed_range_ft_s: tuple[float, float] = (10.0, 40.0),
    *,
    out: str | Path | None = None,
) -> Any:
    """Bag height against descent speed for lines of constant R (``h0 = R u0^2 / g``).

    Parameters
    ----------
    R : sequence of float, optional
        Height parameters [-].
    speed_range_ft_s : (float, float), optional
        Descent speeds plotted [ft/s].
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Height in ft (m on the right axis) against speed in ft/s (m/s on top).
    """
    from ..core.limits import DESCENT_SPEED_RANGE_FT_S
    from ..core.units import M_PER_FT, height_ft

    plt = _pyplot()
    u = np.linspace(*speed_range_ft_s, 200)
    fig, ax = plt.subplots(figsize=(8.5, 5.8), constrained_layout=True)
    ax.axvspan(*DESCENT_SPEED_RANGE_FT_S, color="#d8ecd0", label="practical descent speeds")
    for r in R:
        h = np.array([height_ft(r, x) for x in u])
        ax.plot(u, h, lw=1.6, label=f"R = {r:g}")
    ax.set_xlabel("descent speed u0 [ft/s]")
    ax.set_ylabel("bag height h0 [ft]")
    ax.set_title("Bag height for constant R: h0 = R u0² / g (height goes as u0²)")
    ax.secondary_xaxis(
        "top", functions=(lambda x: x * M_PER_FT, lambda x: x / M_PER_FT)
    ).set_xlabel("descent speed [m/s]")
    ax.secondary_yaxis(
        "right", functions=(lambda y: y * M_PER_FT, lambda y: y / M_PER_FT)
    ).set_ylabel("bag height [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_xlim(*speed_range_ft_s)
    ax.set_ylim(0, None)
    return _save(fig, out)


def max_load_chart(
    diameter_range_ft: tuple[float, float] = (1.0, 8.0),
    *,
    out: str | Path | None = None,
) -> Any:
    """Largest load per bag against bag diameter at the 350 lb/ft^2 loading limit.

    Parameters
    ----------
    diameter_range_ft : (float, float), optional
        Bag diameters plotted [ft].
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Load in lb (kg on the right axis) against diameter in ft (m on top); the
        100 lb/ft^2 and 150-200 lb/ft^2 lines for reference.
    """
    from ..core.limits import (
        MAX_LOADING_LB_FT2,
        MIN_EFFICIENT_LOADING_LB_FT2,
        SWEET_SPOT_LOADING_LB_FT2,
    )
    from ..core.units import KG_PER_LB, M_PER_FT, circle_area

    plt = _pyplot()
    D = np.linspace(*diameter_range_ft, 200)
    B = circle_area(D)
    fig, ax = plt.subplots(figsize=(8.5, 5.8), constrained_layout=True)
    lo, hi = SWEET_SPOT_LOADING_LB_FT2
    ax.fill_between(D, lo * B, hi * B, color="#d8ecd0", label=f"{lo:g}-{hi:g} lb/ft² (best)")
    ax.plot(
        D,
        MAX_LOADING_LB_FT2 * B,
        color="k",
        lw=2.0,
        label=f"{MAX_LOADING_LB_FT2:g} lb/ft² (largest practical)",
    )
    ax.plot(
        D,
        MIN_EFFICIENT_LOADING_LB_FT2 * B,
        color="k",
        lw=1.0,
        ls="--",
        label=f"{MIN_EFFICIENT_LOADING_LB_FT2:g} lb/ft² (below: inefficient)",
    )
    ax.set_xlabel("bag diameter D [ft]")
    ax.set_ylabel("load per bag [lb]")
    ax.set_title(f"Largest load per bag at {MAX_LOADING_LB_FT2:g} lb/ft² of base area")
    ax.secondary_xaxis(
        "top", functions=(lambda x: x * M_PER_FT, lambda x: x / M_PER_FT)
    ).set_xlabel("bag diameter [m]")
    ax.secondary_yaxis(
        "right", functions=(lambda y: y * KG_PER_LB, lambda y: y / KG_PER_LB)
    ).set_ylabel("load per bag [kg]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    ax.set_xlim(*diameter_range_ft)
    ax.set_ylim(0, None)
    return _save(fig, out)


def history_chart(solution: Solution, *, out: str | Path | None = None) -> Any:
    """The time history of one landing: pressure, height, speed and retardation.

    Parameters
    ----------
    solution : Solution
        A result of :func:`airbag_tables.solve` with ``history=True``.
    out : path, optional
        Write the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Four axes against non-dimensional time T, with the peak and the impact marked.
    """
    if solution.history is None:
        msg = "`solution` has no time history; solve with history=True"
        raise ValueError(msg)
    plt = _pyplot()
    h = solution.history
    T = h["T"].values
    fig, axes = plt.subplots(4, 1, figsize=(8.5, 9.0), sharex=True, constrained_layout=True)
    rows = (
        ("P", "bag pressure P = p/p_a [-]"),
        ("y", "bag height y = h/h0 [-]"),
        ("dydT", "load speed dy/dT [-]"),
        ("retardation", "retardation [g]"),
    )
    for ax, (name, label) in zip(axes, rows, strict=True):
        ax.plot(T, h[name].values, color="k", lw=1.4, marker=".", ms=3)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
        if np.isfinite(solution.T_peak):
            ax.axvline(solution.T_peak, color="tab:red", lw=0.8, ls="--")
        if solution.success:
            ax.axvline(solution.T1, color="tab:blue", lw=0.8, ls=":")
    from ..core.constants import GROUND_HEIGHT_RATIO

    axes[1].axhline(GROUND_HEIGHT_RATIO, color="tab:blue", lw=0.8)
    axes[3].set_xlabel("time T = u0 t / h0 [-]  (dashed: peak retardation; dotted: impact)")
    axes[0].set_title(
        f"Landing of Q = {solution.Q:g}, R = {solution.R:g}, S = {solution.S:g}, "
        f"k = {solution.k:g}, burst {solution.burst_psi:g} psi: {solution.status.name}, "
        f"N = {solution.N:.2f} g, sigma = {solution.sigma:.3f}",
        fontsize=9,
    )
    return _save(fig, out)
