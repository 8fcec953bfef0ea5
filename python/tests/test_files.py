"""Problem files and AMPL .nl files."""

import numpy as np
import pytest

import ocp


def test_load_bryson_denham(root):
    p = ocp.load(root / "examples/problems/bryson_denham.toml")
    assert p.name == "bryson_denham"
    sol = p.solve(knots=40)
    # J* = 4 / (9 l) = 4 at l = 1/9 (the state constraint active on an arc).
    assert sol.status == "solved"
    assert sol.objective == pytest.approx(4.0, rel=2e-3)
    assert sol.state("x").max() <= 1.0 / 9.0 + 1e-6
    p.initial(x=0.0)  # variables of a loaded file are found by name
    assert isinstance(p.variable("u"), ocp.Expr)


def test_solve_nl_hs071(root):
    r = ocp.solve_nl(root / "ocp-nlp/tests/data/nl/hs071.nl")
    assert r["status"] == "solved"
    assert r["objective"] == pytest.approx(17.0140173, rel=1e-7)
    assert isinstance(r["x"], np.ndarray) and r["x"].shape == (4,)
    assert r["x"] == pytest.approx([1.0, 4.7429994, 3.8211503, 1.3794082], abs=1e-6)
    assert r["iterations"] > 0 and r["n"] == 4 and r["m"] == 2
    capped = ocp.solve_nl(root / "ocp-nlp/tests/data/nl/hs071.nl", max_iter=2)
    assert capped["status"] == "max_iterations"
    with pytest.raises(TypeError, match="unknown option"):
        ocp.solve_nl(root / "ocp-nlp/tests/data/nl/hs071.nl", max_iterations=2)
