"""A prepared re-solve from Python against the same re-solve in Rust, in one process.

The README's Dubins car at 30 CGL points, refined: prepared and solved once at 1 m/s, then
re-solved with the speed alternating 2 and 1 m/s, each `set_parameter` + `solve` timed from
Python and, in the same round, by the same loop in Rust (`ocp._ocp._rust_dubins_resolves`).
Times are the calling thread's CPU time (`time.thread_time()`, the Rust side reads the same
clock), summed over a round's re-solves; the best round of each side and their ratio are
printed (the least noisy figures on a loaded machine), with the wall-clock ratio beside them.

    python python/bench/resolve.py [ROUNDS]
"""

from __future__ import annotations

import sys
import time

import ocp

SPEEDS = [2.0, 1.0] * 5
KNOTS = 30


def python_resolves(knots: int = KNOTS):
    """CPU and wall time (s) of each re-solve of SPEEDS from Python, and the final times."""
    s = ocp.examples.dubins_car().prepare(knots=knots)
    s.solve()
    cpu, wall, tfs = [], [], []
    for v in SPEEDS:
        c, t = time.thread_time(), time.perf_counter()
        s.set_parameter("speed", v)
        sol = s.solve()
        wall.append(time.perf_counter() - t)
        cpu.append(time.thread_time() - c)
        tfs.append(sol.tf)
    return cpu, wall, tfs


def compare(rounds: int = 5):
    """Best round (summed re-solves) from Python and from Rust: (cpu_py, cpu_rust, wall_py,
    wall_rust), seconds."""
    best = [float("inf")] * 4
    for _ in range(rounds):
        pc, pw, ptf = python_resolves()
        rc, rw, rtf = ocp._ocp._rust_dubins_resolves(KNOTS, SPEEDS)
        if ptf != rtf:
            raise AssertionError(f"the two loops solved different problems: {ptf} vs {rtf}")
        for i, v in enumerate([sum(pc), sum(rc), sum(pw), sum(rw)]):
            best[i] = min(best[i], v)
    return tuple(best)


if __name__ == "__main__":
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    cp, cr, wp, wr = compare(rounds)
    n = len(SPEEDS)
    print(
        f"prepared re-solve (Dubins car, {KNOTS} points, refined), best of {rounds} rounds of {n}: "
        f"CPU Python {1e3 * cp / n:.2f} ms, Rust {1e3 * cr / n:.2f} ms, ratio {cp / cr:.3f}; "
        f"wall Python {1e3 * wp / n:.2f} ms, Rust {1e3 * wr / n:.2f} ms, ratio {wp / wr:.3f}"
    )
