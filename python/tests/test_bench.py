"""The overhead of a prepared re-solve from Python against the same re-solve in Rust."""

import importlib.util
from pathlib import Path


def test_python_resolve_within_ten_percent_of_rust():
    path = Path(__file__).resolve().parents[1] / "bench" / "resolve.py"
    spec = importlib.util.spec_from_file_location("resolve_bench", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    cpu_py, cpu_rust, _, _ = bench.compare(rounds=3)
    assert cpu_py <= 1.10 * cpu_rust, f"Python {cpu_py * 1e3:.1f} ms against Rust {cpu_rust * 1e3:.1f} ms of CPU"
