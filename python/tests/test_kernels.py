# SPDX-License-Identifier: BSD-3-Clause
"""Kernels, VKOGA and surrogates against a direct numpy implementation and the kfb CLI."""
import numpy as np
import pytest

import kernelfeedback as kfb


def gaussian(x, y, gamma):
    d2 = ((x[:, None, :] - y[None, :, :]) ** 2).sum(-1)
    return np.exp(-gamma * d2)


def greedy_interpolation(x, y, gamma, centers):
    """f-greedy by definition: the point of largest residual joins the centres, the interpolant
    on the centres is solved afresh (no Newton basis). Returns the centres and the max residual
    before each step."""
    chosen, history, residual = [], [], y.copy()
    for _ in range(centers):
        norms = np.linalg.norm(residual, axis=1)
        norms[chosen] = -1
        history.append(norms.max())
        chosen.append(int(norms.argmax()))
        k = gaussian(x[chosen], x[chosen], gamma)
        alpha = np.linalg.solve(k, y[chosen])
        residual = y - gaussian(x, x[chosen], gamma) @ alpha
    return chosen, history, residual


@pytest.fixture
def data(rng):
    x = rng.uniform(-1, 1, size=(300, 2))
    y = np.column_stack([np.sin(3 * x[:, 0]) * x[:, 1], np.cos(2 * x[:, 1]), x[:, 0] ** 2])
    return x, y


def test_fit_equals_greedy_interpolation_by_definition(data):
    x, y = data
    s = kfb.fit(x, y, kernel="gauss", gamma=2.0, max_centers=15)
    report = s.reports[-1]
    chosen, history, residual = greedy_interpolation(x, y, 2.0, 15)
    assert report.centers == chosen
    np.testing.assert_allclose(report.max_residual_history, history, rtol=1e-9)
    np.testing.assert_allclose(s(x), y - residual, rtol=1e-8, atol=1e-10)
    assert report.stop == "max_centers"
    miss = np.linalg.norm(s(x[chosen]) - y[chosen], axis=1).max()
    assert report.center_error == pytest.approx(miss, abs=1e-12)
    assert report.center_error < 1e-9


def test_an_input_map_is_greedy_interpolation_of_the_mapped_points(data, tmp_path):
    x, y = data
    l = np.array([[1.0, 0.0], [0.0, 0.3]])  # the second coordinate counts 0.3
    s = kfb.fit(x, y, kernel="gauss", gamma=2.0, max_centers=15, input_map=l)
    chosen, history, residual = greedy_interpolation(x @ l.T, y, 2.0, 15)
    assert s.reports[-1].centers == chosen
    np.testing.assert_allclose(s(x), y - residual, rtol=1e-8, atol=1e-10)
    np.testing.assert_array_equal(s.stages[0].input_map, l)
    np.testing.assert_allclose(s.stages[0].centers, x[chosen] @ l.T, rtol=0, atol=0)
    path = tmp_path / "mapped.kfbs"
    s.save(str(path))
    np.testing.assert_array_equal(kfb.Surrogate.load(str(path))(x), s(x))
    assert kfb.fit(x, y, kernel="gauss", gamma=2.0, max_centers=3).stages[0].input_map is None
    with pytest.raises(ValueError, match="input_map"):
        kfb.fit(x, y, kernel="gauss", gamma=2.0, input_map=np.eye(3))


def test_noise_reference_is_a_ridge_and_a_selection_by_each_rows_size(data):
    """With noise_reference = y_ref, row i has sigma_i = max(1, |Y_i|/y_ref): the ridge
    lambda sigma_i^2 in the fit and |r_i|/sigma_i in the greedy step, by definition in numpy."""
    x, y = data
    y = y * np.exp(3 * x[:, :1])  # rows of very different size
    lam, y_ref, gamma = 0.05, 0.5, 2.0
    sigma2 = np.maximum(1.0, np.linalg.norm(y, axis=1) / y_ref) ** 2
    assert (sigma2 > 1).sum() > 50
    chosen, residual = [], y.copy()
    for _ in range(15):
        relative = np.linalg.norm(residual, axis=1) / np.sqrt(sigma2)
        relative[chosen] = -1
        chosen.append(int(relative.argmax()))
        k = gaussian(x[chosen], x[chosen], gamma) + lam * np.diag(sigma2[chosen])
        alpha = np.linalg.solve(k, y[chosen])
        residual = y - gaussian(x, x[chosen], gamma) @ alpha
    s = kfb.fit(x, y, kernel="gauss", gamma=gamma, max_centers=15, regularization=lam,
                noise_reference=y_ref)
    assert s.reports[-1].centers == chosen
    np.testing.assert_allclose(s(x), y - residual, rtol=1e-8, atol=1e-10)
    uniform = kfb.fit(x, y, kernel="gauss", gamma=gamma, max_centers=15, regularization=lam)
    assert uniform.reports[-1].centers != chosen
    with pytest.raises(ValueError, match="noise_reference"):
        kfb.fit(x, y, kernel="gauss", gamma=gamma, noise_reference=-1)


