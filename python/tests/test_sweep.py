"""Sweeps: serial, local processes and a two-worker dask LocalCluster give identical results."""

import functools

import pytest

import ocp

SPEEDS = [1.0, 1.25, 1.5, 2.0]


def test_local_processes_equal_serial():
    serial = [ocp.examples.dubins_time(v) for v in SPEEDS]
    assert serial[0] == pytest.approx(6.35211, abs=1e-5)
    assert serial[-1] == pytest.approx(3.17605, abs=1e-5)
    assert ocp.sweep(ocp.examples.dubins_time, SPEEDS, workers=2) == serial
    assert ocp.sweep(ocp.examples.dubins_time, [], workers=2) == []


def test_errors_in_a_cell_are_raised():
    with pytest.raises(ocp.OcpError, match="sped"):
        ocp.sweep(functools.partial(_set, "sped"), [1.0, 2.0], workers=2)


def _set(name, value):
    s = ocp.examples.dubins_car().prepare(knots=10, refine=False)
    s.set_parameter(name, value)
    return s.solve().tf


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_equals_serial(client):
    serial = [ocp.examples.dubins_time(v) for v in SPEEDS]
    assert ocp.sweep(ocp.examples.dubins_time, SPEEDS, client=client) == serial
    assert len(client.scheduler_info()["workers"]) == 2


def test_table53_cells_on_the_cluster(client):
    kw = dict(knots=[8, 10], mus=[0.3])
    remote = ocp.thesis.table53(client=client, **kw)
    serial = ocp.thesis.table53(workers=1, **kw)
    key = ["knots", "mu", "init", "status", "tf", "iterations", "verified_tf", "verified_passes_dense"]
    assert [[c[k] for k in key] for c in remote] == [[c[k] for k in key] for c in serial]
    assert [(c["knots"], c["init"]) for c in serial] == [(8, "naive"), (8, "intuitive"), (10, "naive"), (10, "intuitive")]


def test_itee_monte_carlo_on_the_cluster(client):
    remote = ocp.thesis.itee_monte_carlo(samples=6, chunk=3, client=client)
    serial = ocp.thesis.itee_monte_carlo(samples=6, chunk=3, workers=1)
    assert list(remote["residuals"]) == list(serial["residuals"])
    assert remote["ratios"].shape == (6,) and 0.8 <= remote["ratios"].min()
    assert remote["worst"] == max(serial["residuals"]) > 0.0
