"""Public API of the solver: input checks, broadcasting, results and history."""

from __future__ import annotations

import math

import numpy as np
import pytest

from airbag_tables import Status, custom_fabric, solve, solve_many


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"Q": -0.1}, "`Q` must be finite and >= 0, got -0.1"),
        ({"Q": math.nan}, "`Q` must be finite"),
        ({"R": 0.0}, "`R` must be finite and > 0, got 0.0"),
        ({"S": -2.0}, "`S` must be finite and > 0"),
        ({"S": math.inf}, "`S` must be finite"),
        ({"k": -0.25}, "`k` must be finite and >= 0"),
        ({"burst_psi": -1.0}, "`burst_psi` must be finite and >= 0"),
        ({"Q": "big"}, "`Q` must be a real number, got 'big'"),
    ],
)
def test_bad_scalar_input_names_argument_value_and_range(kwargs, fragment) -> None:
    args = {"Q": 1.0, "R": 0.2, "S": 10.0}
    extra = {k: kwargs.pop(k) for k in ("k", "burst_psi") if k in kwargs}
    args.update(kwargs)
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(").replace("`", "`")):
        solve(args["Q"], args["R"], args["S"], **extra)


def test_bad_array_input_and_shapes() -> None:
    with pytest.raises(ValueError, match=r"`R` must be finite and > 0, got -1.0 \(1 bad"):
        solve_many([1.0, 1.2], [0.2, -1.0], 10.0)
    with pytest.raises(ValueError, match="shapes do not broadcast"):
        solve_many(np.ones(3), np.full(2, 0.2), 10.0)
    with pytest.raises(ValueError, match="`burst_psi` must be finite"):
        solve_many(1.0, 0.2, 10.0, burst_psi=[0.0, np.nan])


def test_bad_options() -> None:
    with pytest.raises(ValueError, match="`rtol`"):
        solve(1.0, 0.2, 10.0, rtol=0.5)
    with pytest.raises(ValueError, match="`max_steps` must be an integer >= 1"):
        solve(1.0, 0.2, 10.0, max_steps=0)
    with pytest.raises(ValueError, match="invalid `fabric`"):
        solve(1.0, 0.2, 10.0, fabric="rubber")


def test_custom_fabric_rejects_bad_laws() -> None:
    with pytest.raises(ValueError, match=r"g\(1\) = 1"):
        custom_fabric(lambda P: 1.1 * P, lambda P: 1.1)
    with pytest.raises(ValueError, match="could not be compiled"):
        custom_fabric(lambda P: {"a": P}, lambda P: 0.0)
    law = custom_fabric(lambda P: 1 + 0.25 * (P - 1), lambda P: 0.25)
    with pytest.raises(ValueError, match="leave it at 0"):
        solve(1.0, 0.2, 10.0, k=0.25, fabric=law)


def test_custom_linear_law_equals_builtin_k() -> None:
    law = custom_fabric(lambda P: 1 + 0.25 * (P - 1), lambda P: 0.25)
    a = solve(1.3, 0.2, 8.0, fabric=law)
    b = solve(1.3, 0.2, 8.0, k=0.25)
    assert a.N == pytest.approx(b.N, rel=1e-12)
    assert a.T1 == pytest.approx(b.T1, rel=1e-12)


def test_q_zero_is_legal() -> None:
    assert solve(0.0, 0.2, 10.0).status is Status.SEALED_REBOUND


def test_solve_many_broadcasts_and_matches_solve() -> None:
    Q = np.array([[0.8], [1.4], [2.5]])
    R = np.array([0.1, 0.25])
    out = solve_many(Q, R, 12.0, k=0.25, burst_psi=3.0)
    assert out.N.shape == (3, 2)
    for i in range(3):
        for j in range(2):
            s = solve(Q[i, 0], R[j], 12.0, k=0.25, burst_psi=3.0)
            assert out.N[i, j] == s.N
            assert out.sigma[i, j] == s.sigma
            assert out.T1[i, j] == s.T1
            assert out.residual_energy[i, j] == s.residual_energy
            assert out.status[i, j] == s.status
            assert out.bounces[i, j] == s.bounces
            assert out.lifted[i, j] == s.lifted


def test_solve_many_dataset_has_units() -> None:
    ds = solve_many([1.0, 1.5], 0.2, 10.0).to_dataset()
    for name in ("N", "sigma", "T1", "residual_energy", "status"):
        assert "units" in ds[name].attrs
        assert "long_name" in ds[name].attrs
    assert ds.N.attrs["units"] == "g"


def test_history_dataset() -> None:
    sol = solve(1.38, 0.179, 22.2, history=True)
    h = sol.history
    assert set(h.data_vars) == {"P", "y", "dydT", "retardation"}
    assert h.T.values[0] == 0.0
    assert h.T.values[-1] == pytest.approx(sol.T1, abs=1e-12)
    assert h.y.values[-1] == pytest.approx(0.15, abs=1e-12)
    assert np.all(np.diff(h.T.values) >= 0)
    assert h.retardation.attrs["units"] == "g"
    assert h.retardation.max() == pytest.approx(sol.N, rel=1e-12)


def test_solution_to_dict_is_plain() -> None:
    d = solve(1.38, 0.179, 22.2).to_dict()
    assert d["status"] == "LANDED"
    assert isinstance(d["bounces"], int)
    assert d["message"]


def test_parallel_batch_equals_serial() -> None:
    # the threaded batch integrates every point exactly as the serial one, rebounds and
    # failures included (300 points: several thread tasks)
    rng = np.random.default_rng(8)
    Q = np.exp(rng.uniform(np.log(0.05), np.log(4.0), 300))
    R = np.exp(rng.uniform(np.log(0.03), np.log(0.6), 300))
    S = np.exp(rng.uniform(np.log(1.5), np.log(40.0), 300))
    k = rng.uniform(0.0, 0.5, 300)
    b = rng.uniform(0.0, 10.0, 300)
    serial = solve_many(Q, R, S, k, b)
    threaded = solve_many(Q, R, S, k, b, parallel=True)
    assert len(set(serial.status.tolist())) > 1
    for name in ("N", "sigma", "T1", "P1", "residual_energy", "status", "bounces", "n_steps"):
        np.testing.assert_array_equal(getattr(threaded, name), getattr(serial, name))
