# SPDX-License-Identifier: BSD-3-Clause
"""`cmake --install --component python --prefix P` gives an importable module below P."""
import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_module_imports_from_the_prefix(tmp_path):
    site = os.environ.get("KFB_PYTHON_INSTALL_DIR")
    if not site:
        pytest.fail("KFB_PYTHON_INSTALL_DIR is not set: run the tests through ctest")
    subprocess.run([os.environ["CMAKE_COMMAND"], "--install", os.environ["KFB_BUILD_DIR"],
                    "--component", "python", "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    package = tmp_path / site / "kernelfeedback"
    assert (package / "_core.pyi").exists() and (package / "py.typed").exists()
    code = ("import kernelfeedback as k; m = k.GstModel(); "
            "print(k.__file__); print(k.lqr(m).value(m.start_state(8, 4)))")
    env = dict(os.environ, PYTHONPATH=str(tmp_path / site))
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True, env=env).stdout.split()
    assert pathlib.Path(out[0]).is_relative_to(tmp_path)
    assert float(out[1]) == pytest.approx(1163.784577, abs=5e-7)
