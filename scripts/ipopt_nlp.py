#!/usr/bin/env python3
"""Peer comparison: solve an NLP exported by ocp (`nlp_export`) with CasADi's bundled Ipopt.

Not part of CI (needs `pip install casadi`; measured with CasADi 3.8.2, Ipopt with MUMPS).

    cargo build --release -p tests --bin nlp_export
    target/release/nlp_export wafer1 --out /tmp/wafer1.json
    python3 scripts/ipopt_nlp.py /tmp/wafer1.json --reps 5 \
        --ours "target/release/nlp_export wafer1 --solve 1"

The file holds the NLP exactly as ocp-nlp sees it (scaled variables, bounds, rows, start
point) as an expression DAG (see `ocp_transcribe::NlpDag`). It is rebuilt as a CasADi SX graph
and solved from the same x0 with Ipopt's defaults except:
  * tol = the NLP tolerance of our solve (in the file),
  * obj_scaling_factor = the objective scaling of our solve, if not 1 (in the file),
  * output only: print_level (0 unless --print-level), sb = yes, print_time = no,
  * anything given with --opt name=value (reported; e.g. --opt mu_init=1e-4).

Per repetition (alternating with our solver when --ours is given, which must print the JSON
of `nlp_export PROBLEM --solve 1`): graph build from the file, nlpsol creation (CasADi's
derivative generation: Jacobian and Lagrangian Hessian, SX), Ipopt solve (wall time of the
call), iterations, status, objective. The best of the repetitions by solve time is reported,
and the optima compared: relative objective difference, max |x_ours - x_ipopt|, and our
optimum evaluated in the CasADi graph (objective and constraint violation there), which
checks once more that both solvers see the same NLP.
"""
import argparse
import json
import math
import shlex
import subprocess
import sys
import time

import casadi as ca
import numpy as np

UNARY = {
    "neg": lambda a: -a,
    "sin": ca.sin,
    "cos": ca.cos,
    "tan": ca.tan,
    "asin": ca.asin,
    "acos": ca.acos,
    "atan": ca.atan,
    "sinh": ca.sinh,
    "cosh": ca.cosh,
    "tanh": ca.tanh,
    "exp": ca.exp,
    "ln": ca.log,
    "sqrt": ca.sqrt,
    "abs": ca.fabs,
    "sign": ca.sign,
}
BINARY = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
    "pow": lambda a, b: a**b,
    "atan2": ca.atan2,
    "min": ca.fmin,
    "max": ca.fmax,
}


def bounds(v, inf):
    return np.array([inf if b is None else b for b in v], dtype=float)


def build(d):
    """The SX graph of the DAG: (x, f, g)."""
    x = ca.SX.sym("x", d["n"])
    xs = ca.vertsplit(x)
    e = []
    for node in d["nodes"]:
        ((op, a),) = node.items()
        if op == "const":
            e.append(ca.SX(a))
        elif op == "var":
            e.append(xs[a])
        elif op in UNARY:
            e.append(UNARY[op](e[a]))
        elif op in BINARY:
            e.append(BINARY[op](e[a[0]], e[a[1]]))
        elif op == "powi":
            e.append(e[a[0]] ** a[1])
        elif op == "select":
            e.append(ca.if_else(e[a[0]] > 0, e[a[1]], e[a[2]]))
        else:
            raise ValueError(f"unknown op {op}")
    f = e[d["f"]]
    g = ca.vertcat(*[e[r] for r in d["g"]]) if d["g"] else ca.SX(0, 1)
    return x, f, g


def parse_value(s):
    for conv in (int, float):
        try:
            return conv(s)
        except ValueError:
            pass
    return s


def ipopt_options(d, args):
    o = {"tol": d["tol"], "print_level": args.print_level, "sb": "yes"}
    if d.get("obj_scaling_factor", 1.0) != 1.0:
        o["obj_scaling_factor"] = d["obj_scaling_factor"]
    for kv in args.opt:
        k, v = kv.split("=", 1)
        o[k] = parse_value(v)
    return o


