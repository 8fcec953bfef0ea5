"""Solves release the GIL: another Python thread keeps running during a solve."""

import threading
import time

import ocp


def test_python_threads_run_during_a_solve():
    done = {}

    def solve():
        p = ocp.examples.dubins_car()  # built on the thread that solves it
        t = time.perf_counter()
        done["sol"] = p.solve(knots=40)
        done["wall"] = time.perf_counter() - t

    worker = threading.Thread(target=solve)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    assert done["sol"].status == "solved"
    gaps = [b - a for a, b in zip(ticks, ticks[1:])]
    # With the GIL held the main thread would stall for the whole solve.
    assert len(ticks) > 10
    assert max(gaps) < 0.5 * done["wall"], (max(gaps), done["wall"])
