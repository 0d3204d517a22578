#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The cost of one feedback evaluation called from Python against the same evaluation timed in
C++ (FeedbackLaw.seconds_per_call_in_cpp), measured alternately in one process: the overhead a
Python controller pays per call (docs/python.md).

    PYTHONPATH=build/python python3 benchmarks/python/feedback-overhead.py [SURROGATE.kfbs]

Without a surrogate file it trains the default one (kfb data + kfb train into results/).
Prints the medians of 7 rounds of 10^5 calls each.
"""
import os
import platform
import statistics
import sys
import timeit

import kernelfeedback as kfb

CALLS, ROUNDS = 100_000, 7


def per_call(law, x):
    python = timeit.Timer(lambda: law(x)).timeit(CALLS) / CALLS
    return python, law.seconds_per_call_in_cpp(x, CALLS)


def machine():
    try:
        with open("/proc/cpuinfo") as info:
            names = [line.split(":", 1)[1].strip() for line in info if line.startswith("model name")]
    except OSError:
        names = []
    return f"{os.cpu_count()} cores of {names[0] if names else platform.machine()}"


def main():
    if len(sys.argv) > 1:
        path = sys.argv[1]
    else:
        kfb.data(None, "results/data")
        kfb.train(None, "results/data", "results/surrogate.kfbs")
        path = "results/surrogate.kfbs"
    model = kfb.GstModel()
    surrogate = kfb.Surrogate.load(path)
    laws = {f"surrogate ({surrogate.num_centers} centres)": kfb.SurrogateLaw(surrogate, model),
            "LQR": kfb.LqrLaw(kfb.lqr(model))}
    x = model.start_state(8, 4, 1, -2)
    print(f"{machine()}, Python {platform.python_version()}, kernelfeedback {kfb.__version__}, "
          f"median of {ROUNDS} rounds of {CALLS} calls")
    print(f"{'law':<28} {'from Python':>12} {'in C++':>10} {'overhead':>10}")
    for name, law in laws.items():
        rounds = [per_call(law, x) for _ in range(ROUNDS)]
        python = statistics.median(r[0] for r in rounds)
        cpp = statistics.median(r[1] for r in rounds)
        overhead = statistics.median(r[0] - r[1] for r in rounds)
        print(f"{name:<28} {python * 1e6:9.2f} us {cpp * 1e6:7.2f} us {overhead * 1e6:7.2f} us")


if __name__ == "__main__":
    main()
