# SPDX-License-Identifier: BSD-3-Clause
"""numpy <-> Eigen: every layout and dtype a user may pass gives the C-contiguous float64
answer; results are read-only views, not copies."""
import numpy as np
import pytest

import kernelfeedback as kfb


@pytest.fixture
def batch(model, rng):
    return rng.normal(size=(6, model.state_dim))


def layouts(batch):
    wide = np.zeros((batch.shape[0], 2 * batch.shape[1]))
    wide[:, ::2] = batch
    return {
        "Fortran order": np.asfortranarray(batch),
        "a strided view": wide[:, ::2],
        "a list of lists": batch.tolist(),
        "float32": batch.astype(np.float32),
        "rows reversed, then back": batch[::-1][::-1],
    }


def test_batches_in_any_layout_give_the_same_result(model, lqr, batch):
    law = kfb.LqrLaw(lqr)
    expected = law(batch)
    for name, x in layouts(batch).items():
        tol = 1e-6 if name == "float32" else 0
        np.testing.assert_allclose(law(x), expected, rtol=tol, atol=tol * 1e3, err_msg=name)


def test_integer_points_convert(model, lqr):
    x = np.array(model.start_state(8, 4), dtype=np.int64)
    assert lqr.value(x) == pytest.approx(lqr.value(x.astype(float)), rel=1e-15)


def test_fit_reads_any_layout_alike(batch):
    y = np.sin(batch[:, :3])
    expected = kfb.fit(batch, y, kernel="gauss", gamma=0.05, max_centers=4)(batch)
    for name, x in layouts(batch).items():
        if name == "float32":
            continue  # another problem (rounded points), not another layout
        np.testing.assert_array_equal(
            kfb.fit(x, y, kernel="gauss", gamma=0.05, max_centers=4)(batch), expected, err_msg=name)


def test_results_are_read_only_views(model):
    optimum = kfb.open_loop(model, model.start_state(8, 4), tol=1e-3)
    x = optimum.x
    assert not x.flags.writeable and x.base is not None
    with pytest.raises(ValueError, match="read-only"):
        x[0, 0] = 1.0
    copy = np.array(x)
    copy[0, 0] = 1.0
    assert optimum.x[0, 0] == 8.0
