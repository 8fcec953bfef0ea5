"""ocp: optimal control in Rust, from Python.

Build an optimal control problem with the same names as the Rust builder, solve it with the
Chebyshev-Gauss-Lobatto pseudospectral (or trapezoidal, Hermite-Simpson) transcription and
ocp's interior-point solver, verified between the knots; re-solve it after changing a fixed
parameter without deriving anything again; solve AMPL ``.nl`` files; run parameter sweeps on
local processes or a dask.distributed cluster.

>>> import ocp
>>> p = ocp.Problem("double_integrator")
>>> x, v = p.states(["x", "v"])
>>> u = p.control("u")
>>> tf = p.free_final_time(0.1, 10.0, guess=2.0)
>>> p.ode(x, v); p.ode(v, u)
>>> p.bounds(u, -1.0, 1.0)
>>> p.initial(x=0.0, v=0.0); p.final(x=1.0, v=0.0)
>>> p.minimize(tf)
>>> round(p.solve(knots=20).tf, 2)
2.0

Errors of the Rust library (an invalid model, options, file, a failed transcription) raise
:class:`OcpError` with its message; wrong argument types raise ``TypeError``. Solves release
the GIL.
"""

from ._ocp import (
    Expr,
    OcpError,
    Prepared,
    Problem,
    Solution,
    __version__,
    acos,
    asin,
    atan,
    atan2,
    cos,
    cosh,
    exp,
    fabs,
    fmax,
    fmin,
    load,
    loads,
    log,
    pow,
    sign,
    sin,
    sinh,
    solve_nl,
    sqrt,
    square,
    tan,
    tanh,
)
from ._sweep import sweep
from . import examples, thesis

__all__ = [
    "Expr",
    "OcpError",
    "Prepared",
    "Problem",
    "Solution",
    "__version__",
    "acos",
    "asin",
    "atan",
    "atan2",
    "cos",
    "cosh",
    "examples",
    "exp",
    "fabs",
    "fmax",
    "fmin",
    "load",
    "loads",
    "log",
    "pow",
    "sign",
    "sin",
    "sinh",
    "solve_nl",
    "sqrt",
    "square",
    "sweep",
    "tan",
    "tanh",
    "thesis",
]
