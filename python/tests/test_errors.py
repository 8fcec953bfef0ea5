"""Wrong input gives Python exceptions that name the problem."""

import pytest

import ocp


def car():
    return ocp.examples.dubins_car()


def test_unsupported_operands_are_type_errors():
    x = ocp.Problem("p").state("x")
    with pytest.raises(TypeError, match="unsupported operand"):
        x + "1"
    with pytest.raises(TypeError, match="unsupported operand"):
        None - x
    with pytest.raises(TypeError, match="no ordering"):
        x < 1.0
    with pytest.raises(TypeError, match="truth value"):
        bool(x)
    with pytest.raises(TypeError, match=r"ocp.sin\(\) takes an ocp.Expr or a number, not str"):
        ocp.sin("x")
    with pytest.raises(TypeError, match="not a constant"):
        float(x)


def test_model_errors_carry_the_rust_message():
    p = ocp.Problem("wrong")
    x = p.state("x")
    u = p.control("u")
    p.fixed_final_time(1.0)
    p.ode(x, u)
    p.minimize(x)  # a state used directly in a Mayer cost
    with pytest.raises(ocp.OcpError, match=r"final_value"):
        p.solve()
    q = ocp.Problem("no_time")
    y = q.state("y")
    q.ode(y, 1.0)
    with pytest.raises(ocp.OcpError, match="final time"):
        q.check()


def test_option_errors():
    with pytest.raises(TypeError, match=r"unknown option \"tolerence\".*tolerance"):
        car().solve(tolerence=1e-3)
    with pytest.raises(ValueError, match="hermite-simpson"):
        car().solve(method="simpson")
    with pytest.raises(TypeError, match="max_rounds: expected a non-negative integer"):
        car().solve(max_rounds=-1)
    with pytest.raises(ocp.OcpError, match="tolerance"):
        car().solve(tolerance=-1.0)


def test_parameter_and_name_errors():
    s = car().prepare(knots=10, refine=False)
    with pytest.raises(ocp.OcpError, match="fixed parameters are: speed"):
        s.set_parameter("sped", 2.0)
    with pytest.raises(ocp.OcpError, match="speed"):
        s.set_parameter("speed", float("nan"))
    p = car()
    with pytest.raises(KeyError, match="x, y, heading, kappa, speed"):
        p.initial(z=1.0)
    sol = s.solve()
    with pytest.raises(KeyError, match="the states are: x, y, heading"):
        sol.state("kappa")


def test_file_errors(tmp_path):
    with pytest.raises(ocp.OcpError, match="missing.toml"):
        ocp.load(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n[time]\ntf = 1.0\n[[states]]\nname = "x"\n[dynamics]\nx = "y +"\n')
    with pytest.raises(ocp.OcpError, match=r"bad.toml:\d+:\d+"):
        ocp.load(bad)
    with pytest.raises(ocp.OcpError, match="nothing.nl"):
        ocp.solve_nl(tmp_path / "nothing.nl")
