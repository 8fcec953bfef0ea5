"""The thesis examples return the dicts of their JSON."""

import pytest

import ocp


def test_wafer_case_2():
    raw = ocp.thesis.wafer(case=2, refine=False)
    assert raw["case"] == 2 and raw["status"] == "Solved"
    assert raw["tf"] < raw["baseline_tf"]
    assert len(raw["times"]) == 20 and len(raw["q"][0]) == 3
    verified = ocp.thesis.wafer(case=2)
    assert verified["status"] == "Solved"
    assert verified["check_points"] > 0 and verified["iterations"] > raw["iterations"]
    assert verified["tf"] == pytest.approx(raw["tf"], rel=0.05)


def test_sixaxis_and_bad_init():
    r = ocp.thesis.sixaxis(knots=12, mu=0.3, init="intuitive", refine=False)
    assert r["status"] == "Solved" and r["mu"] == 0.3 and len(r["q"][0]) == 6
    with pytest.raises(ocp.OcpError, match="naive"):
        ocp.thesis.sixaxis(init="clever")
