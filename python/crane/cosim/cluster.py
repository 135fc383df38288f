"""Runs many independent closed-loop cases on Dask: a LocalCluster with one
worker process per core, or a running cluster given by its scheduler's
address, so a study scales out unchanged.

    map_cases(fn, cases, workers=None, scheduler=None, progress=False) -> list

fn(*case) for each case (a tuple of plain arguments), the results in the
order of the cases. fn must be importable by the workers (a module-level
function of the installed package or of a test module on the path).
"""
from __future__ import annotations

import os
import sys
import time


def map_cases(fn, cases, workers: int | None = None, scheduler: str | None = None, progress: bool = False,
              label: str = "cases") -> list:
    from crane._extras import need

    need("dask.distributed")
    from dask.distributed import Client, LocalCluster, as_completed

    cases = [tuple(c) for c in cases]
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        n = min(workers or os.cpu_count() or 1, max(1, len(cases)))
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        t0 = time.perf_counter()
        futures = {client.submit(fn, *c, pure=False): i for i, c in enumerate(cases)}
        out = [None] * len(cases)
        for done, fut in enumerate(as_completed(futures), 1):
            out[futures[fut]] = fut.result()
            if progress and (done % max(1, len(cases) // 10) == 0 or done == len(cases)):
                print(f"  {done}/{len(cases)} {label} ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return out
