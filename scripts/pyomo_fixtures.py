#!/usr/bin/env python3
"""Generate the .nl test fixtures of ocp-nlp (ocp-nlp/tests/data/nl/) with Pyomo.

For every model: NAME.nl (Pyomo's text writer), NAME.bin.nl (binary, by nl_text_to_binary.py),
and an entry in expected.json with
  * the published (Hock-Schittkowski) or constructed optimum `f_opt` in the model's own sense,
  * `points`: values computed by Pyomo's own expression evaluation at a few points x (in the
    .nl variable order): the objective `f` and, for every constraint row, `body - bound`
    (the lower bound if finite, else the upper), which is invariant under the constant
    shifting Pyomo's writer applies between body and bounds.

Run from the repository root:  python3 scripts/pyomo_fixtures.py
Needs: pip install pyomo (tested with Pyomo 6.10.1). Not run by CI; the outputs are committed.
"""
import json
import math
import os
import random
import sys

import pyomo.environ as pe

sys.path.insert(0, os.path.dirname(__file__))
from nl_text_to_binary import convert  # noqa: E402

OUT = os.path.join(os.path.dirname(__file__), "..", "ocp-nlp", "tests", "data", "nl")


def hs071():
    m = pe.ConcreteModel()
    x0 = [1, 5, 5, 1]
    m.x = pe.Var(range(4), bounds=(1, 5), initialize=lambda m, i: x0[i])
    x = m.x
    m.obj = pe.Objective(expr=x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    m.c1 = pe.Constraint(expr=x[0] * x[1] * x[2] * x[3] >= 25)
    m.c2 = pe.Constraint(expr=sum(x[i] ** 2 for i in range(4)) == 40)
    return m, 17.0140172891563


def hs071_max():
    """HS71 as a maximisation of the negated objective: f* = -17.014..."""
    m, f = hs071()
    e = m.obj.expr
    m.del_component(m.obj)
    m.obj = pe.Objective(expr=-e, sense=pe.maximize)
    return m, -f


def hs035():
    m = pe.ConcreteModel()
    m.x = pe.Var(range(3), bounds=(0, None), initialize=0.5)
    x = m.x
    m.obj = pe.Objective(
        expr=9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] ** 2 + 2 * x[1] ** 2 + x[2] ** 2
        + 2 * x[0] * x[1] + 2 * x[0] * x[2]
    )
    m.c1 = pe.Constraint(expr=x[0] + x[1] + 2 * x[2] <= 3)
    return m, 1.0 / 9.0


def hs100():
    m = pe.ConcreteModel()
    x0 = [1, 2, 0, 4, 0, 1, 1]
    m.x = pe.Var(range(7), initialize=lambda m, i: x0[i])
    x = m.x
    m.obj = pe.Objective(
        expr=(x[0] - 10) ** 2 + 5 * (x[1] - 12) ** 2 + x[2] ** 4 + 3 * (x[3] - 11) ** 2
        + 10 * x[4] ** 6 + 7 * x[5] ** 2 + x[6] ** 4 - 4 * x[5] * x[6] - 10 * x[5] - 8 * x[6]
    )
    m.c1 = pe.Constraint(expr=127 - 2 * x[0] ** 2 - 3 * x[1] ** 4 - x[2] - 4 * x[3] ** 2 - 5 * x[4] >= 0)
    m.c2 = pe.Constraint(expr=282 - 7 * x[0] - 3 * x[1] - 10 * x[2] ** 2 - x[3] + x[4] >= 0)
    m.c3 = pe.Constraint(expr=196 - 23 * x[0] - x[1] ** 2 - 6 * x[5] ** 2 + 8 * x[6] >= 0)
    m.c4 = pe.Constraint(
        expr=-4 * x[0] ** 2 - x[1] ** 2 + 3 * x[0] * x[1] - 2 * x[2] ** 2 - 5 * x[5] + 11 * x[6] >= 0
    )
    return m, 680.630057374402