def solve_ipopt(d, args):
    t = time.perf_counter()
    x, f, g = build(d)
    t_graph = time.perf_counter() - t
    opts = {"ipopt": ipopt_options(d, args), "print_time": False}
    t = time.perf_counter()
    solver = ca.nlpsol("S", "ipopt", {"x": x, "f": f, "g": g}, opts)
    t_create = time.perf_counter() - t
    lbx, ubx = bounds(d["x_l"], -np.inf), bounds(d["x_u"], np.inf)
    lbg, ubg = bounds(d["g_l"], -np.inf), bounds(d["g_u"], np.inf)
    t = time.perf_counter()
    r = solver(x0=d["x0"], lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    t_solve = time.perf_counter() - t
    st = solver.stats()
    return {
        "graph_s": t_graph,
        "create_s": t_create,
        "solve_s": t_solve,
        "iterations": st["iter_count"],
        "status": st["return_status"],
        "objective": float(r["f"]),
        "x": np.array(r["x"]).ravel(),
        "fg": ca.Function("fg", [x], [f, g]),
        "lbg": lbg,
        "ubg": ubg,
        "lbx": lbx,
        "ubx": ubx,
    }


def violation(fg, x, lbx, ubx, lbg, ubg):
    f, g = fg(x)
    g = np.array(g).ravel()
    v = max(
        np.max(np.maximum(lbg - g, 0), initial=0.0),
        np.max(np.maximum(g - ubg, 0), initial=0.0),
        np.max(np.maximum(lbx - x, 0), initial=0.0),
        np.max(np.maximum(x - ubx, 0), initial=0.0),
    )
    return float(f), v


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("file")
    p.add_argument("--reps", type=int, default=5)
    p.add_argument("--ours", help="command printing our solve as JSON (nlp_export P --solve 1)")
    p.add_argument("--print-level", type=int, default=0)
    p.add_argument("--opt", action="append", default=[], help="extra Ipopt option name=value")
    p.add_argument("--json", help="write the summary here")
    args = p.parse_args()
    with open(args.file) as fh:
        d = json.load(fh)
    print(
        f"{d['name']}: n {d['n']}, m {d['m']}, {len(d['nodes'])} nodes; Ipopt options "
        f"{ipopt_options(d, args)}",
        flush=True,
    )
    best_ip, best_ours = None, None
    for rep in range(args.reps):
        if args.ours:
            out = subprocess.run(shlex.split(args.ours), check=True, capture_output=True, text=True)
            o = json.loads(out.stdout)
            if best_ours is None or o["solve_s"] < best_ours["solve_s"]:
                best_ours = o
        r = solve_ipopt(d, args)
        if best_ip is None or r["solve_s"] < best_ip["solve_s"]:
            best_ip = r
        line = (
            f"  rep {rep}: ipopt {r['iterations']} it, {r['status']}, f {r['objective']:.10g}, "
            f"graph {r['graph_s']*1e3:.1f} ms, nlpsol {r['create_s']*1e3:.1f} ms, "
            f"solve {r['solve_s']*1e3:.1f} ms"
        )
        if args.ours:
            line += (
                f" | ours {o['iterations']} it, {o['status']}, f {o['objective']:.10g}, "
                f"setup {o['setup_s']*1e3:.1f} ms, solve {o['solve_s']*1e3:.1f} ms"
            )
        print(line, flush=True)
    r = best_ip
    summary = {
        "problem": d["name"],
        "n": d["n"],
        "m": d["m"],
        "nodes": len(d["nodes"]),
        "ipopt_options": ipopt_options(d, args),
        "ipopt": {k: r[k] for k in ("graph_s", "create_s", "solve_s", "iterations", "status", "objective")},
    }
    f_ip, v_ip = violation(r["fg"], r["x"], r["lbx"], r["ubx"], r["lbg"], r["ubg"])
    summary["ipopt"]["violation"] = v_ip
    print(
        f"best ipopt: {r['iterations']} it, {r['status']}, f {r['objective']:.12g} (viol {v_ip:.1e}), "
        f"graph {r['graph_s']*1e3:.1f} ms, nlpsol {r['create_s']*1e3:.1f} ms, "
        f"solve {r['solve_s']*1e3:.1f} ms, total {(r['graph_s']+r['create_s']+r['solve_s'])*1e3:.1f} ms"
    )
    if best_ours:
        o = best_ours
        xo = np.array(o["x"])
        f_o, v_o = violation(r["fg"], xo, r["lbx"], r["ubx"], r["lbg"], r["ubg"])
        rel = abs(o["objective"] - r["objective"]) / max(abs(r["objective"]), 1e-300)
        dx = float(np.max(np.abs(xo - r["x"]))) if len(xo) == len(r["x"]) else math.nan
        summary["ours"] = {k: o[k] for k in o if k != "x"}
        summary["ours"]["f_in_casadi"] = f_o
        summary["ours"]["violation_in_casadi"] = v_o
        summary["objective_rel_diff"] = rel
        summary["max_abs_x_diff"] = dx
        print(
            f"best ours:  {o['iterations']} it, {o['status']}, f {o['objective']:.12g} "
            f"(in CasADi: f {f_o:.12g}, viol {v_o:.1e}), setup {o['setup_s']*1e3:.1f} ms, "
            f"solve {o['solve_s']*1e3:.1f} ms, total {(o['setup_s']+o['solve_s'])*1e3:.1f} ms"
        )
        print(f"objective rel. diff {rel:.2e}, max |x_ours - x_ipopt| {dx:.2e}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(summary, fh, indent=1)


if __name__ == "__main__":
    sys.exit(main())
