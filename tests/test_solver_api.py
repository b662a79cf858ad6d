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


@pytest.mark.slow  # a custom law compiled afresh, batch and point kernels: 13-16 s
def test_custom_linear_law_equals_builtin_k() -> None:
    # The same law written by a user is integrated by a private compiled copy of the
    # solver (every function that reaches the fabric law rebound to it): the numbers are
    # the built-in law's to the last bit, in every regime (one stroke, rebounds, a patch
    # that bursts, one that never does), one landing at a time and in a batch.
    law = custom_fabric(lambda P: 1 + 0.25 * (P - 1), lambda P: 0.25)
    Q = np.array([1.3, 0.2, 1.4, 1.5, 0.05])
    R = np.array([0.2, 0.3, 0.2, 0.3, 0.179])
    S = np.array([8.0, 20.0, 12.0, 40.0, 22.2])
    burst = np.array([0.0, 0.0, 5.0, 10.0, 0.0])
    custom = solve_many(Q, R, S, burst_psi=burst, fabric=law)
    builtin = solve_many(Q, R, S, 0.25, burst)
    assert set(builtin.status.tolist()) == {0, 1, 2, 5}
    for name in ("N", "sigma", "T1", "P1", "residual_energy", "P_peak", "N_flow", "status"):
        np.testing.assert_array_equal(getattr(custom, name), getattr(builtin, name))
    np.testing.assert_array_equal(custom.n_steps, builtin.n_steps)
    a = solve(1.3, 0.2, 8.0, fabric=law, history=True)
    b = solve(1.3, 0.2, 8.0, k=0.25, history=True)
    assert (a.N, a.T1, a.T_peak, a.n_fev) == (b.N, b.T1, b.T_peak, b.n_fev)
    np.testing.assert_array_equal(a.history.retardation, b.history.retardation)


@pytest.mark.slow  # a custom law compiled afresh: about 9 s
def test_custom_law_whose_capacity_vanishes_is_a_status() -> None:
    # A (non-physical) fabric that shrinks under pressure, g = 1 - (P - 1)/2: the bag's
    # capacity g eps + beta g' vanishes at P = 1.25, where dP/dT is infinite. The
    # integration fails with a status; no ZeroDivisionError escapes the compiled code.
    law = custom_fabric(lambda P: 1.0 - 0.5 * (P - 1.0), lambda P: -0.5, name="shrinking")
    sol = solve(1.38, 0.179, 22.2, fabric=law, max_steps=20_000)
    assert sol.status in (Status.STEP_LIMIT, Status.STEP_FAILURE)
    assert math.isnan(sol.N)


_UNDEFINED_WHEN_NOT_LANDED = ("N", "sigma", "T1", "P1", "residual_energy", "T_peak", "P_peak")


def test_step_limit_is_a_status_with_nan_results() -> None:
    # RAE drop 1 takes 54 steps; allowed 10 it stops at the limit, after exactly 10
    sol = solve(1.38, 0.179, 22.2, max_steps=10)
    assert sol.status is Status.STEP_LIMIT
    assert not sol.success
    assert sol.message == Status.STEP_LIMIT.message
    assert "step limit" in sol.message
    assert sol.n_steps == 10
    for name in (*_UNDEFINED_WHEN_NOT_LANDED, "N_flow"):
        assert math.isnan(getattr(sol, name)), name
    assert sol.to_dict()["status"] == "STEP_LIMIT"


def test_step_failure_is_a_status_with_nan_results() -> None:
    # An orifice 1e12 times a useful one: the pressure relaxes to ambient on a time
    # scale far below the step-size floor. Every step leaves P <= 0 and is cut by 5,
    # from the first step 1e-4 to below the floor 1e-13: 13 rejected steps, then the
    # failure.
    sol = solve(1e12, 0.2, 10.0)
    assert sol.status is Status.STEP_FAILURE
    assert not sol.success
    assert "step size fell below its floor" in sol.message
    assert sol.n_steps == 13
    for name in (*_UNDEFINED_WHEN_NOT_LANDED, "N_flow"):
        assert math.isnan(getattr(sol, name)), name


@pytest.mark.parametrize("parallel", [False, True])
def test_failures_are_reported_per_point_by_solve_many(parallel) -> None:
    # a landing, a step failure and a step limit (651 steps needed, 300 allowed) in one
    # batch: each point carries its own status and the batch never raises
    Q, R, S = [1.38, 1e12, 0.2], [0.179, 0.2, 0.3], [22.2, 10.0, 20.0]
    out = solve_many(Q, R, S, max_steps=300, parallel=parallel)
    assert out.status.tolist() == [Status.LANDED, Status.STEP_FAILURE, Status.STEP_LIMIT]
    assert out.success.tolist() == [True, False, False]
    assert out.n_steps.tolist() == [54, 13, 300]
    for name in ("N", "sigma", "T1", "P1", "residual_energy", "P_peak", "N_flow"):
        assert np.isnan(getattr(out, name)[1:]).all(), name
    one = solve(1.38, 0.179, 22.2, max_steps=300)
    assert (out.N[0], out.sigma[0], out.T1[0]) == (one.N, one.sigma, one.T1)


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


def test_trusted_paths_give_solve_s_numbers_exactly() -> None:
    """The inner loops' unchecked solves (one point, a batch) against solve/solve_many,
    to the last bit, over landings, rebounds and patches."""
    from airbag_tables.solver.trusted import bag_solver, solve_many_trusted

    rng = np.random.default_rng(3)
    Q = np.exp(rng.uniform(math.log(0.05), math.log(4.0), 40))
    R = np.exp(rng.uniform(math.log(0.03), math.log(0.6), 40))
    for S, k, b in ((5.0, 0.0, 0.0), (13.3, 0.2, 4.0), (2.0, 0.45, 9.0)):
        batch, ref = solve_many_trusted(Q, R, S, k, b), solve_many(Q, R, S, k, b)
        assert set(Status(int(c)) for c in ref.status) != {Status.LANDED}  # mixed fates
        for name in ("N", "sigma", "T1", "P1", "residual_energy", "P_peak", "N_flow"):
            np.testing.assert_array_equal(getattr(batch, name), getattr(ref, name))
        for name in ("status", "bounces", "lifted", "n_steps"):
            np.testing.assert_array_equal(getattr(batch, name), getattr(ref, name))
        for i in range(0, 40, 7):
            one, s = bag_solver(S, k, b)(Q[i], R[i]), solve(Q[i], R[i], S, k=k, burst_psi=b)
            assert (one.status, one.n_steps) == (s.status, s.n_steps)
            np.testing.assert_array_equal([one.N, one.sigma, one.T1], [s.N, s.sigma, s.T1])
        fast = bag_solver(S, k, b)
        for i in range(1, 40, 5):
            one, s = fast(Q[i], R[i]), solve(Q[i], R[i], S, k=k, burst_psi=b)
            assert one.status is s.status
            for name, value in vars(s).items():  # every field, NaN where it is NaN
                np.testing.assert_array_equal(getattr(one, name), value, err_msg=name)


def test_statuses_by_code_are_the_members() -> None:
    from airbag_tables.solver.status import STATUSES

    assert len(STATUSES) == len(Status)
    assert all(STATUSES[int(s)] is s for s in Status)