def hs106():
    m = pe.ConcreteModel()
    x0 = [5000, 5000, 5000, 200, 350, 150, 225, 425]
    lb = [100, 1000, 1000] + [10] * 5
    ub = [10000] * 3 + [1000] * 5
    m.x = pe.Var(range(8), bounds=lambda m, i: (lb[i], ub[i]), initialize=lambda m, i: x0[i])
    x = m.x
    m.obj = pe.Objective(expr=x[0] + x[1] + x[2])
    m.c1 = pe.Constraint(expr=1 - 0.0025 * (x[3] + x[5]) >= 0)
    m.c2 = pe.Constraint(expr=1 - 0.0025 * (x[4] + x[6] - x[3]) >= 0)
    m.c3 = pe.Constraint(expr=1 - 0.01 * (x[7] - x[4]) >= 0)
    m.c4 = pe.Constraint(expr=x[0] * x[5] - 833.33252 * x[3] - 100 * x[0] + 83333.333 >= 0)
    m.c5 = pe.Constraint(expr=x[1] * x[6] - 1250 * x[4] - x[1] * x[3] + 1250 * x[3] >= 0)
    m.c6 = pe.Constraint(expr=x[2] * x[7] - 1250000 - x[2] * x[4] + 2500 * x[4] >= 0)
    return m, 7049.24802052


def hs113():
    m = pe.ConcreteModel()
    x0 = [2, 3, 5, 5, 1, 2, 7, 3, 6, 10]
    m.x = pe.Var(range(10), initialize=lambda m, i: x0[i])
    x = m.x
    m.obj = pe.Objective(
        expr=x[0] ** 2 + x[1] ** 2 + x[0] * x[1] - 14 * x[0] - 16 * x[1] + (x[2] - 10) ** 2
        + 4 * (x[3] - 5) ** 2 + (x[4] - 3) ** 2 + 2 * (x[5] - 1) ** 2 + 5 * x[6] ** 2
        + 7 * (x[7] - 11) ** 2 + 2 * (x[8] - 10) ** 2 + (x[9] - 7) ** 2 + 45
    )
    m.c1 = pe.Constraint(expr=105 - 4 * x[0] - 5 * x[1] + 3 * x[6] - 9 * x[7] >= 0)
    m.c2 = pe.Constraint(expr=-10 * x[0] + 8 * x[1] + 17 * x[6] - 2 * x[7] >= 0)
    m.c3 = pe.Constraint(expr=8 * x[0] - 2 * x[1] - 5 * x[8] + 2 * x[9] + 12 >= 0)
    m.c4 = pe.Constraint(expr=-3 * (x[0] - 2) ** 2 - 4 * (x[1] - 3) ** 2 - 2 * x[2] ** 2 + 7 * x[3] + 120 >= 0)
    m.c5 = pe.Constraint(expr=-5 * x[0] ** 2 - 8 * x[1] - (x[2] - 6) ** 2 + 2 * x[3] + 40 >= 0)
    m.c6 = pe.Constraint(expr=-0.5 * (x[0] - 8) ** 2 - 2 * (x[1] - 4) ** 2 - 3 * x[4] ** 2 + x[5] + 30 >= 0)
    m.c7 = pe.Constraint(expr=-x[0] ** 2 - 2 * (x[1] - 2) ** 2 + 2 * x[0] * x[1] - 14 * x[4] + 6 * x[5] >= 0)
    m.c8 = pe.Constraint(expr=3 * x[0] - 6 * x[1] - 12 * (x[8] - 8) ** 2 + 7 * x[9] >= 0)
    return m, 24.3062090681


