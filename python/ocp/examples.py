"""Example problems written with the Python API (also the functions the sweep tests send to
worker processes)."""

from __future__ import annotations

from . import _ocp


def dubins_car(speed: float = 1.0) -> _ocp.Problem:
    """The README's Dubins car: from (-3, 0) to (3, 0), heading 0 at both ends, curvature at
    most 1 /m, around the unit disc at the origin, in minimum time; ``speed`` (m/s) is a fixed
    parameter. Optimum: 6.35211 s at 1 m/s, 3.17605 s at 2 m/s."""
    p = _ocp.Problem("dubins_car")
    x, y, heading = p.states(["x", "y", "heading"])
    kappa = p.control("kappa")
    v = p.fixed_parameter("speed", speed)
    tf = p.free_final_time(0.1, 30.0, guess=8.0)
    p.ode(x, v * _ocp.cos(heading))
    p.ode(y, v * _ocp.sin(heading))
    p.ode(heading, v * kappa)
    p.bounds(kappa, -1.0, 1.0)
    p.initial(x=-3.0, y=0.0, heading=0.0)
    p.final(x=3.0, y=0.0, heading=0.0)
    p.path(x**2 + y**2, lower=1.0, name="clear of the disc")
    p.guess(y, via=[(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)])
    p.minimize(tf)
    return p


def dubins_time(speed: float, knots: int = 30) -> float:
    """The minimum time of :func:`dubins_car` at ``speed`` (a sweep cell: module level, so it
    pickles to worker processes)."""
    return dubins_car(speed).solve(knots=knots).tf
