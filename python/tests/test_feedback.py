# SPDX-License-Identifier: BSD-3-Clause
"""Feedback laws and closed loops against their definitions, the LQR and the kfb CLI."""
import numpy as np
import pytest
import scipy.sparse.linalg

import kernelfeedback as kfb


@pytest.fixture(scope="module")
def surrogate(model):
    # A small value-gradient surrogate from two open loops: enough to be a law, fast to fit.
    runs = [kfb.open_loop(model, model.start_state(*s), tol=1e-4) for s in ((8, 4), (6, 5))]
    x = np.vstack([r.x[:, :1600:10].T for r in runs])
    p = np.vstack([r.p[:, :1600:10].T for r in runs])
    return kfb.fit(x, p, kernel="lingauss", gamma=0.1, max_centers=60)


def test_surrogate_law_is_the_papers_formula(model, surrogate, rng):
    law = kfb.SurrogateLaw(surrogate, model)
    x = model.start_state(8, 4) + 0.1 * rng.normal(size=model.state_dim)
    # u = -1/2 R^-1 D' E^-T s(x) (paper eq. 7), by sparse solves here.
    lam = scipy.sparse.linalg.spsolve(model.E.T.tocsc(), surrogate(x))
    expected = -0.5 * np.linalg.solve(model.R, model.D.T @ lam)
    np.testing.assert_allclose(law(x), expected, rtol=1e-10, atol=1e-12)
    batch = np.vstack([x, 2 * x])
    np.testing.assert_allclose(law(batch)[1], law(2 * x), rtol=1e-14)
    # Its Jacobian against central differences.
    h = 1e-6
    fd = np.column_stack([(law(x + h * e) - law(x - h * e)) / (2 * h)
                          for e in np.eye(model.state_dim)])
    np.testing.assert_allclose(law.jacobian(x), fd, rtol=1e-5, atol=1e-6)


def test_lqr_law_is_minus_k_x(model, lqr, rng):
    law = kfb.LqrLaw(lqr)
    x = rng.normal(size=(4, model.state_dim))
    np.testing.assert_allclose(law(x), x @ -lqr.gain.T, rtol=1e-13)


def test_lqr_loop_costs_the_lqr_value(model, lqr):
    # Without the obstacle the LQR law is optimal: over T = 22 the loop's cost is x0'Px0 up to
    # the tail e^{-2 alpha T}, far below the integrator's tolerance.
    x0 = model.start_state(8, 4)
    loop = kfb.closed_loop(model, kfb.LqrLaw(lqr), x0, with_obstacle=False, rtol=1e-9, atol=1e-11)
    assert loop.cost == pytest.approx(lqr.value(x0), rel=1e-6)
    assert loop.x.shape == (model.state_dim, len(loop.t)) and loop.u.shape == (2, len(loop.t))
    np.testing.assert_allclose(loop.u[:, 0], -lqr.gain @ x0, rtol=1e-12)


def test_python_callable_law_equals_the_compiled_one(model, lqr):
    # The callable has no Jacobian, so CVODE's Newton matrices and steps differ: the two agree to
    # the integration tolerance.
    x0 = model.start_state(8, 4)
    tight = dict(with_obstacle=False, rtol=1e-10, atol=1e-12)
    compiled = kfb.closed_loop(model, kfb.LqrLaw(lqr), x0, **tight)
    from_python = kfb.closed_loop(model, lambda x: -lqr.gain @ x, x0, **tight)
    np.testing.assert_allclose(from_python.x, compiled.x, rtol=0, atol=1e-7)
    assert from_python.cost == pytest.approx(compiled.cost, rel=1e-9)


def test_a_constant_push_moves_the_rest_point(model, lqr):
    # Under u = -Kx a constant force w on the gripper (d = D w) settles at x* = -(A - DK)^-1 D w.
    w = np.array([1.0, -2.0])
    d = model.D @ w
    loop = kfb.closed_loop(model, kfb.LqrLaw(lqr), np.zeros(model.state_dim), horizon=60,
                           with_obstacle=False, disturbance=lambda t: d, rtol=1e-9, atol=1e-12)
    closed = model.A.toarray() - model.D @ lqr.gain
    np.testing.assert_allclose(loop.x[:, -1], -np.linalg.solve(closed, d), rtol=1e-5, atol=1e-7)


def test_an_exception_in_a_callable_reaches_the_caller(model):
    def broken(x):
        raise KeyError("from the law")

    with pytest.raises(KeyError, match="from the law"):
        kfb.closed_loop(model, broken, model.start_state(8, 4))


def test_closed_loop_equals_the_clis(model, surrogate, cli, tmp_path):
    surrogate.save(str(tmp_path / "s.kfbs"))
    out = cli.json("closed-loop", "--surrogate", tmp_path / "s.kfbs", "--x0", "8,4,0,0")
    loop = kfb.closed_loop(model, kfb.SurrogateLaw(surrogate, model), model.start_state(8, 4))
    assert loop.cost == pytest.approx(out["cost"], rel=1e-12)
    assert loop.max_penetration == pytest.approx(out["max_penetration"], rel=1e-9, abs=1e-12)
    assert loop.steps == out["steps"]


def test_replanning_loop_equals_the_clis(model, surrogate, cli, tmp_path):
    surrogate.save(str(tmp_path / "s.kfbs"))
    # Moving down onto the ball, far from the data of the two starts at rest.
    out = cli.json("closed-loop", "--surrogate", tmp_path / "s.kfbs", "--x0", "5,3,0,-10",
                   "--replan")
    x0 = model.start_state(5, 3, 0, -10)
    r = kfb.replanning_closed_loop(model, surrogate, x0)
    assert out["replanning"]["replanned_at"] is not None, out
    assert r.replanned_at == pytest.approx(out["replanning"]["replanned_at"], abs=1e-12)
    assert r.plan_status == out["replanning"]["plan_status"] == "converged"
    assert r.loop.cost == pytest.approx(out["cost"], rel=1e-9)
    # A shorter look-ahead sees less of the predicted loop at each check: it hands over no
    # earlier, and never with a window of nothing but the current state far from the ball.
    late = kfb.replanning_closed_loop(model, surrogate, x0, look_ahead=0.2)
    assert np.isnan(late.replanned_at) or late.replanned_at >= r.replanned_at
    plain = kfb.closed_loop(model, kfb.SurrogateLaw(surrogate, model), x0)
    assert r.loop.cost <= plain.cost * (1 + 1e-6)
    # A zero disturbance runs the loop check by check: the same loop.
    checked = kfb.replanning_closed_loop(model, surrogate, x0, disturbance=lambda t: np.zeros(36))
    assert checked.replanned_at == pytest.approx(r.replanned_at, abs=1e-12)
    assert checked.replans == r.replans == 1
    assert checked.loop.cost == pytest.approx(r.loop.cost, rel=1e-5)
    with pytest.raises(ValueError, match="replanning threshold"):
        kfb.replanning_closed_loop(model, surrogate, x0, threshold=0.0)