def opcodes():
    """Every opcode Pyomo writes, in a model whose optimum is known by construction:
    f = sum_k (phi_k(x) - phi_k(x*))^2 >= 0 with f(x*) = 0, constraints satisfied at x*."""
    m = pe.ConcreteModel()
    xs = [0.3, 0.6, 1.7, 2.2, 0.45, 1.3]
    m.x = pe.Var(range(6), initialize=lambda m, i: xs[i] + 0.15 * (-1) ** i)
    x = m.x
    m.x[0].setlb(-0.9); m.x[0].setub(0.9)
    m.x[1].setlb(-0.9); m.x[1].setub(0.9)
    m.x[2].setlb(1.1); m.x[2].setub(4.0)
    m.x[3].setlb(0.5); m.x[3].setub(4.0)
    m.x[4].setlb(-0.9); m.x[4].setub(0.9)
    m.x[5].setlb(0.2); m.x[5].setub(3.0)
    phis = [
        pe.exp(x[0]) + pe.log(x[3]),
        pe.log10(x[2]) * pe.sqrt(x[5]),
        pe.sin(x[0]) + pe.cos(x[1]) - pe.tan(x[4]),
        pe.sinh(x[1]) + pe.cosh(x[4]) / pe.tanh(x[5]),
        pe.asin(x[0]) - pe.acos(x[1]) + pe.atan(x[2]),
        pe.asinh(x[3]) + pe.acosh(x[2]) - pe.atanh(x[4]),
        abs(x[4] - 1) + x[5] ** 2.5 + 2 ** x[0] + x[2] ** x[1],
        x[3] / x[5] - (-x[0]) ** 3,
        pe.Expr_if(IF=x[0] <= x[1], THEN=x[0] * x[1], ELSE=x[0] ** 2),
        pe.Expr_if(IF=pe.inequality(1.0, x[3], 3.0), THEN=x[3] ** 3, ELSE=x[3]),
        pe.Expr_if(IF=x[2] == 5.0, THEN=x[2], ELSE=2 * x[2]),
    ]
    m.phis = pe.ConstraintList()
    star = {}
    for i in range(6):
        x[i].value, star[i] = xs[i], x[i].value
    targets = [pe.value(p) for p in phis]
    for i in range(6):
        x[i].value = star[i]
    m.obj = pe.Objective(expr=sum((p - t) ** 2 for p, t in zip(phis, targets)))
    # An active equality and an inactive inequality at x*, both nonlinear.
    g1 = x[0] * x[1] + pe.atan(x[2]) + x[3] * x[4] * x[5]
    g2 = pe.sinh(x[0]) + pe.cosh(x[1]) + pe.tanh(x[2]) - x[3] ** 2
    for i in range(6):
        x[i].value = xs[i]
    v1, v2 = pe.value(g1), pe.value(g2)
    for i in range(6):
        x[i].value = star[i]
    m.c1 = pe.Constraint(expr=g1 == v1)
    m.c2 = pe.Constraint(expr=g2 >= v2 - 1.0)
    m.c3 = pe.Constraint(expr=pe.inequality(-1.0, x[0] + x[1] - x[4], 5.0))
    # Exported suffixes (S segments; the reader skips them): integer on variables, real on
    # constraints.
    m.priority = pe.Suffix(direction=pe.Suffix.EXPORT, datatype=pe.Suffix.INT)
    m.priority[x[0]] = 3
    m.priority[x[4]] = 1
    m.weight = pe.Suffix(direction=pe.Suffix.EXPORT, datatype=pe.Suffix.FLOAT)
    m.weight[m.c1] = 0.5
    return m, 0.0


def rosen_chain(n=2000):
    """The chained Rosenbrock function with one named Expression per term (V segments):
    f = sum 100 e_i^2 + (1 - x_i)^2, e_i = x_{i+1} - x_i^2; f* = 0 at x = 1. Started at
    x_i = (i + 1) / (n + 1) as CUTEst's GENROSE (the alternating -1.2, 1 start of the decoupled
    extended Rosenbrock leads to the chained function's other local minimum, f = 3.98662)."""
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(0, n - 1)
    m.x = pe.Var(m.I, initialize=lambda m, i: (i + 1) / (n + 1), bounds=(-5, 5))
    m.e = pe.Expression(pe.RangeSet(0, n - 2), rule=lambda m, i: m.x[i + 1] - m.x[i] ** 2)
    m.obj = pe.Objective(expr=sum(100 * m.e[i] ** 2 + (1 - m.x[i]) ** 2 for i in range(n - 1)))
    return m, 0.0


def circle_points(k=500):
    """k points projected onto the unit circle: min sum |p_i - a_i|^2 s.t. |p_i|^2 = 1, with
    the squared radius as a named Expression used in the constraint and the objective (a
    penalty that vanishes on the circle). f* = sum (|a_i| - 1)^2."""
    rng = random.Random(7)
    a = [(rng.uniform(-3, 3), rng.uniform(-3, 3)) for _ in range(k)]
    a = [(ax, ay) if math.hypot(ax, ay) > 0.3 else (ax + 1, ay) for ax, ay in a]
    m = pe.ConcreteModel()
    m.I = pe.RangeSet(0, k - 1)
    m.px = pe.Var(m.I, initialize=lambda m, i: 0.5 * a[i][0] + 0.1)
    m.py = pe.Var(m.I, initialize=lambda m, i: 0.5 * a[i][1] - 0.1)
    m.r2 = pe.Expression(m.I, rule=lambda m, i: m.px[i] ** 2 + m.py[i] ** 2)
    m.obj = pe.Objective(
        expr=sum((m.px[i] - a[i][0]) ** 2 + (m.py[i] - a[i][1]) ** 2 + (m.r2[i] - 1) ** 2 for i in m.I)
    )
    m.on = pe.Constraint(m.I, rule=lambda m, i: m.r2[i] == 1)
    return m, sum((math.hypot(ax, ay) - 1) ** 2 for ax, ay in a)


