"""Benchmark: wall time of the 3-D verification of the shipped design (``sailopt verify``: a
settled steady run per bin, the NTM and EOG runs; compiled simulator, Dask workers) and its
growth with the number of bins (steady runs only)."""

from __future__ import annotations

import time
from pathlib import Path

from ..studies.points import Execution
from ..studies.verification import verify
from .periodic import fitted_exponent


def bench_verification(result_dir: Path, workers: int | None = 2, quick: bool = False,
                       bin_counts=(3, 6, 12, 23)) -> dict:
    """Wall time (s) of the whole verification of ``result_dir`` on ``workers`` Dask workers
    (None: serial), and of its steady runs alone on the first n bins (serial, compiled, the
    simulator built once per process) for each n of ``bin_counts``."""
    ex = Execution(quiet=True, workers=workers)
    t0 = time.perf_counter()
    rep = verify(result_dir, quick=quick, execution=ex)
    total = time.perf_counter() - t0
    rows = []
    n_bins = len(rep.bin_speeds_m_s)
    for n in [c for c in bin_counts if c <= n_bins]:
        t1 = time.perf_counter()
        verify(result_dir, quick=True, bins=list(range(n)))
        rows.append({"bins": n, "wall_s": time.perf_counter() - t1})
    return {"wall_s": total, "workers": workers, "holds": rep.holds, "bins": n_bins,
            "records": len(rep.records), "steady_by_bins": rows,
            "steady_time_exponent": fitted_exponent([r["bins"] for r in rows],
                                                    [r["wall_s"] for r in rows])
            if len(rows) >= 2 else None}
