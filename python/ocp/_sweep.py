"""Parameter sweeps: one call of a function per item, on local worker processes or on the
workers of a dask.distributed cluster."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Iterable, List, Optional, TypeVar

T = TypeVar("T")
R = TypeVar("R")


def sweep(
    fn: Callable[[T], R],
    items: Iterable[T],
    client: Optional[Any] = None,
    *,
    workers: Optional[int] = None,
) -> List[R]:
    """``[fn(item) for item in items]``, computed in parallel; results in item order.

    ``client=None``: local worker processes (``concurrent.futures.ProcessPoolExecutor``,
    started with ``spawn``, ``workers`` of them, default one per core; ``workers=1`` runs in
    this process). With a ``dask.distributed.Client`` the items go to its cluster's workers:
    ``Client(LocalCluster(n_workers=2, processes=True))`` on this machine, or
    ``Client("tcp://scheduler:8786")`` for a real cluster whose workers have ``ocp``
    installed (``pip install ./python`` on each, the same version).

    ``fn`` and the items cross process boundaries, so they must pickle: a function defined at
    module level of an importable module (or a ``functools.partial`` of one), not a lambda.
    An exception raised by ``fn`` is raised here. Problems and prepared solves do not pickle
    (they hold compiled expression graphs): build them inside ``fn``; a ``Solution`` does.
    """
    items = list(items)
    if client is not None:
        futures = client.map(fn, items, pure=False)
        return list(client.gather(futures))
    if not items:
        return []
    n = workers if workers is not None else (os.cpu_count() or 1)
    if n < 1:
        raise ValueError(f"workers must be at least 1, got {n}")
    n = min(n, len(items))
    if n == 1:
        return [fn(item) for item in items]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=n, mp_context=context) as pool:
        return list(pool.map(fn, items))
