# SPDX-License-Identifier: BSD-3-Clause
"""GstModel and import_model against the kfb CLI's export of the same problem."""
import json

import numpy as np
import pytest
import scipy.io
import scipy.sparse

import kernelfeedback as kfb


def test_default_model_has_the_benchmarks_dimensions(model):
    # docs/benchmark.md: the 3 x 2 mesh, N = 36 states, the gripper's two forces, T = 22.
    assert model.state_dim == 36
    assert model.control_dim == 2
    assert model.horizon == 22.0
    assert model.has_obstacle
    assert model.reduction == "none"
    for name in "EAQ":
        assert scipy.sparse.issparse(getattr(model, name))
        assert getattr(model, name).shape == (36, 36)
    assert model.D.shape == (36, 2)
    np.testing.assert_array_equal(model.R, 0.1 * np.eye(2))


def test_matrices_equal_the_cli_export(model, cli, tmp_path):
    cli.run("model", "--export", tmp_path)
    for name in "EADQ":
        exported = scipy.io.mmread(tmp_path / f"{name}.mtx")
        np.testing.assert_array_equal(getattr(model, name).toarray(), exported.toarray())
    np.testing.assert_array_equal(model.R, scipy.io.mmread(tmp_path / "R.mtx").toarray())


def test_export_writes_what_the_cli_writes(model, cli, tmp_path):
    cli.run("model", "--export", tmp_path / "cli")
    model.export(str(tmp_path / "py"))
    for name in ("E.mtx", "A.mtx", "D.mtx", "Q.mtx", "R.mtx", "obstacle.csv", "problem.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def test_imported_model_equals_the_gst_model(model, cli, tmp_path):
    cli.run("model", "--export", tmp_path)
    imported = kfb.import_model(str(tmp_path))
    assert imported.state_dim == model.state_dim
    assert (imported.E != model.E).nnz == 0 and (imported.A != model.A).nnz == 0
    x0 = imported.start_state(8, 4)
    np.testing.assert_array_equal(x0, model.start_state(8, 4))
    assert kfb.lqr(imported).value(x0) == pytest.approx(kfb.lqr(model).value(x0), rel=1e-12)


def test_start_state_is_a_rigid_translation(model):
    x = model.start_state(8, 4, 1, -2)
    n = model.state_dim // 2
    positions, velocities = x[:n], x[n:]
    # Every x displacement is dx, every y displacement dy (interleaved per node), and the same
    # for the velocities (docs/benchmark.md section 5).
    assert sorted(set(positions)) == [4.0, 8.0]
    assert sorted(set(velocities)) == [-2.0, 1.0]
    assert np.count_nonzero(positions == 8) == np.count_nonzero(positions == 4) == n // 2


def test_config_as_dict_and_as_file_give_the_same_model(tmp_path):
    config = {"mesh": {"nx": 6, "ny": 4}, "cost": {"r_u": 0.2}}
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    from_dict, from_file = kfb.GstModel(config), kfb.GstModel(path)
    assert from_dict.state_dim == from_file.state_dim == 116
    assert (from_dict.A != from_file.A).nnz == 0
    np.testing.assert_array_equal(from_dict.R, 0.2 * np.eye(2))
    assert from_dict.config["mesh"]["nx"] == 6


def test_max_constraint_sees_a_node_in_the_ball(model):
    # The ball (centre (5, -1.5), radius 2) lies below the body at rest; moving the body by
    # (dx, dy) = (4, -1) puts the lower nodes inside it.
    assert model.max_constraint(model.start_state(8, 4)) < 0
    assert model.max_constraint(model.start_state(4, -1)) > 0
