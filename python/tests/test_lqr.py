# SPDX-License-Identifier: BSD-3-Clause
"""kfb.lqr against the reference values and against scipy's CARE solver (a second method)."""
import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg

import kernelfeedback as kfb


@pytest.mark.parametrize("start, value", [((8, 4, 0, 0), 1163.784577), ((9, 0, 0, 0), 1184.367550),
                                          ((8, 4, 0, -10), 1635.715260)])
def test_value_matches_the_reference_values(model, lqr, start, value):
    # docs/benchmark.md, reference values (independent scipy computation, 7 digits).
    assert lqr.value(model.start_state(*start)) == pytest.approx(value, abs=5e-7)


def test_riccati_solution_equals_scipys(model, lqr):
    e = model.E.tocsc()
    a_tilde = scipy.sparse.linalg.spsolve(e, model.A.tocsc()).toarray()
    b_tilde = scipy.sparse.linalg.spsolve(e, model.D.tocsc()).toarray()
    p = scipy.linalg.solve_continuous_are(a_tilde, b_tilde, model.Q.toarray(), model.R)
    np.testing.assert_allclose(lqr.P, p, rtol=1e-8, atol=1e-8 * np.abs(p).max())
    np.testing.assert_allclose(lqr.gain, np.linalg.solve(model.R, b_tilde.T @ p),
                               rtol=1e-7, atol=1e-8)
    assert lqr.riccati_residual < 1e-12
    assert lqr.spectral_abscissa < 0


def test_batches_equal_points(model, lqr, rng):
    x = rng.normal(size=(5, model.state_dim))
    values = lqr.value(x)
    assert values.shape == (5,)
    for i in range(5):
        assert values[i] == pytest.approx(x[i] @ lqr.P @ x[i], rel=1e-12)
        np.testing.assert_allclose(lqr.value_gradient(x)[i], 2 * lqr.P @ x[i], rtol=1e-12)
        np.testing.assert_allclose(lqr.control(x)[i], -lqr.gain @ x[i], rtol=1e-12)


def test_value_gradient_matches_finite_differences(model, lqr, rng):
    x = model.start_state(8, 4, 1, -1)
    h = 1e-5
    fd = np.array([(lqr.value(x + h * e) - lqr.value(x - h * e)) / (2 * h)
                   for e in np.eye(model.state_dim)])
    np.testing.assert_allclose(lqr.value_gradient(x), fd, rtol=1e-7, atol=1e-6)
