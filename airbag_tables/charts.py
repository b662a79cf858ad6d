"""Charts of the database (matplotlib, imported only here).

:func:`data_chart` draws the study's data chart for one loading S (and fabric stretch k
and patch burst pressure): contours of N, sigma and T1 over the (Q, R) plane, the
useful-bag region shaded and the bounce line marked.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .limits import USEFUL

if TYPE_CHECKING:
    from .tables import Tables

#: Contour levels of the data chart.
N_LEVELS: tuple[float, ...] = (3, 4, 5, 6, 8, 10, 12, 14, 17, 20)
SIGMA_LEVELS: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
T1_LEVELS: tuple[float, ...] = (1.0, 1.5, 2.0, 3.0)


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
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    q_lo, q_hi = tables.range("Q")
    r_lo, r_hi = tables.range("R")
    Q = np.geomspace(q_lo, q_hi, resolution)
    R = np.geomspace(r_lo, r_hi, resolution)
    QQ, RR = np.meshgrid(Q, R)
    res = tables.lookup(QQ, RR, S, k, burst_psi)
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
    ax.clabel(cN, fmt="N=%g", fontsize=7)
    ax.clabel(cs, fmt="sigma=%g", fontsize=7)
    ax.clabel(cT, fmt="T1=%g", fontsize=7)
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
    if out is not None:
        fig.savefig(out, dpi=130)
    return fig
