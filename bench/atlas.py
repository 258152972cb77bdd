"""``python -m bench.atlas [COUNT]``: regularity-atlas throughput of the four-point family
(-w, 0, 1/2+w, 1, 1/2+w, 0, -w) on COUNT values of w in [-0.1, 0.3] (default 401), measured in one run:
cells per second per worker serially, with a process pool of 2, and on a Dask LocalCluster of 2 workers
(when dask.distributed is installed); the scaling 1 -> 2 workers; the cache's hit rate when the grid is
refined to 2 COUNT - 1 values (every old value is a new one).  Each run uses a fresh cache folder; the
load average is printed beside the times (the machine is shared)."""

import os
import sys
import tempfile
import time

from subdivstudio import schemes
from subdivstudio.app import atlas

FOUR = "-w, 0, 1/2+w, 1, 1/2+w, 0, -w"


def timed(fam, grid, **kw):
    t = time.perf_counter()
    a = atlas.run(fam, grid, **kw)
    return a, time.perf_counter() - t


def main(count: int = 401) -> None:
    fam = schemes.family(FOUR, offset=-3)
    grid = [atlas.parse_param(f"w=-0.1:0.3:{count}")]
    print(
        f"atlas of the four-point family, {count} cells; load average {os.getloadavg()[0]:.1f} "
        f"on {os.cpu_count()} cores"
    )
    with tempfile.TemporaryDirectory() as tmp:
        serial, t1 = timed(fam, grid, workers=1, cache=False)
        print(f"serial:        {t1:6.1f} s  {count / t1:6.2f} cells/s/worker")
        pool, t2 = timed(fam, grid, workers=2, cache_dir=os.path.join(tmp, "a"))
        print(f"pool of 2:     {t2:6.1f} s  {count / t2 / 2:6.2f} cells/s/worker  scaling 1->2: {t1 / t2:.2f}x")
        same = all(
            (a["lower"], a["upper"], a["label"]) == (b["lower"], b["upper"], b["label"])
            for a, b in zip(serial.cells, pool.cells)
        )
        print(f"pool == serial cell by cell: {same}")
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            print("dask: not installed (pip install 'subdivision-studio[dask]')")
        else:
            with (
                LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
                Client(cluster) as client,
            ):
                d, t3 = timed(fam, grid, scheduler=client, cache=False)
            same = all((a["lower"], a["upper"]) == (b["lower"], b["upper"]) for a, b in zip(serial.cells, d.cells))
            print(f"dask 2 workers:{t3:6.1f} s  {count / t3 / 2:6.2f} cells/s/worker  (== serial: {same})")
        fine = [atlas.parse_param(f"w=-0.1:0.3:{2 * count - 1}")]
        f, t4 = timed(fam, fine, workers=2, cache_dir=os.path.join(tmp, "a"))
        print(
            f"refined to {2 * count - 1} cells: {t4:.1f} s, cache hit rate {f.stats['hit_rate']:.3f} "
            f"({f.stats['cache_hits']} of {f.stats['cells']})"
        )
        again, t5 = timed(fam, fine, workers=2, cache_dir=os.path.join(tmp, "a"))
        print(f"re-run: {t5:.2f} s, hit rate {again.stats['hit_rate']:.3f}")
    print(f"load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 401)
