#!/usr/bin/env python3
"""Solve the Hock-Schittkowski problems of `tests/data/hs_problems.json` with CasADi's Ipopt.

The problems are the ones of `tests/src/hs.rs`, exported as infix text by
`cargo run -p tests --bin hs_export > tests/data/hs_problems.json`, so both sides solve the
same models. Writes `tests/data/ipopt_hs.json` (iterations, status, objective, solution, time
per iteration), the reference of the `hs_iterations` benchmark. Not run by CI; needs
`pip install casadi`.
"""
import json
import math
import os
import sys
import time

import casadi as ca

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
PROBLEMS = os.path.join(ROOT, "tests", "data", "hs_problems.json")
OUT = os.path.join(ROOT, "tests", "data", "ipopt_hs.json")

# The functions ocp-ad's Display prints, in CasADi.
NAMESPACE = {
    "sin": ca.sin, "cos": ca.cos, "tan": ca.tan, "asin": ca.asin, "acos": ca.acos,
    "atan": ca.atan, "sinh": ca.sinh, "cosh": ca.cosh, "tanh": ca.tanh, "exp": ca.exp,
    "ln": ca.log, "sqrt": ca.sqrt, "abs": ca.fabs, "sign": ca.sign,
    "square": lambda a: a * a, "pow": lambda a, b: a ** b, "atan2": ca.atan2,
    "min": ca.fmin, "max": ca.fmax, "select": lambda c, a, b: ca.if_else(c > 0, a, b),
    "inf": math.inf, "nan": math.nan,
}


def bound(v, default):
    return default if v is None else v


def solve(p):
    xs = [ca.SX.sym(name) for name in p["vars"]]
    env = dict(NAMESPACE)
    env.update(zip(p["vars"], xs))
    f = eval(p["f"], {"__builtins__": {}}, env)
    g = [eval(e, {"__builtins__": {}}, env) for e in p["g"]]
    nlp = {"x": ca.vertcat(*xs), "f": f, "g": ca.vertcat(*g) if g else ca.SX(0, 1)}
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
    solver = ca.nlpsol("s", "ipopt", nlp, opts)
    t = time.perf_counter()
    r = solver(
        x0=p["x0"],
        lbx=[bound(v, -math.inf) for v in p["x_l"]],
        ubx=[bound(v, math.inf) for v in p["x_u"]],
        lbg=[bound(v, -math.inf) for v in p["g_l"]],
        ubg=[bound(v, math.inf) for v in p["g_u"]],
    )
    wall = time.perf_counter() - t
    st = solver.stats()
    iters = int(st["iter_count"])
    return {
        "iterations": iters,
        "status": st["return_status"],
        "objective": float(r["f"]),
        "x": [float(v) for v in ca.vertsplit(r["x"])],
        "time_s": wall,
        "time_per_iteration_s": wall / max(iters, 1),
    }


def main():
    with open(PROBLEMS) as fh:
        problems = json.load(fh)
    out = {"ipopt": "CasADi " + ca.__version__ + " bundled Ipopt, default options", "problems": {}}
    for p in problems:
        res = solve(p)
        out["problems"][p["name"]] = res
        err = abs(res["objective"] - p["f_star"]) / max(1.0, abs(p["f_star"]))
        print(f'{p["name"]}: {res["status"]:<28} it={res["iterations"]:4d} '
              f'f={res["objective"]:.8e} f*={p["f_star"]:.8e} err={err:.1e}', file=sys.stderr)
    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1, sort_keys=True)
        fh.write("\n")


if __name__ == "__main__":
    main()
