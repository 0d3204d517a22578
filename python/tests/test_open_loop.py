# SPDX-License-Identifier: BSD-3-Clause
"""kfb.open_loop: the reference values, the CLI's result, the PMP's own invariants."""
import threading

import numpy as np
import pytest
import scipy.sparse.linalg

import kernelfeedback as kfb


@pytest.fixture(scope="module")
def x02_solve(model):
    return kfb.open_loop(model, model.start_state(9, 0))


def test_costs_match_the_reference_values(model, x02_solve):
    # docs/benchmark.md: scipy's solve_bvp at tol 1e-5 (4735 mesh nodes); max C_i about 0.197.
    assert x02_solve.converged and x02_solve.status == "converged"
    assert x02_solve.cost == pytest.approx(1195.2147, rel=2e-6)
    assert x02_solve.max_penetration == pytest.approx(0.197, abs=2e-3)
    x01 = kfb.open_loop(model, model.start_state(8, 4))
    assert x01.cost == pytest.approx(1163.78496, rel=1e-6)


def test_result_equals_the_clis(model, x02_solve, cli, tmp_path):
    out = cli.json("open-loop", "--x0", "9,0,0,0", "--out", tmp_path / "x02.csv")
    assert x02_solve.cost == out["cost"]
    assert x02_solve.mesh_nodes == out["mesh_nodes"]
    assert x02_solve.factorizations == out["factorizations"]
    csv = np.loadtxt(tmp_path / "x02.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(csv[:, 0], x02_solve.t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(csv[:, 1:1 + model.state_dim], x02_solve.x.T, rtol=1e-12,
                               atol=1e-12)


def test_trajectories_satisfy_the_pmp(model, x02_solve):
    r = x02_solve
    n, k = r.x.shape
    assert r.p.shape == (n, k) and r.u.shape == (2, k) and r.t.shape == (k,)
    np.testing.assert_array_equal(r.x[:, 0], model.start_state(9, 0))
    # u = -1/2 R^-1 D' E^-T p along the whole optimum (the stationarity condition).
    lam = scipy.sparse.linalg.spsolve(model.E.T.tocsc(), r.p)
    np.testing.assert_allclose(r.u, -0.5 * np.linalg.solve(model.R, model.D.T @ lam),
                               rtol=1e-8, atol=1e-8 * np.abs(r.u).max())
    # p = grad v: at the start it is close to the LQR's 2 P x0 only where the obstacle is far,
    # but p(T) = 0 always (free end state).
    np.testing.assert_allclose(r.p[:, -1], 0, atol=1e-8)


def test_failure_raises_numerical_error_with_the_result(model):
    with pytest.raises(kfb.NumericalError, match="max_nodes") as caught:
        kfb.open_loop(model, model.start_state(9, 0), max_nodes=62)
    assert caught.value.result.status == "max_nodes"
    assert not caught.value.result.converged
    assert isinstance(caught.value, RuntimeError)


def test_the_solve_releases_the_gil(model):
    counter, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        before = counter[0]
        kfb.open_loop(model, model.start_state(9, 0), tol=1e-4)
        during = counter[0] - before
    finally:
        stop.set()
        thread.join()
    # Holding the GIL, the solve (tenths of a second) would let the counter run not at all.
    assert during > 1000
