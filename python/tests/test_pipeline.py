# SPDX-License-Identifier: BSD-3-Clause
"""The pipeline's steps from Python on a few starts: the CLI's cache key, files it reads, the
progress callback."""
import json

import numpy as np
import pytest

import kernelfeedback as kfb

# Three obstacle starts, five LQR trajectories, a loose tolerance: the pipeline in seconds.
CONFIG = {"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]}, "lqr": {"trajectories": 5},
                       "open_loop_tol": 1e-3,
                       "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40}},
          "coverage": {"starts": 2}}


def test_data_train_and_reproduce(tmp_path, cli):
    calls = []
    data = kfb.data(CONFIG, str(tmp_path / "data"),
                    progress=lambda label, done, total: calls.append((label, done, total)))
    assert data["cache"] == "computed"
    assert data["obstacle"]["starts"] == 3 and data["lqr"]["trajectories"] == 5
    # The dict's key is the config's: the CLI finds the cache with the same config as a file.
    config_file = tmp_path / "config.json"
    config_file.write_text(json.dumps(CONFIG))
    again = cli.json("data", "--config", config_file, "--out", tmp_path / "data")
    assert again["cache"] == "reused" and again["cache_key"] == data["cache_key"]
    assert calls and all(0 <= done <= total for _, done, total in calls)
    samples = kfb.SampleSet.load(str(tmp_path / "data" / "obstacle-samples.kfbd"))
    assert len(samples) == data["obstacle"]["samples"]
    assert len(set(samples.trajectory)) == 3

    train = kfb.train(CONFIG, str(tmp_path / "data"), str(tmp_path / "s.kfbs"))
    surrogate = kfb.Surrogate.load(str(tmp_path / "s.kfbs"))
    assert [s.num_centers for s in surrogate.stages] == [train["stage1"]["centers"],
                                                        train["stage2"]["centers"]]
    # Stage 2's reported max residual is the surrogate's on the obstacle samples (VKOGA updates
    # it in the Newton basis: equal up to rounding relative to the data's size).
    residual = np.linalg.norm(samples.Y - surrogate(samples.X), axis=1).max()
    scale = np.linalg.norm(samples.Y, axis=1).max()
    assert residual == pytest.approx(train["stage2"]["max_residual"], abs=1e-10 * scale)
    model = kfb.GstModel(CONFIG)

    report = kfb.reproduce(CONFIG, str(tmp_path / "results"))
    assert len(report["table1"]) >= 3
    assert (tmp_path / "results" / "report.md").exists()
    x0 = model.start_state(8, 4)
    loop = kfb.closed_loop(model, kfb.SurrogateLaw(surrogate, model), x0)
    assert np.linalg.norm(loop.x[:, -1]) < 1e-2 * np.linalg.norm(x0)


def test_an_exception_in_the_progress_callback_is_raised_after_the_step(tmp_path):
    def broken(label, done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        kfb.data(CONFIG, str(tmp_path / "data"), progress=broken)