MODELS = {
    "hs071": hs071,
    "hs071_max": hs071_max,
    "hs035": hs035,
    "hs100": hs100,
    "hs106": hs106,
    "hs113": hs113,
    "opcodes": opcodes,
    "rosen_chain": rosen_chain,
    "circle_points": circle_points,
    # A small model with defined variables, for the fuzz test.
    "circle_small": lambda: circle_points(5),
}


def constants_into_bodies(text):
    """The same problem with every constraint's bound constant moved back into its body
    (`body >= b` becomes `body - b >= 0`), the form the problem is usually written in; .nl
    writers move constants the other way. Text .nl only; ranges are left alone."""
    lines = text.split("\n")
    r = next(i for i, l in enumerate(lines) if l.startswith("r"))
    ncons = int(lines[1].split()[1])
    shift = {}
    for k in range(ncons):
        t = lines[r + 1 + k].split("#")[0].split()
        if t[0] in "124":
            shift[k] = float(t[1])
            lines[r + 1 + k] = f"{t[0]} 0"
    out = []
    for l in lines:
        out.append(l)
        if l.startswith("C") and int(l[1:].split()[0]) in shift:
            out[-1:] = [l, "o0", f"n{-shift[int(l[1:].split()[0])]!r}"]
    return "\n".join(out)


def names(path):
    with open(path) as f:
        return [l.strip() for l in f if l.strip()]


def points(m, cols, rows, n_points, rng):
    vars_ = [m.find_component(c) for c in cols]
    cons = [m.find_component(r) for r in rows[:-1]]
    obj = next(m.component_data_objects(pe.Objective, active=True))
    x0 = [v.value if v.value is not None else 0.0 for v in vars_]
    out = []
    for k in range(n_points):
        if k == 0:
            x = list(x0)
        else:
            x = []
            for v, xi in zip(vars_, x0):
                lo = v.lb if v.lb is not None else xi - 1.0
                hi = v.ub if v.ub is not None else xi + 1.0
                t = xi + rng.uniform(-0.3, 0.3) * max(1.0, abs(xi))
                x.append(min(max(t, lo + 1e-3 * (hi - lo)), hi - 1e-3 * (hi - lo)))
        for v, xi in zip(vars_, x):
            v.value = xi
        f = pe.value(obj.expr)
        g = []
        for c in cons:
            b = pe.value(c.body)
            lb, ub = c.lb, c.ub
            g.append(b - (lb if lb is not None else ub))
        out.append({"x": x, "f": f, "g_minus_bound": g})
    for v, xi in zip(vars_, x0):
        v.value = xi
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = random.Random(2024)
    expected = {}
    for name, build in MODELS.items():
        m, f_opt = build()
        base = os.path.join(OUT, name)
        m.write(base + ".nl", format="nl",
                io_options={"symbolic_solver_labels": True, "file_determinism": 30})
        cols, rows = names(base + ".col"), names(base + ".row")
        with open(base + ".nl") as f:
            text = f.read()
        with open(base + ".bin.nl", "wb") as f:
            f.write(convert(text))
        if name == "hs106":
            with open(os.path.join(OUT, "hs106_body_constants.nl"), "w") as f:
                f.write(constants_into_bodies(text))
        obj = next(m.component_data_objects(pe.Objective, active=True))
        expected[name] = {
            "f_opt": f_opt,
            "sense": "max" if obj.sense == pe.maximize else "min",
            "n": len(cols),
            "m": len(rows) - 1,
            "points": points(m, cols, rows, 3, rng),
        }
        for ext in (".col", ".row"):
            os.remove(base + ext)
        print(f"{name}: n={len(cols)} m={len(rows) - 1} f_opt={f_opt}")
    with open(os.path.join(OUT, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1)


if __name__ == "__main__":
    main()
