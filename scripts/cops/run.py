#!/usr/bin/env python3
"""COPS benchmark: ocp-nlp against Ipopt on the same .nl files, in one run.

For every model of models.py at its three sizes: Pyomo writes NAME_SIZE.nl into a temporary
directory (not kept), then Ipopt (CasADi's bundled Ipopt via NlpBuilder.import_nl, default
options) and `target/release/ocp-nlp` (default options) solve it, each in its own child
process, whose peak resident memory comes from os.wait4. Prints a table and writes it as
Markdown (default scripts/cops/RESULTS.md).

Run from the repository root after `cargo build --release -p ocp-nlp --bin ocp-nlp` (or set
OCP_NLP to another ocp-nlp binary):
    python3 scripts/cops/run.py [--only camshape,rocket] [--sizes 0,1,2] [--out FILE]
                                [--logs DIR] [--ours-only] [--opts "key=value ..."]
--logs DIR keeps both solvers' iteration logs (print level 5) as DIR/NAME_SIZE.{ipopt,ours}.log.
Solve times: the wall clock of the Ipopt solver call and ocp-nlp's solve clock (the .nl reading and derivative
setup excluded on both sides). Ipopt's peak RSS includes the Python interpreter and CasADi.
Needs pyomo, casadi, numpy.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OURS = os.environ.get("OCP_NLP", os.path.join(ROOT, "target", "release", "ocp-nlp"))
TIMEOUT_S = 900


def vm_hwm_mb(pid="self"):
    """Peak resident memory (VmHWM) of a live process in MB, NaN if unreadable (e.g. exited)."""
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except (OSError, ValueError):
        pass
    return math.nan


def popen_rss(cmd, log_path=None):
    """Runs cmd: (returncode, stdout, peak RSS MB, wall s). The peak is the child's VmHWM, read
    every 2 ms while it runs (it is a high-water mark, so only growth in the last 2 ms is
    missed); wait4's ru_maxrss is no use here, as Linux carries the parent's RSS at the fork
    over the exec (a child of a 300 MB Python reports at least 300 MB). ru_maxrss only where no
    sample was taken."""
    t = time.perf_counter()
    err = open(log_path, "w") if log_path else open(os.devnull, "w")
    out_f = tempfile.TemporaryFile(mode="w+")
    p = subprocess.Popen(cmd, stdout=out_f, stderr=err, text=True)
    deadline = time.time() + TIMEOUT_S
    hwm = math.nan
    while True:
        h = vm_hwm_mb(p.pid)
        if math.isfinite(h):
            hwm = h if not math.isfinite(hwm) else max(hwm, h)
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        if time.time() > deadline:
            p.kill()
            pid, status, ru = os.wait4(p.pid, 0)
            status = None
            break
        time.sleep(0.002)
    p.returncode = "timeout" if status is None else os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t
    err.close()
    out_f.seek(0)
    out = out_f.read()
    out_f.close()
    return p.returncode, out, hwm if math.isfinite(hwm) else ru.ru_maxrss / 1024, wall


def ipopt_child(nl, log, sense):
    """In the child process: solve nl with CasADi's Ipopt, print one JSON line. CasADi
    minimises the negated objective of a maximisation: `sense` -1 maps it back."""
    import casadi as ca

    b = ca.NlpBuilder()
    b.import_nl(nl)
    nlp = {"x": ca.vertcat(*b.x), "f": b.f, "g": ca.vertcat(*b.g)}
    opts = {"ipopt.print_level": 5 if log else 0, "print_time": False, "ipopt.sb": "yes"}
    if log:
        opts["ipopt.output_file"] = log
        opts["ipopt.file_print_level"] = 5
        opts["ipopt.print_level"] = 0
    s = ca.nlpsol("s", "ipopt", nlp, opts)
    base = vm_hwm_mb()  # not getrusage: that counts the parent's RSS at the fork
    t = time.perf_counter()
    r = s(x0=b.x_init, lbx=b.x_lb, ubx=b.x_ub, lbg=b.g_lb, ubg=b.g_ub)
    wall = time.perf_counter() - t
    st = s.stats()
    print(json.dumps({
        "status": st["return_status"],
        "iterations": int(st["iter_count"]),
        "objective": sense * float(r["f"]),
        "time_s": wall,
        "eval_s": sum(v for k, v in st.items() if k.startswith("t_wall_nlp_")),
        "rss_before_solve_mb": base,
    }))


def run_ipopt(nl, log, sense):
    cmd = [sys.executable, os.path.abspath(__file__), "--ipopt-child", nl, "--sense", str(sense)]
    if log:
        cmd += ["--ipopt-log", log]
    rc, out, rss, wall = popen_rss(cmd)
    try:
        r = json.loads(out.strip().splitlines()[-1])
    except (ValueError, IndexError):
        what = f"no result within {TIMEOUT_S} s" if rc == "timeout" else f"crashed rc={rc}"
        r = {"status": what, "iterations": -1, "objective": math.nan, "time_s": wall,
             "rss_before_solve_mb": math.nan}
    r["rss_mb"] = rss
    r["solved"] = r["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    return r


def run_ours(nl, log, extra):
    js = nl[:-3] + ".ours.json"
    cmd = [OURS, nl, "--json", js] + extra
    if log:
        cmd.append("print_level=5")
    rc, _, rss, wall = popen_rss(cmd, log)
    try:
        with open(js) as fh:
            r = json.load(fh)
        r.pop("x", None)
        r["time_s"] = r.pop("solve_time_s")
    except (OSError, ValueError):
        what = f"no result within {TIMEOUT_S} s" if rc == "timeout" else f"crashed rc={rc}"
        r = {"status": what, "iterations": -1, "objective": math.nan, "time_s": wall}
    r["rss_mb"] = rss
    r["solved"] = r["status"] in ("solved", "solved_to_acceptable_level", "Solved",
                                  "SolvedToAcceptableLevel")
    return r


def write_nl(name, size, tmp):
    import pyomo.environ as pe

    from models import MODELS

    m = MODELS[name][0](size)
    path = os.path.join(tmp, f"{name}_{size}.nl")
    m.write(path, format="nl", io_options={"symbolic_solver_labels": False})
    nvars = sum(1 for v in m.component_data_objects(pe.Var) if not v.fixed)
    obj = next(m.component_data_objects(pe.Objective))
    return path, nvars, (-1 if obj.sense == pe.maximize else 1)


def geo(xs):
    xs = [x for x in xs if x > 0 and math.isfinite(x)]
    return math.exp(sum(map(math.log, xs)) / len(xs)) if xs else math.nan


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="")
    ap.add_argument("--sizes", default="0,1,2")
    ap.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    ap.add_argument("--logs", default="")
    ap.add_argument("--ours-only", action="store_true")
    ap.add_argument("--ipopt-cache", default="", help="JSON file of Ipopt results to reuse/extend")
    ap.add_argument("--opts", default="", help="extra key=value options for ocp-nlp")
    ap.add_argument("--ipopt-child")
    ap.add_argument("--ipopt-log", default="")
    ap.add_argument("--sense", type=int, default=1)
    a = ap.parse_args()
    if a.ipopt_child:
        ipopt_child(a.ipopt_child, a.ipopt_log, a.sense)
        return
    sys.path.insert(0, HERE)
    from models import MODELS

    names = [n for n in a.only.split(",") if n] or list(MODELS)
    sizes = [int(s) for s in a.sizes.split(",")]
    cache = {}
    if a.ipopt_cache and os.path.exists(a.ipopt_cache):
        with open(a.ipopt_cache) as fh:
            cache = json.load(fh)
    if a.logs:
        os.makedirs(a.logs, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            for k in sizes:
                size = MODELS[name][1][k]
                nl, nvars, sense = write_nl(name, size, tmp)
                key = f"{name}_{size}"
                lg = (lambda ext: os.path.join(a.logs, f"{key}.{ext}.log")) if a.logs else (lambda e: "")
                ours = run_ours(nl, lg("ours"), a.opts.split())
                ours["sense"] = sense
                if a.ours_only and key in cache:
                    ip = cache[key]
                elif a.ours_only:
                    ip = None
                else:
                    ip = run_ipopt(nl, lg("ipopt"), sense)
                    cache[key] = ip
                    if a.ipopt_cache:
                        with open(a.ipopt_cache, "w") as fh:
                            json.dump(cache, fh, indent=1)
                rows.append((name, size, nvars, ours, ip))
                print_row(rows[-1])
    if a.ipopt_cache:
        with open(a.ipopt_cache, "w") as fh:
            json.dump(cache, fh, indent=1)
    write_table(rows, a.out, a.opts)


def core(ip):
    """Ipopt's solve time without CasADi's function evaluations (its own linear algebra and
    algorithm); ours always includes our evaluations."""
    return ip["time_s"] - ip.get("eval_s", 0.0)


def fmt_row(r):
    name, size, nvars, o, ip = r
    if ip is None:
        return f"| {name} | {size} | {nvars} | {o['status']} | {o['objective']:.7g} | {o['iterations']} | " \
               f"{o['time_s']:.3f} | - | - | {o['rss_mb']:.0f} | - |"
    rel = abs(o["objective"] - ip["objective"]) / max(1.0, abs(ip["objective"]))
    r1 = o["time_s"] / ip["time_s"] if ip["time_s"] > 0 else math.nan
    r2 = o["time_s"] / core(ip) if core(ip) > 0 else math.nan
    return (f"| {name} | {size} | {nvars} | {o['status']} / {ip['status']} | "
            f"{o['objective']:.7g} / {ip['objective']:.7g} ({rel:.0e}) | {o['iterations']} / {ip['iterations']} | "
            f"{o['time_s']:.3f} / {ip['time_s']:.3f} / {core(ip):.3f} | {r1:.2f} / {r2:.2f} | "
            f"{o['iterations'] / max(ip['iterations'], 1):.2f} | {o['rss_mb']:.0f} / {ip['rss_mb']:.0f} | "
            f"{ip.get('rss_before_solve_mb', math.nan):.0f} |")


def print_row(r):
    print(fmt_row(r), flush=True)


def write_table(rows, out, opts):
    lines = [
        "# COPS 3.0 benchmark: ocp-nlp against Ipopt",
        "",
        "Written by `python3 scripts/cops/run.py` (same run, same .nl files from Pyomo; Ipopt 3.14 "
        "with MUMPS as bundled with CasADi, default options; ocp-nlp default options"
        + (f" plus `{opts}`" if opts else "") + ").",
        "Each cell is ours / Ipopt. Time: ocp-nlp's solve clock / the Ipopt solver call / that call "
        "less CasADi's function evaluations (t_wall_nlp_*; CasADi's SX evaluation of imported .nl "
        "models dominates its wall time), "
        "on a loaded shared machine: compare ratios, not times. Peak RSS of each child process in MB; "
        "Ipopt's includes the Python interpreter and CasADi (last column: its RSS before the solve).",
        "",
        "| problem | size | n | status | objective (rel. diff) | iterations | time s | time ratios | "
        "iter ratio | peak RSS MB | Ipopt RSS before solve |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [fmt_row(r) for r in rows]
    with_ip = [r for r in rows if r[4] is not None]
    # Totals and ratios over the instances both solvers solved.
    both = [r for r in with_ip if r[3]["solved"] and r[4]["solved"]]
    if with_ip:
        it_o = sum(r[3]["iterations"] for r in both)
        it_i = sum(r[4]["iterations"] for r in both)
        solved_o = sum(r[3]["solved"] for r in with_ip)
        solved_i = sum(r[4]["solved"] for r in with_ip)
        lines += ["", f"Solved: ours {solved_o} of {len(with_ip)}, Ipopt {solved_i} of {len(with_ip)}. "
                      f"Total iterations over the {len(both)} instances both solved: ours {it_o}, "
                      f"Ipopt {it_i} (ratio {it_o / max(it_i, 1):.2f})."]
        # Largest size of each problem: geometric mean of the time ratio.
        largest = {}
        for r in both:
            if r[0] not in largest or r[1] > largest[r[0]][1]:
                largest[r[0]] = r
        for label, sel in (("all instances", both), ("largest size of each problem", list(largest.values()))):
            g = geo([r[3]["time_s"] / r[4]["time_s"] for r in sel if r[4]["time_s"] > 0])
            g2 = geo([r[3]["time_s"] / core(r[4]) for r in sel if core(r[4]) > 0])
            lines.append(f"Geometric-mean time ratio (ours / Ipopt call, ours / Ipopt less evaluations), "
                         f"{label}: {g:.2f}, {g2:.2f}.")
        worse = [f"{r[0]}_{r[1]}" for r in both if r[3]["iterations"] > 2 * r[4]["iterations"]]
        lines.append("Instances above 2x Ipopt's iterations: " + (", ".join(worse) or "none") + ".")
        def gap(r):
            """Ours minus Ipopt's objective, relative, positive where ours is worse."""
            d = (r[3]["objective"] - r[4]["objective"]) * r[3].get("sense", 1)
            return d / max(1.0, abs(r[4]["objective"]))

        better = [f"{r[0]}_{r[1]}" for r in both if gap(r) < -1e-6]
        worse_f = [f"{r[0]}_{r[1]}" for r in both if gap(r) > 1e-6]
        lines.append("Ours at a better optimum than Ipopt's (by more than 1e-6, relative): "
                     + (", ".join(better) or "none") + "; at a worse one: "
                     + (", ".join(worse_f) or "none") + ".")
    text = "\n".join(lines) + "\n"
    print(text)
    with open(out, "w") as fh:
        fh.write(text)


if __name__ == "__main__":
    main()
