#!/usr/bin/env python3
"""Round trip through Pyomo: solve Pyomo models with the `ocp-nlp` AMPL executable.

Pyomo writes the model to an .nl file, runs `ocp-nlp STUB.nl -AMPL key=value ...` (the
options also in the environment variable `ocp-nlp_options`), and reads STUB.sol back: the
termination condition, the primal values into the model's variables, the duals into
`model.dual`.

Usage (from the repository root; not run by CI):
    cargo build --release -p ocp-nlp --bin ocp-nlp
    pip install pyomo
    python3 scripts/pyomo_roundtrip.py [path/to/ocp-nlp]

Checks HS71 against its published optimum f* = 17.0140173 at x* = (1, 4.7430, 3.8211, 1.3794)
and the multipliers Ipopt reports for it (lambda = (-0.55229, 0.16147) in Ipopt's convention
L = f + lambda'g, i.e. AMPL duals (0.55229, -0.16147)), the same model as a maximisation, and a
model with Pyomo Expressions (defined variables) solved with the SQP solver.
"""
import math
import os
import sys

import pyomo.environ as pe

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "ocp-nlp")


def hs071(sense=pe.minimize):
    m = pe.ConcreteModel()
    x0 = [1, 5, 5, 1]
    m.x = pe.Var(range(4), bounds=(1, 5), initialize=lambda m, i: x0[i])
    x = m.x
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]
    m.obj = pe.Objective(expr=f if sense == pe.minimize else -f, sense=sense)
    m.c1 = pe.Constraint(expr=x[0] * x[1] * x[2] * x[3] >= 25)
    m.c2 = pe.Constraint(expr=sum(x[i] ** 2 for i in range(4)) == 40)
    m.dual = pe.Suffix(direction=pe.Suffix.IMPORT)
    return m


def rosen_expr(n=20):
    m = pe.ConcreteModel()
    m.x = pe.Var(range(n), initialize=lambda m, i: (i + 1) / (n + 1))
    m.e = pe.Expression(range(n - 1), rule=lambda m, i: m.x[i + 1] - m.x[i] ** 2)
    m.obj = pe.Objective(expr=sum(100 * m.e[i] ** 2 + (1 - m.x[i]) ** 2 for i in range(n - 1)))
    return m


def solve(m, **options):
    opt = pe.SolverFactory("asl:ocp-nlp", executable=BIN)
    for k, v in options.items():
        opt.options[k] = v
    res = opt.solve(m, tee=False, load_solutions=True)
    return res


def report(title, m, res):
    tc = res.solver.termination_condition
    print(f"{title}: termination={tc}, objective={pe.value(m.obj):.10f}")
    print("   x =", [round(pe.value(v), 6) for v in m.x.values()][:8])
    return tc


def main():
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} not found: cargo build --release -p ocp-nlp --bin ocp-nlp")
    ok = True

    m = hs071()
    res = solve(m, tol=1e-9)
    tc = report("HS71 (min, ipm)", m, res)
    duals = [m.dual[m.c1], m.dual[m.c2]]
    print("   duals (AMPL convention) =", [round(d, 6) for d in duals])
    xs = [1.0, 4.74299963, 3.82114998, 1.37940829]
    ok &= str(tc) == "optimal" and abs(pe.value(m.obj) - 17.0140173) < 1e-6
    ok &= all(abs(pe.value(m.x[i]) - xs[i]) < 1e-6 for i in range(4))
    ok &= abs(duals[0] - 0.55229366) < 1e-6 and abs(duals[1] + 0.16146856) < 1e-6

    m = hs071(pe.maximize)
    res = solve(m, tol=1e-9)
    tc = report("HS71 as max of -f (ipm)", m, res)
    duals = [m.dual[m.c1], m.dual[m.c2]]
    print("   duals (AMPL convention) =", [round(d, 6) for d in duals])
    ok &= str(tc) == "optimal" and abs(pe.value(m.obj) + 17.0140173) < 1e-6
    ok &= abs(duals[0] + 0.55229366) < 1e-6 and abs(duals[1] - 0.16146856) < 1e-6

    m = rosen_expr()
    # Pyomo drops an option named `solver`; `algorithm` reaches ocp-nlp.
    res = solve(m, algorithm="sqp")
    tc = report("Rosenbrock chain with Expressions (sqp)", m, res)
    ok &= str(tc) == "optimal" and abs(pe.value(m.obj)) < 1e-8

    print("ROUND TRIP", "OK" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
