"""The overhead of a prepared re-solve from Python against the same re-solve in Rust.

The 10% claim is the benchmark's (`python python/bench/resolve.py`, best of 5 rounds); this
test, on a shared CI machine, guards against a gross regression (a copy or a lock per call)
with a looser bound on the calling thread's CPU time.
"""

import importlib.util
from pathlib import Path


def test_python_resolve_costs_about_what_rust_does():
    path = Path(__file__).resolve().parents[1] / "bench" / "resolve.py"
    spec = importlib.util.spec_from_file_location("resolve_bench", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    cpu_py, cpu_rust, _, _ = bench.compare(rounds=3)
    assert cpu_py <= 1.5 * cpu_rust, f"Python {cpu_py * 1e3:.1f} ms against Rust {cpu_rust * 1e3:.1f} ms of CPU"
