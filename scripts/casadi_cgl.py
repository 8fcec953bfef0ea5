#!/usr/bin/env python3
"""Reference timings: the same Chebyshev-Gauss-Lobatto transcription (thesis 5.3) in CasADi + Ipopt.

Not part of CI. Run: python3 scripts/casadi_cgl.py  (needs `pip install casadi`).
Prints, per problem and N + 1: build (symbolic NLP), nlpsol creation (derivative generation),
solve times, Ipopt iterations and the optimum, to compare with
`cargo bench -p ocp-transcribe --bench classic`.
"""
import math
import time

import casadi as ca
import numpy as np


def cgl(n_points):
    n = n_points - 1
    z = np.array([math.sin(math.pi * (2 * i - n) / (2 * n)) for i in range(n_points)])
    v = np.array([(0.5 if i in (0, n) else 1.0) * (-1) ** i for i in range(n_points)])
    d = np.zeros((n_points, n_points))
    for i in range(n_points):
        for j in range(n_points):
            if i != j:
                d[i, j] = (v[j] / v[i]) / (z[i] - z[j])
        d[i, i] = -d[i].sum()
    w = np.zeros(n_points)
    for j in range(n_points):
        th = j * math.pi / n
        s = 1.0
        for k in range(1, n // 2 + 1):
            b = 1.0 if 2 * k == n else 2.0
            s -= b / (4 * k * k - 1) * math.cos(2 * k * th)
        w[j] = (1.0 if j in (0, n) else 2.0) / n * s
    return z, d, w


def problem(name, n_points):
    """Returns (x, f, g, lbx, ubx, lbg, ubg, x0) of the transcribed problem."""
    z, D, w = cgl(n_points)
    N = n_points
    if name in ("double_integrator", "triple_integrator_jerk"):
        ns = 2 if name == "double_integrator" else 3
        X = ca.SX.sym("X", N, ns)
        U = ca.SX.sym("U", N)
        tf = ca.SX.sym("tf")
        F = [X[:, k + 1] for k in range(ns - 1)] + [U]
        g = [ca.mtimes(ca.DM(D), X[:, k]) - tf / 2 * F[k] for k in range(ns)]
        x = ca.vertcat(ca.vec(X), U, tf)
        lbx = -np.inf * np.ones(x.shape[0])
        ubx = np.inf * np.ones(x.shape[0])
        x0 = np.zeros(x.shape[0])
        for k in range(ns):
            lbx[k * N] = ubx[k * N] = 0.0
            end = 1.0 if k == 0 else 0.0
            lbx[k * N + N - 1] = ubx[k * N + N - 1] = end
        for j in range(N):
            x0[j] = (z[j] + 1) / 2
        lbx[ns * N: ns * N + N] = -1.0
        ubx[ns * N: ns * N + N] = 1.0
        lbx[-1], ubx[-1] = (0.1, 10.0) if ns == 2 else (0.5, 10.0)
        x0[-1] = 1.5 if ns == 2 else 3.0
        f = tf
    elif name == "bryson_denham":
        X = ca.SX.sym("X", N, 2)
        U = ca.SX.sym("U", N)
        g = [ca.mtimes(ca.DM(D), X[:, 0]) - 0.5 * X[:, 1],
             ca.mtimes(ca.DM(D), X[:, 1]) - 0.5 * U]
        x = ca.vertcat(ca.vec(X), U)
        lbx = -np.inf * np.ones(x.shape[0])
        ubx = np.inf * np.ones(x.shape[0])
        lbx[0] = ubx[0] = 0.0
        lbx[N - 1] = ubx[N - 1] = 0.0
        lbx[N] = ubx[N] = 1.0
        lbx[2 * N - 1] = ubx[2 * N - 1] = -1.0
        ubx[:N] = 1.0 / 9.0
        x0 = np.zeros(x.shape[0])
        for j in range(N):
            x0[N + j] = 1.0 - (z[j] + 1)
        f = 0.5 * ca.dot(ca.DM(w / 2), U * U)
    else:
        raise ValueError(name)
    g = ca.vertcat(*g)
    return x, f, g, lbx, ubx, np.zeros(g.shape[0]), np.zeros(g.shape[0]), x0


def main():
    print(f"{'problem':<24} {'N+1':>4} {'build_ms':>9} {'deriv_ms':>9} {'solve_ms':>9} {'total_ms':>9} {'iter':>5} {'objective':>14}")
    for name in ("double_integrator", "bryson_denham", "triple_integrator_jerk"):
        for n_points in (8, 12, 20, 35, 100):
            t0 = time.perf_counter()
            x, f, g, lbx, ubx, lbg, ubg, x0 = problem(name, n_points)
            t1 = time.perf_counter()
            solver = ca.nlpsol("s", "ipopt", {"x": x, "f": f, "g": g},
                               {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes"})
            t2 = time.perf_counter()
            r = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            t3 = time.perf_counter()
            it = solver.stats()["iter_count"]
            print(f"{name:<24} {n_points:>4} {1e3*(t1-t0):>9.3f} {1e3*(t2-t1):>9.3f} {1e3*(t3-t2):>9.3f} "
                  f"{1e3*(t3-t0):>9.3f} {it:>5} {float(r['f']):>14.8f}")


if __name__ == "__main__":
    main()
