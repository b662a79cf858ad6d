"""The check points' correction (airbag_tables/table/surplus.py) on made-up surpluses."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from airbag_tables.table.surplus import correction, work_arrays


def _setup(k_nodes: int, rng: np.random.Generator):
    nodes = (
        np.array([0.0, 0.3, 1.0]),
        np.array([-3.0, -2.0, -1.5]),
        np.array([0.5, 1.0, 2.0, 3.0]),
        np.linspace(0.0, 0.5, k_nodes),
        np.array([0.0, 0.5, 1.0]),
    )
    cells = tuple(max(len(n) - 1, 1) for n in nodes)
    sur = rng.normal(size=(*cells[:3], cells[3] + 1, cells[4] + 1, 4)).astype(np.float32)
    if k_nodes == 1:
        sur[:, :, :, 0] = np.nan  # no k face on a one-node axis
    return nodes, cells, sur


def _at(sur, nodes, V):
    lo = np.array(
        [0 if len(nd) == 1 else min(np.searchsorted(nd, v, side="right") - 1, len(nd) - 2)
         for nd, v in zip(nodes, V, strict=True)]
    )  # fmt: skip
    corr = np.zeros(4)
    ok = correction(sur, nodes, lo.astype(np.int64), np.asarray(V, float), work_arrays(), corr)
    return corr if ok else np.zeros(4)


def _middle(nd, i):
    return nd[0] if len(nd) == 1 else 0.5 * (nd[i] + nd[i + 1])


@pytest.mark.parametrize("k_nodes", [1, 3])
def test_each_check_point_gets_its_own_surplus(k_nodes) -> None:
    # at a cell's midpoint, its k = 0 and no-patch faces' midpoints and their edge, the
    # correction is the surplus stored for that point (the forms of the module's doc)
    rng = np.random.default_rng(1)
    nodes, cells, sur = _setup(k_nodes, rng)
    for c in itertools.product(*(range(n) for n in cells)):
        V = [_middle(nd, i) for nd, i in zip(nodes, c, strict=True)]
        np.testing.assert_allclose(_at(sur, nodes, V), sur[(*c[:3], c[3] + 1, c[4] + 1)], rtol=1e-6)
        faces = [ax for ax in (3, 4) if c[ax] == 0 and len(nodes[ax]) > 1]
        for n_f in range(1, len(faces) + 1):
            for fs in itertools.combinations(faces, n_f):
                Vf = list(V)
                for ax in fs:
                    Vf[ax] = nodes[ax][0]
                key = (c[3] + 1 if 3 not in fs else 0, c[4] + 1 if 4 not in fs else 0)
                np.testing.assert_allclose(
                    _at(sur, nodes, Vf), sur[(*c[:3], *key)], rtol=1e-5, atol=1e-6
                )


def test_the_correction_is_continuous_and_zero_at_the_nodes() -> None:
    # across every cell face and every cell middle (where the interpolated cells change)
    # a step of 1e-9 moves the correction by no more than its slope allows; at the
    # table's nodes it is 0; a neighbourhood without a surplus gets none
    rng = np.random.default_rng(2)
    nodes, _, sur = _setup(3, rng)
    sur[1, 1, 2] = np.nan  # a cell without a check
    for _ in range(400):
        V = [rng.uniform(nd[0], nd[-1]) for nd in nodes]
        ax = int(rng.integers(0, 5))
        nd = nodes[ax]
        j = int(rng.integers(0, len(nd) - 1))
        for x in (nd[j], _middle(nd, j)):
            if not nd[0] < x < nd[-1]:
                continue
            h = 1e-9 * (nd[-1] - nd[0])
            lo, hi = list(V), list(V)
            lo[ax], hi[ax] = x - h, x + h
            assert np.max(np.abs(_at(sur, nodes, hi) - _at(sur, nodes, lo))) < 1e-6
    for node in itertools.product(*nodes):
        assert np.all(_at(sur, nodes, list(node)) == 0.0)
    nan = np.full_like(sur, np.nan)
    assert np.all(_at(nan, nodes, [0.1, -2.5, 1.5, 0.1, 0.3]) == 0.0)
