"""The data chart's values against direct solves, on the landed side, at loadings
between the table's nodes: the contours a designer reads.

The chart draws the default lookup over the table's (Q, R) plane
(:func:`airbag_tables.output.charts.data_chart_values`); every one-stroke landing with
N in the chart range (3-25 g) is compared with ``solve_many`` at the same point.

* The target (issue "The chart database accurate on its own"): the lookup tolerance on
  the 99th percentile and twice it on the largest error (90 x 90 points per plane). Met
  on every plane since the lookup reads stencils that mix kinds of line line by line
  (:func:`airbag_tables.table.per_line._per_line`); before, it was missed at
  S = 7.26 (N p99 0.92 %), 2.2 (0.60 %), 7.26 with k = 0.25 (0.77 %) and 4.1 with a
  5 psi patch (0.52 %).
* A guard with a wider margin: the 99th percentile within twice the tolerance.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from airbag_tables import Status, open_tables, solve_many
from airbag_tables.core.limits import CHART_N_RANGE, LOOKUP_TOLERANCE
from airbag_tables.output.charts import data_chart_values

#: (S, k, burst_psi): the issue's off-node loadings on the basic chart, and the study's
#: extensible-fabric and 5 psi patch charts at an off-node loading.
PLANES = [(7.26, 0.0, 0.0), (2.2, 0.0, 0.0), (10.0, 0.0, 0.0), (25.0, 0.0, 0.0),
          (7.26, 0.25, 0.0), (4.1, 0.0, 5.0)]  # fmt: skip
#: A strong patch on extensible fabric: known to miss the tolerance in N at its maximum
#: (measured: p99 0.45 %, max 2.43 %, 22 of 2,834 points over 0.5 %; p99 0.74 % and max
#: 2.20 % on schema 6's table, on 5 k nodes). Strict: it fails the suite when it starts
#: to pass, so that the mark comes off.
STRONG_PATCH = (6.3, 0.25, 9.0)


@pytest.fixture(scope="module")
def tables():
    return open_tables()


@functools.cache  # both tests read the same planes
def _chart_errors(tables, S: float, k: float, burst_psi: float) -> dict[str, np.ndarray]:
    QQ, RR, res = data_chart_values(tables, S, k, burst_psi, resolution=90)
    nodes = tables.grid.line_s  # the lookup side's loading nodes
    assert np.min(np.abs(np.log(nodes / S))) > 0.01  # between nodes
    sol = solve_many(QQ, RR, S, k, burst_psi)
    lo, hi = CHART_N_RANGE
    with np.errstate(invalid="ignore"):
        drawn = (sol.status == Status.LANDED) & (sol.bounces == 0)
        drawn &= (sol.N >= lo) & (sol.N <= hi)
    assert drawn.sum() > 1000
    # the chart has a value wherever it should draw one, apart from points next to the
    # bounce line, where the table's line and the direct one differ by a hair
    assert np.mean(res.valid[drawn]) > 0.995
    both = drawn & res.valid
    return {
        "N": np.abs(res.N[both] / sol.N[both] - 1),
        "sigma": np.abs(res.sigma[both] - sol.sigma[both]),
        "T1": np.abs(res.T1[both] - sol.T1[both]),
    }


@pytest.mark.parametrize(
    ("S", "k", "burst_psi"),
    [
        *PLANES,
        pytest.param(
            *STRONG_PATCH,
            marks=pytest.mark.xfail(strict=True, reason="N max 2.43 % (README)"),
        ),
    ],
)
def test_data_chart_values_meet_the_tolerance(tables, S, k, burst_psi) -> None:
    for name, e in _chart_errors(tables, S, k, burst_psi).items():
        tol = LOOKUP_TOLERANCE[name]
        assert np.percentile(e, 99) <= tol, (name, np.percentile(e, 99))
        assert e.max() <= 2 * tol, (name, e.max())


@pytest.mark.parametrize(("S", "k", "burst_psi"), [*PLANES, STRONG_PATCH])
def test_data_chart_values_within_twice_the_tolerance(tables, S, k, burst_psi) -> None:
    for name, e in _chart_errors(tables, S, k, burst_psi).items():
        tol = LOOKUP_TOLERANCE[name]
        assert np.percentile(e, 99) <= 2 * tol, (name, np.percentile(e, 99))


#: (S, k, burst_psi): charts on an interior node of the lookup side's k nodes (0.1, 0.2,
#: 0.3, 0.4 of the default grid), where a lookup reads the face between two k cells:
#: the check grades the re-checked cells at their k faces too
#: (:func:`airbag_tables.table.check._k_face_points`). Without that, measured on the
#: same planes: N p99 0.98 % at (4.1, 0.3, 7) and 0.52 % at (4.1, 0.2, 7).
ON_K_NODES = [(4.1, 0.3, 7.0), (4.1, 0.2, 7.0), (7.26, 0.1, 5.0)]


@pytest.mark.parametrize(("S", "k", "burst_psi"), ON_K_NODES)
def test_data_chart_values_on_a_k_node_meet_the_tolerance_at_p99(tables, S, k, burst_psi) -> None:
    assert np.min(np.abs(tables.grid.line_k - k)) < 1e-12  # on a node
    for name, e in _chart_errors(tables, S, k, burst_psi).items():
        tol = LOOKUP_TOLERANCE[name]
        assert np.percentile(e, 99) <= tol, (name, np.percentile(e, 99))
        assert e.max() <= 4 * tol, (name, e.max())
