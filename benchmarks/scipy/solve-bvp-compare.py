#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The penalised PMP problem of the GST model, exported by `kfb model --export DIR`, solved with
scipy.integrate.solve_bvp (collocation with residual control, as the paper's bvp5c): the second
method the open-loop solver is compared against (docs/math/bvp-collocation.md).

Usage: solve-bvp-compare.py DIR dx,dy,vx,vy [--tol 1e-5] [--max-nodes 100000]
Prints one JSON line: converged, cost, max_penetration, mesh nodes, seconds, peak memory.

The problem, with λ = E^-T p (the costate scaled as in kfb::PenalizedPmp):
  x' = E^-1 (A x + D u),  λ' = −E^-T (Aᵀ λ + 2 Q x + ∇Π(x)),  u = −½ R^-1 Dᵀ λ,
  x(0) = x0, λ(T) = 0,  Π(x) = β^-½ Σ_i exp(β C_i(x)),  C_i = r² − |c − X_i − d_i|².
β is raised 1 → 4 → 10 from the obstacle-free solution, each step warm-started — the continuation
kfb uses — and the time of all steps is reported.
"""
import argparse
import json
import resource
import sys
import time

import numpy as np
import scipy.io
from scipy.integrate import solve_bvp


def load(directory):
    m = {k: scipy.io.mmread(f"{directory}/{k}.mtx") for k in "EADQR"}
    e, a, d, q, r = (np.asarray(m[k].todense()) for k in "EADQR")
    nodes = np.loadtxt(f"{directory}/obstacle.csv", delimiter=",", skiprows=1, ndmin=2)
    problem = json.load(open(f"{directory}/problem.json"))
    return e, a, d, q, r, nodes, problem


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("directory")
    parser.add_argument("x0")
    parser.add_argument("--tol", type=float, default=1e-5)
    parser.add_argument("--max-nodes", type=int, default=100000)
    args = parser.parse_args()
    e, a, d, q, r, nodes, problem = load(args.directory)
    n = e.shape[0]
    einv = np.linalg.inv(e)
    at, bt = einv @ a, einv @ d  # Ã, B̃
    m_u = -0.5 * np.linalg.solve(r, d.T)  # u = m_u λ
    einv_t = einv.T
    dofs = nodes[:, 0].astype(int)
    ref = nodes[:, 1:3]
    c_ob = np.array(problem["obstacle"]["center"])
    r_ob = problem["obstacle"]["radius"]
    horizon = problem["horizon"]

    dx, dy, vx, vy = (float(v) for v in args.x0.split(","))
    nq = n // 2
    x0 = np.empty(n)
    x0[0:nq:2], x0[1:nq:2], x0[nq::2], x0[nq + 1 :: 2] = dx, dy, vx, vy

    def offsets(x):  # w_i = c − X_i − d_i for every node, shape (m, 2, K)
        disp = np.stack([x[dofs], x[dofs + 1]], axis=1)
        return c_ob[None, :, None] - ref[:, :, None] - disp

    def make(beta):
        scale = np.sqrt(beta) if beta > 0 else 0.0

        def penalty_gradient(x):
            w = offsets(x)
            c = r_ob**2 - (w**2).sum(axis=1)
            g = np.zeros_like(x)
            weight = scale * np.exp(beta * c) * 2.0  # ∇_d Π_i = √β e^{βC} 2w
            np.add.at(g, dofs, weight * w[:, 0])
            np.add.at(g, dofs + 1, weight * w[:, 1])
            return g

        def fun(t, y):
            x, lam = y[:n], y[n:]
            u = m_u @ lam
            dxdt = at @ x + bt @ u
            grad = penalty_gradient(x) if beta > 0 else 0.0
            dlam = -einv_t @ (a.T @ lam + 2.0 * q @ x + grad)
            return np.vstack([dxdt, dlam])

        def jac(t, y):
            k = y.shape[1]
            j = np.zeros((2 * n, 2 * n, k))
            j[:n, :n, :] = at[:, :, None]
            j[:n, n:, :] = (bt @ m_u)[:, :, None]
            j[n:, n:, :] = (-einv_t @ a.T)[:, :, None]
            hess = np.broadcast_to(2.0 * q[:, :, None], (n, n, k)).copy()
            if beta > 0:
                w = offsets(y[:n])
                c = r_ob**2 - (w**2).sum(axis=1)
                s = scale * np.exp(beta * c)  # ∇²Π_i = √β e^{βC} (4β w wᵀ − 2 I)
                for i, dof in enumerate(dofs):
                    for p_ in range(2):
                        for q_ in range(2):
                            hess[dof + p_, dof + q_, :] += s[i] * (
                                4.0 * beta * w[i, p_] * w[i, q_] - (2.0 if p_ == q_ else 0.0)
                            )
            j[n:, :n, :] = -np.einsum("ab,bck->ack", einv_t, hess)
            return j

        def bc(ya, yb):
            return np.concatenate([ya[:n] - x0, yb[n:]])

        def bc_jac(ya, yb):
            ja, jb = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, 2 * n))
            ja[:n, :n] = np.eye(n)
            jb[n:, n:] = np.eye(n)
            return ja, jb

        return fun, jac, bc, bc_jac

    def r_pen(beta, x, lam):
        u = m_u @ lam
        cost = np.einsum("ik,ij,jk->k", x, q, x) + np.einsum("ik,ij,jk->k", u, r, u)
        w = offsets(x)
        c = r_ob**2 - (w**2).sum(axis=1)
        return cost + (np.exp(beta * c).sum(axis=0) / np.sqrt(beta) if beta > 0 else 0.0), c.max(axis=0)

    start = time.perf_counter()
    t = np.linspace(0.0, horizon, 61)
    y = np.zeros((2 * n, t.size))
    y[:n] = x0[:, None]
    total_nodes = []
    sol = None
    for beta in [0.0, 1.0, 4.0, problem["obstacle"]["beta"]]:
        fun, jac, bc, bc_jac = make(beta)
        try:
            sol = solve_bvp(fun, bc, t, y, fun_jac=jac, bc_jac=bc_jac, tol=args.tol,
                            max_nodes=args.max_nodes)
        except MemoryError:
            print(json.dumps({"converged": False, "status": "out of memory", "beta": beta,
                              "seconds": time.perf_counter() - start}))
            return 1
        total_nodes.append(int(sol.x.size))
        if sol.status != 0:
            print(json.dumps({"converged": False, "status": sol.message, "beta": beta,
                              "nodes": total_nodes, "seconds": time.perf_counter() - start}))
            return 1
        t, y = sol.x, sol.y
    seconds = time.perf_counter() - start
    beta = problem["obstacle"]["beta"]
    grid = np.linspace(0.0, horizon, 22001)
    yy = sol.sol(grid)
    running, c = r_pen(beta, yy[:n], yy[n:])
    cost = float(np.sum((running[:-1] + running[1:]) / 2.0) * (grid[1] - grid[0]))
    print(json.dumps({"converged": True, "cost": cost, "max_penetration": float(c.max()),
                      "nodes": total_nodes, "seconds": seconds,
                      "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
