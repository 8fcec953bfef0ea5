#!/usr/bin/env python3
"""Our default `ocp solve` (hp mesh refinement to mesh tolerance 1e-6, verified) against
CasADi + Ipopt on one fixed Chebyshev-Gauss-Lobatto grid of N + 1 = 35 points, side by side.

Not part of CI (needs `pip install casadi`). Run from the workspace root after
`cargo build --release -p ocp-transcribe --bin ocp`:

    python3 scripts/mesh_vs_casadi.py [--reps 5]

Per problem and repetition, alternating: CasADi's whole process for the fixed grid (building
the symbolic NLP, creating the solver, i.e. its derivatives, and solving) and ours (the `ocp
solve FILE --json OUT` process, wall time, everything from reading the file to the verified
result, plus the `total_s` it reports). Prints best times, iterations, the objectives' errors
against the analytic optima, the time ratio ours / CasADi per problem and its median.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile
import time

import casadi as ca
import numpy as np

# Chebyshev-Lobatto points, differentiation matrix and Clenshaw-Curtis weights (thesis 5.3),
# ascending on [-1, 1]: the one construction of the scripts.
from casadi_cgl import cgl

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OCP = os.path.join(ROOT, "target", "release", "ocp")
PROBLEMS = os.path.join(ROOT, "examples", "problems")


INF = float("inf")

# name: states (lo, hi, initial, final), controls (lo, hi), dynamics, path constraints
# (function, lo, hi), tf (fixed value or (lo, hi, guess)), objective, optimum.
SPECS = {
    "double_integrator": dict(
        x=[(-INF, INF, 0.0, 1.0), (-INF, INF, 0.0, 0.0)], u=[(-1.0, 1.0)],
        f=lambda x, u: [x[1], u[0]], path=[], tf=(0.1, 10.0, 1.5),
        mayer=True, lagrange=None, optimum=2.0),
    "bryson_denham": dict(
        x=[(-INF, INF, 0.0, 0.0), (-INF, INF, 1.0, -1.0)], u=[(-INF, INF)],
        f=lambda x, u: [x[1], u[0]], path=[(lambda x, u: x[0], -INF, 1.0 / 9.0)], tf=1.0,
        mayer=False, lagrange=lambda x, u: 0.5 * u[0] ** 2, optimum=4.0),
    "double_integrator_vlimit": dict(
        x=[(-INF, INF, 0.0, 1.0), (-INF, INF, 0.0, 0.0)], u=[(-1.0, 1.0)],
        f=lambda x, u: [x[1], u[0]], path=[(lambda x, u: x[1], -INF, 0.5)],
        tf=(0.1, 10.0, 2.0), mayer=True, lagrange=None, optimum=2.5),
    "triple_integrator_jerk": dict(
        x=[(-INF, INF, 0.0, 1.0), (-INF, INF, 0.0, 0.0), (-INF, INF, 0.0, 0.0)],
        u=[(-1.0, 1.0)], f=lambda x, u: [x[1], x[2], u[0]], path=[],
        tf=(0.5, 10.0, 3.0), mayer=True, lagrange=None, optimum=32 ** (1 / 3)),
    "brachistochrone": dict(
        x=[(-INF, INF, 0.0, 2.0), (-INF, INF, 0.0, 1.0), (0.0, INF, 0.0, None)],
        u=[(0.0, math.pi)],
        f=lambda x, u: [x[2] * ca.sin(u[0]), x[2] * ca.cos(u[0]), 9.81 * ca.cos(u[0])],
        path=[], tf=(0.1, 5.0, 1.0), mayer=True, lagrange=None,
        optimum=0.8055638295163988, u_guess=1.5),
}


def casadi_fixed_grid(spec, n_points):
    """Builds and solves the CGL transcription with N + 1 = n_points; returns (objective,
    iterations, build + creation + solve seconds)."""
    t_start = time.perf_counter()
    z, D, w = cgl(n_points)
    N, ns, nc = n_points, len(spec["x"]), len(spec["u"])
    X = ca.SX.sym("X", N, ns)
    U = ca.SX.sym("U", N, nc)
    free_tf = isinstance(spec["tf"], tuple)
    tf = ca.SX.sym("tf") if free_tf else spec["tf"]
    g, lbg, ubg = [], [], []
    F = [spec["f"]([X[j, k] for k in range(ns)], [U[j, k] for k in range(nc)]) for j in range(N)]
    for k in range(ns):
        g.append(ca.mtimes(ca.DM(D), X[:, k]) - tf / 2 * ca.vertcat(*[F[j][k] for j in range(N)]))
        lbg += [0.0] * N
        ubg += [0.0] * N
    for h, lo, hi in spec["path"]:
        for j in range(N):
            g.append(h([X[j, k] for k in range(ns)], [U[j, k] for k in range(nc)]))
            lbg.append(lo)
            ubg.append(hi)
    if spec["mayer"]:
        obj = tf
    else:
        L = spec["lagrange"]
        obj = tf / 2 * sum(w[j] * L([X[j, k] for k in range(ns)], [U[j, k] for k in range(nc)])
                           for j in range(N))
    x = ca.vertcat(ca.vec(X), ca.vec(U), *( [tf] if free_tf else []))
    nx = x.shape[0]
    lbx, ubx, x0 = -np.inf * np.ones(nx), np.inf * np.ones(nx), np.zeros(nx)
    tf_guess = spec["tf"][2] if free_tf else spec["tf"]
    for k, (lo, hi, x_init, x_fin) in enumerate(spec["x"]):
        for j in range(N):
            lbx[k * N + j], ubx[k * N + j] = lo, hi
            end = x_fin if x_fin is not None else x_init
            x0[k * N + j] = x_init + (end - x_init) * (z[j] + 1) / 2
        lbx[k * N] = ubx[k * N] = x_init
        if x_fin is not None:
            lbx[k * N + N - 1] = ubx[k * N + N - 1] = x_fin
    for k, (lo, hi) in enumerate(spec["u"]):
        guess = spec.get("u_guess", 0.0)
        for j in range(N):
            c = ns * N + k * N + j
            lbx[c], ubx[c], x0[c] = lo, hi, guess
    if free_tf:
        lbx[-1], ubx[-1], x0[-1] = spec["tf"][0], spec["tf"][1], tf_guess
    nlp = {"x": x, "f": obj, "g": ca.vertcat(*g)}
    solver = ca.nlpsol("s", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False,
                                          "ipopt.sb": "yes"})
    res = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    elapsed = time.perf_counter() - t_start
    return float(res["f"]), int(solver.stats()["iter_count"]), elapsed


def ours(name, out):
    """Runs `ocp solve` with its defaults; returns (objective, iterations, verified, wall s,
    reported total_s)."""
    t = time.perf_counter()
    subprocess.run([OCP, "solve", os.path.join(PROBLEMS, name + ".toml"), "--json", out],
                   check=False, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    with open(out) as f:
        d = json.load(f)
    return d["objective"], d["iterations"], d["verified"], wall, d["timings"]["total_s"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--points", type=int, default=35)
    args = ap.parse_args()
    out = os.path.join(tempfile.mkdtemp(), "ocp.json")
    ratios = []
    print(f"{'problem':<26} {'casadi [s]':>10} {'it':>4} {'rel.err':>8} | {'ours wall [s]':>13} "
          f"{'total_s':>8} {'it':>4} {'verified':>8} {'rel.err':>8} | {'ratio':>6}")
    for name, spec in SPECS.items():
        best_c, best_o, best_total = INF, INF, INF
        for _ in range(args.reps):
            jc, itc, tc = casadi_fixed_grid(spec, args.points)
            jo, ito, ver, wall, total = ours(name, out)
            best_c, best_o, best_total = min(best_c, tc), min(best_o, wall), min(best_total, total)
        opt = spec["optimum"]
        ratio = best_o / best_c
        ratios.append(ratio)
        print(f"{name:<26} {best_c:>10.4f} {itc:>4} {abs(jc - opt) / opt:>8.1e} | {best_o:>13.4f} "
              f"{best_total:>8.4f} {ito:>4} {str(ver):>8} {abs(jo - opt) / opt:>8.1e} | {ratio:>6.3f}")
    print(f"median time ratio ours / CasADi (N + 1 = {args.points}): {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
