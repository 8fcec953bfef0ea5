"""The examples of Zhao (2018) as the ``thesis`` app runs them; each returns the dict its
``--json`` output holds.

- :func:`wafer`, :func:`sixaxis`, :func:`itee`: one example (Sections 5.4 and 6.3);
- :func:`table53`: the grid of Table 5.3 as a :func:`ocp.sweep` of :func:`table53_cell`;
- :func:`itee_monte_carlo`: the ITEE command's residual vibration over random payload
  frequencies, a sweep of :func:`itee_residuals`.
"""

from __future__ import annotations

import functools
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _ocp
from ._sweep import sweep

_native = _ocp.thesis

#: Knot counts N + 1 of Table 5.3.
TABLE53_KNOTS: Tuple[int, ...] = (8, 10, 11, 12, 14, 15, 16, 18, 19)
#: Jerk weights mu of Table 5.3.
TABLE53_MU: Tuple[float, ...] = (0.0, 0.3, 10.0)
#: Initialisations of Table 5.3.
TABLE53_INITS: Tuple[str, ...] = ("naive", "intuitive")


def wafer(case: int = 2, knots: int = 20, margin: float = 0.0, refine: bool = True) -> Dict[str, Any]:
    """The wafer-handling robot (``thesis wafer``): test case 1 or 2 at ``knots`` CGL
    points, every limit tightened by ``margin``, verified between the knots unless
    ``refine=False``. Keys: status, tf, objective, iterations, times, q, peak,
    baseline_tf, ... (about 40 ms verified)."""
    return _native.wafer(case, knots, margin, refine)


def sixaxis(knots: int = 12, mu: float = 0.3, init: str = "intuitive", refine: bool = True) -> Dict[str, Any]:
    """The 6-axis robot (``thesis sixaxis``): ``knots`` CGL points, jerk weight ``mu``,
    initialisation "naive" or "intuitive" (about 0.1 s verified at 12 knots)."""
    return _native.sixaxis(knots, mu, init, refine)


def itee(knots: int = 15, robust_knots: int = 20, nlp_tol: float = 1e-4) -> Dict[str, Any]:
    """The ITEE vibration suppression (``thesis itee``): nominal problem at ``knots`` points,
    robust variant at ``robust_knots``, simulated beside the input shapers (a few seconds)."""
    return _native.itee(knots, robust_knots, nlp_tol)


def table53_cell(
    knots: int,
    mu: float,
    init: str,
    mu0_rounds: Optional[int] = None,
    mu0_round_iter: Optional[int] = None,
) -> Dict[str, Any]:
    """One cell of Table 5.3: the 6-axis problem solved raw (the thesis's setting) and then
    verified. A failed solve is reported in the cell (``error``), not raised."""
    return _native.table53_cell(knots, mu, init, mu0_rounds, mu0_round_iter)


def _table53_item(item: Tuple[int, float, str], mu0_rounds: Optional[int], mu0_round_iter: Optional[int]) -> Dict[str, Any]:
    knots, mu, init = item
    return table53_cell(knots, mu, init, mu0_rounds, mu0_round_iter)


def table53(
    client: Optional[Any] = None,
    knots: Sequence[int] = TABLE53_KNOTS,
    mus: Sequence[float] = TABLE53_MU,
    inits: Sequence[str] = TABLE53_INITS,
    mu0_rounds: Optional[int] = None,
    mu0_round_iter: Optional[int] = None,
    workers: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """The Table 5.3 grid (knots x mu x init), one :func:`table53_cell` per cell, in table
    order, swept over local processes (``client=None``) or a dask.distributed ``client``.

    One cell costs 0.05-1 s of one core (the mu = 0 cells the most); the whole grid of 54
    cells about 25 s of CPU."""
    cells = [(int(n), float(mu), str(init)) for n in knots for mu in mus for init in inits]
    fn = functools.partial(_table53_item, mu0_rounds=mu0_rounds, mu0_round_iter=mu0_round_iter)
    return sweep(fn, cells, client, workers=workers)


def itee_residuals(ratios: Sequence[float], knots: Optional[int] = None, robust: bool = False) -> List[float]:
    """Residual tip acceleration (m/s^2) after the ITEE-optimal motion (``robust=True``: the
    robust variant's) when the payload's true frequency is ``ratio`` x the model's 2.55 Hz,
    one per ratio. The command is solved once per worker thread (about 0.6 s at N+1 = 15, 3 s
    for the robust one) and then costs one simulation (a few ms) per ratio."""
    return _native.itee_residuals([float(r) for r in ratios], knots, robust)


def _itee_chunk(ratios: List[float], knots: Optional[int], robust: bool) -> List[float]:
    return itee_residuals(ratios, knots, robust)


def itee_monte_carlo(
    samples: int = 64,
    spread: float = 0.2,
    seed: int = 0,
    knots: Optional[int] = None,
    robust: bool = False,
    client: Optional[Any] = None,
    chunk: int = 16,
    workers: Optional[int] = None,
) -> Dict[str, Any]:
    """A robustness Monte-Carlo of the ITEE command: ``samples`` true payload frequencies
    drawn uniformly within ``±spread`` of the model's (seeded), the residual vibration of
    each, swept in chunks of ``chunk`` ratios over local processes or a dask ``client``.
    Returns ratios and residuals (numpy arrays) and their mean, 95th percentile and worst."""
    if samples < 1:
        raise ValueError(f"samples must be at least 1, got {samples}")
    rng = np.random.default_rng(seed)
    ratios = rng.uniform(1.0 - spread, 1.0 + spread, samples)
    chunks = [list(map(float, ratios[i : i + chunk])) for i in range(0, samples, chunk)]
    fn = functools.partial(_itee_chunk, knots=knots, robust=robust)
    residuals = np.array([r for part in sweep(fn, chunks, client, workers=workers) for r in part])
    return {
        "ratios": ratios,
        "residuals": residuals,
        "mean": float(residuals.mean()),
        "p95": float(np.percentile(residuals, 95)),
        "worst": float(residuals.max()),
    }
