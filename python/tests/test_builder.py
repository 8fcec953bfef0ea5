"""The builder against known optima, and the shapes of what a Solution returns."""

import json
import pickle

import numpy as np
import pytest

import ocp

# The README's Dubins car (|kappa| <= 1 /m around the unit disc): the Rust example's optima.
DUBINS_1 = 6.35211
DUBINS_2 = 3.17605


def test_dubins_car_as_a_new_user_writes_it():
    p = ocp.Problem("dubins_car")
    x, y, heading = p.states(["x", "y", "heading"])
    kappa = p.control("kappa")
    speed = p.fixed_parameter("speed", 1.0)
    tf = p.free_final_time(0.1, 30.0, guess=8.0)
    p.ode(x, speed * ocp.cos(heading))
    p.ode(y, speed * ocp.sin(heading))
    p.ode(heading, speed * kappa)
    p.bounds(kappa, -1, 1)
    p.initial(x=-3.0, y=0.0, heading=0.0)
    p.final(x=3.0, y=0.0, heading=0.0)
    p.path(x**2 + y**2, lower=1.0, name="clear of the disc")
    p.guess(y, via=[(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)])
    p.minimize(tf)
    p.minimize_integral(0.0 * kappa**2)  # a zero running cost: same optimum

    car = p.prepare(knots=30, refine=True)
    slow = car.solve()
    car.set_parameter("speed", 2.0)
    fast = car.solve()
    assert slow.status == "solved" and fast.status == "solved"
    assert slow.verified and fast.verified
    assert slow.tf == pytest.approx(DUBINS_1, abs=1e-5)
    assert fast.tf == pytest.approx(DUBINS_2, abs=1e-5)
    # Nothing is derived again for the re-solve, and the warm start saves iterations.
    assert fast.timings["derivatives_s"] == 0.0
    assert fast.iterations < slow.iterations
    assert car.parameters == {"speed": 2.0}


def test_solve_matches_the_rust_reference_in_the_same_process():
    _, _, tfs = ocp._ocp._rust_dubins_resolves(30, [1.0, 2.0])
    p = ocp.examples.dubins_car()
    s = p.prepare(knots=30)
    s.solve()
    ours = []
    for v in [1.0, 2.0]:
        s.set_parameter("speed", v)
        ours.append(s.solve().tf)
    assert ours == pytest.approx(tfs, rel=1e-12)


def test_double_integrator_bang_bang_time_and_endpoint_cost():
    p = ocp.Problem("double_integrator")
    x, v = p.states(["x", "v"])
    u = p.control("u")
    reach = p.fixed_parameter("reach", 1.0)
    tf = p.free_final_time(0.1, 10.0, guess=2.0)
    p.ode(x, v)
    p.ode(v, u)
    p.bounds(u, -1.0, 1.0)
    p.initial(x=0.0, v=0.0)
    p.final(v=0.0)
    p.boundary(p.final_value(x) - reach, 0.0, 0.0)
    p.minimize(tf)
    sol = p.solve(knots=20, refine=False)
    assert sol.tf == pytest.approx(2.0, abs=0.02)  # tf = 2 sqrt(reach)
    assert sol.value("x", 0.5 * sol.tf) == pytest.approx(0.5, abs=1e-2)
    s = p.prepare(knots=20, refine=False)
    s.set_parameter("reach", 4.0)
    assert s.solve().tf == pytest.approx(4.0, abs=0.04)


def test_lagrange_cost_der_and_point_constraint():
    # min int u^2 from x = 0 to x = 1 in 1 s, x'' = u: u = 6 - 12 t, J = 12.
    p = ocp.Problem("rest_to_rest")
    x, v = p.states(["x", "v"])
    u = p.control("u")
    p.fixed_final_time(1.0)
    p.ode(x, v)
    p.ode(v, u)
    p.initial(x=0.0, v=0.0)
    p.final(x=1.0, v=0.0)
    p.minimize_integral(u * u)
    sol = p.solve(knots=12)
    assert sol.objective == pytest.approx(12.0, rel=1e-6)
    assert sol.control("u") == pytest.approx(6.0 - 12.0 * sol.t, abs=1e-6)
    # A waypoint at mid-horizon is met there, and the jerk variable der(u) exists.
    p.point(0.5, x, lower=0.6, name="ahead at half time")
    jerk = p.der(u)
    p.bounds(jerk, -100.0, 100.0)
    sol2 = p.solve(knots=12)
    assert sol2.value("x", 0.5) == pytest.approx(0.6, abs=1e-6)
    assert sol2.objective > 12.0


def test_numpy_shapes_and_interpolation():
    sol = ocp.examples.dubins_car().solve(knots=25, refine=False)
    n = len(sol.t)
    assert n == 25
    assert isinstance(sol.t, np.ndarray) and sol.t.shape == (n,)
    for name in ["x", "y", "heading"]:
        assert sol.state(name).shape == (n,)
    assert sol.control("kappa").shape == (n,)
    assert sol.t[0] == 0.0 and sol.t[-1] == pytest.approx(sol.tf)
    dense = np.linspace(0.0, sol.tf, 101)
    xs = sol.value("x", dense)
    assert isinstance(xs, np.ndarray) and xs.shape == (101,)
    assert isinstance(sol.value("x", 1.0), float)
    # The interpolant passes through the knot values.
    assert sol.value("y", sol.t) == pytest.approx(sol.state("y"), abs=1e-9)
    assert sol.value("x", [0.0, sol.tf]) == pytest.approx([-3.0, 3.0], abs=1e-6)
    assert set(sol.timings) == {"build_s", "derivatives_s", "solve_s", "total_s"}
    assert sol.state_names == ["x", "y", "heading"] and sol.control_names == ["kappa"]
    assert sol.parameters == {}  # only optimised parameters


def test_solution_json_and_pickle_round_trip():
    sol = ocp.examples.dubins_car(2.0).solve(knots=20, refine=False)
    data = json.loads(sol.to_json())
    assert data["tf"] == pytest.approx(sol.tf)
    back = pickle.loads(pickle.dumps(sol))
    assert back.tf == sol.tf and back.status == sol.status and back.verified == sol.verified
    assert np.array_equal(back.state("x"), sol.state("x"))


def test_expression_operators_and_functions():
    p = ocp.Problem("ops")
    x = p.state("x")
    assert str(2 * x) == str(x * 2.0)
    assert isinstance(np.float64(2.0) * x, ocp.Expr)
    assert isinstance(1 - x, ocp.Expr) and isinstance(1 / x, ocp.Expr) and isinstance(2**x, ocp.Expr)
    assert x == x and x != x + 1 and hash(x) == hash(p.variable("x"))
    for f in [ocp.sin, ocp.cos, ocp.tan, ocp.exp, ocp.log, ocp.sqrt, ocp.tanh, ocp.fabs]:
        assert isinstance(f(x), ocp.Expr)
    assert ocp.sin(0.5) == pytest.approx(np.sin(0.5))
    assert ocp.atan2(1.0, 1.0) == pytest.approx(np.pi / 4)
    assert isinstance(ocp.atan2(x, 1.0), ocp.Expr)
    assert float(ocp.Expr.constant(2.5)) == 2.5
