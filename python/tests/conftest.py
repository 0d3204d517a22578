# SPDX-License-Identifier: BSD-3-Clause
"""Fixtures of the Python module's tests: the default GST model and the kfb CLI (KFB_CLI), whose
results the module's must equal."""
import json
import os
import subprocess

import numpy as np
import pytest

import kernelfeedback as kfb


@pytest.fixture(scope="session")
def model():
    return kfb.GstModel()


@pytest.fixture(scope="session")
def lqr(model):
    return kfb.lqr(model)


class Cli:
    """Runs the kfb program; its JSON summary (stdout) and stderr."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, check=True):
        done = subprocess.run([self.path, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"kfb {' '.join(map(str, args))} exited {done.returncode}: "
                                 f"{done.stderr}")
        return done

    def json(self, *args):
        return json.loads(self.run(*args).stdout)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("KFB_CLI")
    if not path:
        pytest.fail("KFB_CLI (the kfb program) is not set: run the tests through ctest")
    return Cli(path)


@pytest.fixture
def rng():
    return np.random.default_rng(17)
