#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""kernelfeedback side by side with what a Python user would otherwise call, on the same problem
and data: scipy's solve_continuous_are (LQR), solve_bvp (the open loop), solve_ivp (a closed
loop), and the VKOGA package if it is installed (else the greedy interpolant by definition in
numpy). Prints the times and the agreement, one line each; exits 1 if any pair disagrees beyond
what their tolerances allow.

    PYTHONPATH=build/python python3 examples/python/versus-scipy.py [--tol 1e-4]

--tol is solve_bvp's tolerance (kfb solves at 1e-6, its default, as in docs/python.md).
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.integrate
import scipy.linalg
import scipy.sparse.linalg

import kernelfeedback as kfb

SOLVE_BVP = pathlib.Path(__file__).resolve().parents[2] / "benchmarks/scipy/solve-bvp-compare.py"


def timed(call):
    start = time.perf_counter()
    result = call()
    return result, time.perf_counter() - start


disagreements = []


def report(task, kfb_seconds, other, other_seconds, agreement, agrees):
    print(f"{task:<34} kfb {kfb_seconds:8.4f} s   {other:<22} {other_seconds:8.3f} s   "
          f"x{other_seconds / kfb_seconds:7.1f}   {agreement}{'' if agrees else '  DISAGREE'}")
    if not agrees:
        disagreements.append(task)


def lqr(model):
    gain, t_kfb = timed(lambda: kfb.lqr(model))
    e = model.E.tocsc()

    def scipy_lqr():
        at = scipy.sparse.linalg.spsolve(e, model.A.tocsc()).toarray()
        bt = scipy.sparse.linalg.spsolve(e, model.D.tocsc()).toarray()
        return scipy.linalg.solve_continuous_are(at, bt, model.Q.toarray(), model.R), at, bt

    (p, at, bt), t_scipy = timed(scipy_lqr)
    error = np.abs(gain.P - p).max() / np.abs(p).max()
    report("LQR (Riccati)", t_kfb, "solve_continuous_are", t_scipy,
           f"max |P - P_scipy| / max |P| = {error:.1e}", error < 1e-8)
    return gain, at, bt


def open_loop(model, x0, start, tol):
    optimum, t_kfb = timed(lambda: kfb.open_loop(model, x0))
    with tempfile.TemporaryDirectory() as directory:
        model.export(directory)
        done = subprocess.run([sys.executable, str(SOLVE_BVP), directory, start, "--tol", str(tol)],
                              capture_output=True, text=True)
    scipy_result = json.loads(done.stdout)
    if not scipy_result["converged"]:
        print(f"open loop: solve_bvp failed ({scipy_result['status']}) after "
              f"{scipy_result['seconds']:.1f} s")
        return optimum
    # solve_bvp controls the collocation residual to tol, not the cost: allow tol itself.
    difference = abs(optimum.cost - scipy_result["cost"]) / optimum.cost
    report(f"open loop {start} (PMP BVP)", t_kfb, f"solve_bvp tol {tol:g}",
           scipy_result["seconds"], f"cost {optimum.cost:.6f} vs {scipy_result['cost']:.6f}",
           difference < tol)
    return optimum


def closed_loop(model, lqr_, at, bt, x0):
    loop, t_kfb = timed(lambda: kfb.closed_loop(model, kfb.LqrLaw(lqr_), x0, with_obstacle=False))
    closed = at - bt @ lqr_.gain
    ivp, t_scipy = timed(lambda: scipy.integrate.solve_ivp(
        lambda t, x: closed @ x, (0, model.horizon), x0, method="BDF", t_eval=loop.t,
        jac=closed, rtol=1e-6, atol=1e-8))
    error = np.abs(loop.x - ivp.y).max()
    report("closed loop under the LQR law", t_kfb, "solve_ivp BDF", t_scipy,
           f"max |x - x_ivp| = {error:.1e}", error < 1e-3)


def greedy_reference(x, y, gamma, centers):
    """f-greedy VKOGA by definition: the interpolant on the chosen centres, solved afresh."""
    chosen, residual = [], y.copy()
    kernel = lambda a, b: np.exp(-gamma * ((a[:, None] - b[None]) ** 2).sum(-1))
    for _ in range(centers):
        norms = (residual ** 2).sum(1)
        norms[chosen] = -1
        chosen.append(int(norms.argmax()))
        alpha = np.linalg.solve(kernel(x[chosen], x[chosen]), y[chosen])
        residual = y - kernel(x, x[chosen]) @ alpha
    return chosen, y - residual


def vkoga(x, y, gamma, centers):
    surrogate, t_kfb = timed(lambda: kfb.fit(x, y, kernel="gauss", gamma=gamma,
                                             max_centers=centers, threads=1))
    try:
        from vkoga.kernels import Gaussian
        from vkoga.vkoga import VKOGA

        package = VKOGA(kernel=Gaussian(ep=np.sqrt(gamma)), greedy_type="f_greedy",
                        verbose=False, tol_f=1e-10, tol_p=1e-10)
        _, t_other = timed(lambda: package.fit(x, y, maxIter=centers))
        chosen, prediction, other = list(package.indI_), package.predict(x), "VKOGA package"
    except ImportError:
        (chosen, prediction), t_other = timed(lambda: greedy_reference(x, y, gamma, centers))
        other = "numpy, by definition"
    same = chosen == surrogate.reports[-1].centers
    error = np.abs(surrogate(x) - prediction).max() / np.abs(y).max()
    report(f"VKOGA f-greedy, {len(x)} points", t_kfb, other, t_other,
           f"same centres: {same}, max |s - s_other| / max |y| = {error:.1e}", same and error < 1e-6)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tol", type=float, default=1e-4, help="solve_bvp's tolerance")
    args = parser.parse_args()
    model = kfb.GstModel()
    x0 = model.start_state(8, 4)
    print(f"kernelfeedback {kfb.__version__}, GST model N = {model.state_dim}; times of one "
          "call each, the ratio other/kfb")
    lqr_, at, bt = lqr(model)
    optimum = open_loop(model, x0, "8,4,0,0", args.tol)
    closed_loop(model, lqr_, at, bt, x0)
    # The training data's kind: (x, p = grad v) along two optima, every 0.04 up to t = 16.
    optima = [optimum, kfb.open_loop(model, model.start_state(9, 0))]
    x = np.vstack([o.x[:, :1600:4].T for o in optima])
    p = np.vstack([o.p[:, :1600:4].T for o in optima])
    # 100 centres: beyond, the kernel matrix's condition (~1e12) spoils the by-definition solves.
    vkoga(x, p, 0.1, 100)
    return 1 if disagreements else 0


if __name__ == "__main__":
    sys.exit(main())
