"""The study's design limits, in one place.

They are the limits of Browning (1963): the useful bags of its charts, the practical
loadings, the buckling and residual-energy rules of its design method, and its example
of a parachute failure. Every message, report and help text formats them from here.
This module imports no numpy at import (the command line's help texts use it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class UsefulRegion:
    """The useful-bag region of the study's charts (a rough diamond on each chart).

    Attributes
    ----------
    N_min, N_max : float
        Peak retardation limits [g].
    sigma_max : float
        Largest ground-impact speed ratio [-].
    T1_max : float
        Longest compression time ratio [-].
    """

    N_min: float = 5.0
    N_max: float = 14.0
    sigma_max: float = 0.5
    T1_max: float = 3.0

    def contains(self, N, sigma, T1) -> np.ndarray:
        """True where (N, sigma, T1) lie in the region (NaN is outside)."""
        import numpy as np

        N, sigma, T1 = np.asarray(N), np.asarray(sigma), np.asarray(T1)
        with np.errstate(invalid="ignore"):
            return (
                (self.N_min <= N)
                & (self.N_max >= N)
                & (sigma <= self.sigma_max)
                & (self.T1_max >= T1)
            )


#: The study's useful-bag limits: 5 <= N <= 14, sigma <= 0.5, T1 <= 3.
USEFUL = UsefulRegion()

#: Largest practical loading of a bag [lb/ft^2]: above it bags bounce violently and the
#: fabric is too stiff to pack.
MAX_LOADING_LB_FT2: float = 350.0
#: Below this loading [lb/ft^2] the air behaves as incompressible: inefficient bags.
MIN_EFFICIENT_LOADING_LB_FT2: float = 100.0
#: Largest residual gas energy fraction of a good design [-].
MAX_RESIDUAL_ENERGY: float = 0.3
#: Buckling: bag height at most this many diameters [-].
MAX_HEIGHT_OVER_DIAMETER: float = 1.5
#: Loadings the study found best [lb/ft^2].
SWEET_SPOT_LOADING_LB_FT2: tuple[float, float] = (150.0, 200.0)
#: Energy efficiency ``1 - sigma^2`` above which a target is unrealistic [-].
MAX_REALISTIC_EFFICIENCY: float = 0.9
#: Practical range of descent speeds [ft/s].
DESCENT_SPEED_RANGE_FT_S: tuple[float, float] = (15.0, 30.0)
#: Wind speed above which the vertical-landing theory is doubtful [ft/s].
MAX_WIND_FT_S: float = 6.0
#: Descent-speed rise when 3 of 8 parachutes fail (the study's example) [-].
PARACHUTE_FAILURE_SPEED_FACTOR: float = 1.2

#: Six loadings across the table's range, the default of the multi-loading charts and
#: studies (the study printed six data charts; their S values are not given) [-].
DEFAULT_LOADINGS: tuple[float, ...] = (3.0, 6.0, 10.0, 15.0, 20.0, 30.0)

#: Accuracy the table lookup keeps inside the useful region (99th percentile): the
#: relative error in N (as the build's cell check grades it, relative to
#: :data:`N_ERROR_FLOOR_G` below it) and the absolute errors in sigma and T1 [-].
LOOKUP_TOLERANCE: dict[str, float] = {"N": 0.005, "sigma": 0.005, "T1": 0.01}

#: Below this peak retardation [g] the error in N is taken relative to it instead of to
#: N: a retardation under 1 g has no meaningful relative error (a load that barely slows
#: down), as the solver's accuracy against its reference is measured too.
N_ERROR_FLOOR_G: float = 1.0

#: Peak retardations [g] of the landed side that a data chart draws: the domain of the
#: table-alone accuracy target (one-stroke landings with N in this range, at any S, k
#: and burst in the table; ``python -m benchmarks.lookup_accuracy --region landed``).
CHART_N_RANGE: tuple[float, float] = (3.0, 25.0)
