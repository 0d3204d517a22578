# SPDX-License-Identifier: BSD-3-Clause
"""Bad input raises ValueError / TypeError with the CLI's messages, files FileError, numerical
failure NumericalError (docs/python.md, Errors)."""
import json

import numpy as np
import pytest

import kernelfeedback as kfb


def cli_message(cli, *args):
    done = cli.run(*args, check=False)
    assert done.returncode == 2, done.stderr
    return done.stderr.strip().removeprefix("kfb: ")


def test_a_bad_config_raises_the_clis_message(cli, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"mesh": {"nx": 0}}))
    with pytest.raises(ValueError) as caught:
        kfb.GstModel(str(path))
    assert str(caught.value) == cli_message(cli, "model", "--config", path)
    with pytest.raises(ValueError, match=r"mesh\.nx = 0 is out of range: expected an integer >= 1"):
        kfb.GstModel({"mesh": {"nx": 0}})
    with pytest.raises(ValueError, match="unknown"):
        kfb.GstModel({"mesh": {"nz": 3}})


def test_a_corrupt_surrogate_file_raises_the_clis_message(cli, tmp_path):
    path = tmp_path / "g.kfbs"
    path.write_text("garbage\n")
    with pytest.raises(kfb.FileError) as caught:
        kfb.Surrogate.load(str(path))
    assert isinstance(caught.value, OSError)
    assert str(caught.value) == cli_message(cli, "closed-loop", "--surrogate", path, "--x0",
                                            "8,4,0,0")
    with pytest.raises(kfb.FileError, match="nonexistent"):
        kfb.GstModel("nonexistent-config.json")


@pytest.mark.parametrize("call, message", [
    (lambda m: kfb.open_loop(m, m.start_state(8, 4), tol=2.0), "tol"),
    (lambda m: kfb.open_loop(m, m.start_state(8, 4), order=5), "order must be 4 or 6"),
    (lambda m: kfb.open_loop(m, np.zeros(5)), "x0 has 5 entries"),
    (lambda m: kfb.closed_loop(m, kfb.LqrLaw(kfb.lqr(m)), m.start_state(8, 4), method="rk4"),
     "method"),
    (lambda m: kfb.closed_loop(m, kfb.LqrLaw(kfb.lqr(m)), m.start_state(8, 4), output_step=-1),
     "output_step"),
    (lambda m: kfb.fit(np.zeros((3, 2)), np.zeros((4, 1)), kernel="linear"), "data x 3 × 2, y 4 × 1"),
    (lambda m: kfb.fit(np.zeros((3, 2)), np.zeros((3, 1)), kernel="gauss"), "gamma"),
    (lambda m: kfb.fit(np.zeros((3, 2)), np.zeros((3, 1)), kernel="spline", gamma=1), "spline"),
    (lambda m: kfb.fit(np.zeros((3, 2)), np.zeros((3, 1)), kernel="linear", rule="q"), "rule"),
    (lambda m: kfb.fit(np.array([[np.nan, 0.0]]), np.zeros((1, 1)), kernel="linear"),
     "not finite"),
    (lambda m: kfb.LqrLaw(kfb.lqr(m))(np.zeros(35)), "36 entries, got 35"),
    (lambda m: kfb.LqrLaw(kfb.lqr(m))(np.zeros((2, 2, 36))), "3 dimensions"),
    (lambda m: kfb.lqr(m).value(np.full(36, np.inf)), "not finite"),
])
def test_bad_arguments_raise_value_error_naming_them(model, call, message):
    with pytest.raises(ValueError, match=message):
        call(model)


def test_wrong_types_raise_type_error(model):
    with pytest.raises(TypeError):
        kfb.open_loop("not a model", np.zeros(36))
    with pytest.raises(TypeError):
        kfb.GstModel(42)
    with pytest.raises(TypeError, match="FeedbackLaw or a callable"):
        kfb.closed_loop(model, 3.0, model.start_state(8, 4))


def test_a_request_beyond_the_memory_limit_raises_memory_error():
    # N = 24244 states: the dense Riccati solve would need about 180 GB; refused up front.
    with pytest.raises(MemoryError, match=r"N = 24244 states needs about \d+ GB"):
        kfb.lqr(kfb.GstModel({"mesh": {"nx": 100, "ny": 60}}))


def test_a_law_that_gives_no_finite_control_raises_numerical_error(model):
    with pytest.raises(kfb.NumericalError, match="right-hand side was not finite"):
        kfb.closed_loop(model, lambda x: np.full(2, np.nan), model.start_state(8, 4))
