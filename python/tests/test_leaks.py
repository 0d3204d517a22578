# SPDX-License-Identifier: BSD-3-Clause
"""No leak over 10^4 calls: the resident memory does not grow with the number of calls, and the
arguments' reference counts come back."""
import sys

import numpy as np

import kernelfeedback as kfb

CALLS = 10_000


def resident_bytes():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096


def growth(call):
    for _ in range(200):  # warm up: allocator pools, caches
        call()
    before = resident_bytes()
    for _ in range(CALLS):
        call()
    return resident_bytes() - before


def test_calls_do_not_leak(model, lqr, tmp_path, rng):
    x = rng.normal(size=(100, model.state_dim))
    surrogate = kfb.fit(x, x @ lqr.P, kernel="lingauss", gamma=0.1, max_centers=30)
    surrogate.save(str(tmp_path / "s.kfbs"))
    law = kfb.SurrogateLaw(surrogate, model)
    point = x[0].copy()
    # Each call returns or reads at least 28 kB (a 100 x 36 batch, the file): a leak of what
    # one call returns would be 280 MB over 10^4 calls, of a kilobyte per call 10 MB.
    calls = {
        "law(point)": lambda: law(point),
        "law(batch)": lambda: law(x),
        "surrogate(batch)": lambda: surrogate(x),
        "lqr.value_gradient(batch)": lambda: lqr.value_gradient(x),
        "Surrogate.load": lambda: kfb.Surrogate.load(str(tmp_path / "s.kfbs")),
        "model.A": lambda: model.A,
        "fit": lambda: kfb.fit(x[:20], x[:20], kernel="gauss", gamma=0.1, max_centers=5),
        "a raised ValueError": lambda: _raises(lambda: law(point[:3])),
    }
    references = sys.getrefcount(point), sys.getrefcount(x)
    for name, call in calls.items():
        assert growth(call) < 4 << 20, name
    assert (sys.getrefcount(point), sys.getrefcount(x)) == references


def _raises(call):
    try:
        call()
    except ValueError:
        return
    raise AssertionError("expected a ValueError")