def test_surrogate_is_the_kernel_expansion_of_its_stages(data):
    x, y = data
    base = kfb.fit(x, y, kernel="linear", max_centers=2)
    s = kfb.fit(x, y, kernel="lingauss", gamma=1.0, max_centers=20, base=base)
    assert len(s.stages) == 2 and s.num_centers == 22
    expected = np.zeros_like(y)
    for stage in s.stages:
        c, alpha = stage.centers, stage.coefficients
        k = x @ c.T
        if stage.kernel.name == "lingauss":
            k *= gaussian(x, c, stage.kernel.gamma)
        expected += k @ alpha
    np.testing.assert_allclose(s(x), expected, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(s.residual(x, y), y - s(x), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(s(x[3]), s(x)[3], rtol=1e-14)
    np.testing.assert_allclose(s.stages[1].kernel.matrix(x[:4], x[:3]),
                               (x[:4] @ x[:3].T) * gaussian(x[:4], x[:3], 1.0), rtol=1e-12)


def test_fit_equals_the_clis_and_files_round_trip(data, cli, tmp_path):
    x, y = data
    kfb.SampleSet(x, y, trajectory=list(range(len(x))), t=np.zeros(len(x))).save(
        str(tmp_path / "d.csv"))
    cli.run("fit", "--data", tmp_path / "d.csv", "--kernel", "gauss", "--gamma", 2,
            "--max-centers", 15, "--out", tmp_path / "cli.kfbs")
    from_cli = kfb.Surrogate.load(str(tmp_path / "cli.kfbs"))
    s = kfb.fit(x, y, kernel="gauss", gamma=2.0, max_centers=15)
    np.testing.assert_array_equal(from_cli(x), s(x))
    s.save(str(tmp_path / "py.kfbs"))
    # The CLI fits the next stage on top of the file Python wrote: the same as fitting it here.
    cli.run("fit", "--data", tmp_path / "d.csv", "--kernel", "linear", "--max-centers", 2,
            "--base", tmp_path / "py.kfbs", "--out", tmp_path / "two.kfbs")
    two = kfb.fit(x, y, kernel="linear", max_centers=2, base=kfb.Surrogate.load(str(tmp_path / "py.kfbs")))
    np.testing.assert_array_equal(kfb.Surrogate.load(str(tmp_path / "two.kfbs"))(x), two(x))


def test_sample_sets_round_trip(data, tmp_path):
    x, y = data
    ids = [i // 10 for i in range(len(x))]
    t = np.arange(len(x)) * 0.1
    for name in ("d.kfbd", "d.csv"):
        kfb.SampleSet(x, y, trajectory=ids, t=t).save(str(tmp_path / name))
        back = kfb.SampleSet.load(str(tmp_path / name))
        np.testing.assert_array_equal(back.X, x)
        np.testing.assert_array_equal(back.Y, y)
        assert back.trajectory == ids and len(back) == len(x)
        np.testing.assert_array_equal(back.t, t)


def test_cross_validation_picks_the_grids_best_gamma(data):
    x, y = data
    groups = [i % 30 for i in range(len(x))]
    cv = kfb.cross_validate_gamma(x, y, kernel="gauss", gammas=[0.01, 2.0, 500.0], folds=3,
                                  max_centers=20, groups=groups)
    assert cv.gammas == [0.01, 2.0, 500.0]
    assert cv.best_gamma == cv.gammas[int(np.argmin(cv.rms_error))]
    # gamma = 500 makes every kernel a spike far narrower than the points' spacing: it cannot
    # generalise to the left-out folds.
    assert cv.rms_error[2] > cv.rms_error[1]
    s = kfb.fit(x, y, kernel="gauss", gamma_grid=[0.01, 2.0, 500.0], folds=3, max_centers=20,
                groups=groups)
    assert s.reports[-1].cross_validation.best_gamma == cv.best_gamma
    assert s.stages[0].kernel.gamma == cv.best_gamma


def test_trainer_builds_the_same_stages_as_fit_with_base(data):
    x, y = data
    trainer = kfb.Trainer(2, 3)
    trainer.add_stage(x, y, kernel="linear", max_centers=2)
    calls = []
    trainer.add_stage(x, y, kernel="gauss", gamma=2.0, max_centers=10,
                      progress=lambda what, done, total: calls.append((done, total)))
    direct = kfb.fit(x, y, kernel="gauss", gamma=2.0, max_centers=10,
                     base=kfb.fit(x, y, kernel="linear", max_centers=2))
    np.testing.assert_array_equal(trainer.surrogate(x), direct(x))
    assert len(trainer.reports) == 2
    assert calls and calls[-1][0] == calls[-1][1]


def test_kernel_regressor_fits_and_predicts(data):
    x, y = data
    model = kfb.KernelRegressor(kernel="gauss", gamma=2.0, max_centers=40).fit(x, y[:, 0])
    prediction = model.predict(x)
    assert prediction.shape == (len(x),)
    assert model.score(x, y[:, 0]) > 0.99
    np.testing.assert_array_equal(prediction, model.surrogate_(x)[:, 0])
