"""Benchmark: the same sweep on the local backend and on a Dask LocalCluster (``axislab sweep --dask
local``), in one run.

The sweep is a δ_static × allowance grid (0-80 BLU × 0.3-1.5) of the velocity-spline criterion
(Seethaler 1993, eq 3.15) on the 500 RPM corner (examples/ubc-corner-500rpm.toml, two axes), each run
ending at the traverse (settle_time 0, as benches/bench_batch.py), in chunks of ``--chunk`` points.
Printed:

  * the local backend's wall time (every core in each batch) and the Dask backend's (``--workers``
    processes of one thread, each chunk's batch on one core), without and with the cluster's start, and
    their ratio, and the CPU time this process (the client and the LocalCluster's scheduler) took
    meanwhile, on the same cores as the workers;
  * the cost of one chunk on one core (the best of three);
  * the scheduler's overhead per task: the wall time per task of ``--tasks`` empty tasks on the same
    cluster (the scheduler's throughput, which bounds how many workers it can keep busy);
  * the workers at which the scheduler would saturate with chunks of this size: chunk cost / overhead.

    python benches/bench_sweep_dask.py                   # 10^5 points (about a minute on 2 cores)
    python benches/bench_sweep_dask.py --points 20000    # smaller

Aim (issue 14): the Dask backend within 1.3x of the local one on 10^5 points. The machine is shared:
the load average is printed beside the numbers. Both backends' rows are checked equal, bit for bit.
"""

import argparse
import copy
import logging
import os
import pathlib
import time

import numpy as np

from axislab.contour import sweep as sweep_mod
from axislab.contour.sweep_dask import DaskChunks, cores
from axislab.scenario import load
from timing import best_of  # benches/timing.py: the shared timing helper

ROOT = pathlib.Path(__file__).resolve().parents[1]
AIM_RATIO = 1.3


def _noop(i):
    return i


def grid_sizes(n):
    """δ steps × allowance steps = ``n`` exactly: the largest divisor of ``n`` up to sqrt(2 n) for δ."""
    a = max(d for d in range(1, int(np.sqrt(2 * n)) + 1) if n % d == 0)
    return a, n // a


def sweep_scenario(n, chunk):
    d = copy.deepcopy(load(ROOT / "examples" / "ubc-corner-500rpm.toml"))
    d["machine"]["settle_time"] = "0 s"
    a, b = grid_sizes(n)
    d["sweep"] = {"method": "grid", "controllers": ["velocity spline"], "chunk": chunk,
                  "objectives": ["traverse_time", "max_path_error", "rms_path_error", "peak_current"],
                  "parameters": {"controller.delta_static": {"from": "0 BLU", "to": "80 BLU", "steps": a},
                                 "controller.allowance": {"from": 0.3, "to": 1.5, "steps": b}}}
    return sweep_mod.parse(d, "bench", str(ROOT / "examples")), (a, b)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=10**5, help="points of the sweep (default 10^5)")
    ap.add_argument("--chunk", type=int, default=1024, help="points per chunk (default 1024, sweep.chunk's)")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of the LocalCluster (default 2)")
    ap.add_argument("--tasks", type=int, default=2000, help="empty tasks timed for the scheduler's overhead")
    args = ap.parse_args()
    from distributed import Client, LocalCluster, wait

    sw, (a, b) = sweep_scenario(args.points, args.chunk)
    n_chunks = -(-args.points // args.chunk)
    print(f"sweep of the 500 RPM corner, velocity spline: {a} δ x {b} allowances = {args.points:,} points in "
          f"{n_chunks} chunks of {args.chunk}; {cores()} cores; load average {os.getloadavg()[0]:.2f}")

    t0 = time.perf_counter()
    local = sweep_mod.sweep_report(sw)
    t_local = time.perf_counter() - t0
    print(f"  local backend ({cores()} threads per batch): {t_local:.2f} s ({1e6 * t_local / args.points:.1f} us/point)")

    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    client.wait_for_workers(args.workers)
    t_start = time.perf_counter() - t0
    try:
        ex = DaskChunks(client)
        t0, c0 = time.perf_counter(), time.process_time()
        on_dask = sweep_mod.sweep_report(sw, executor=ex)
        t_dask, c_here = time.perf_counter() - t0, time.process_time() - c0
        ratio = t_dask / t_local
        print(f"  Dask backend ({args.workers} workers x 1 thread): {t_dask:.2f} s, {t_dask + t_start:.2f} s "
              f"with the cluster's start ({t_start:.2f} s)")
        print(f"  CPU of this process (client and the LocalCluster's scheduler) during the Dask sweep: {c_here:.2f} s "
              f"({100 * c_here / (2 * t_dask):.0f} % of two cores' wall time)")
        print(f"  ratio Dask / local: {ratio:.3f} ({(t_dask + t_start) / t_local:.3f} with the start); aim <= "
              f"{AIM_RATIO}: {'met' if ratio <= AIM_RATIO else 'NOT met'}; load average {os.getloadavg()[0]:.2f}")
        lr, dr = local.rows(), on_dask.rows()
        same = all(lr[k].tolist() == dr[k].tolist() if lr[k].dtype == object else
                   np.asarray(lr[k]).tobytes() == np.asarray(dr[k]).tobytes() for k in lr)
        print(f"  rows of the two backends identical bit for bit: {same}")

        # One chunk on one core, as a worker runs it.
        job = sweep_mod.ChunkJob(sw, 1, False)
        prm = sw.spec.parameters
        idx = np.arange(min(args.chunk, args.points))
        from axislab.contour.sampling import points

        cols_all = points([p.spec for p in prm], sw.spec.method, samples=sw.spec.samples, seed=sw.spec.seed)
        cols = {name: col[idx] for p, col in zip(prm, cols_all) for name in p.names}
        t_chunk = best_of(lambda: job(cols), 3)
        print(f"  one chunk of {len(idx)} points on one core: {t_chunk:.3f} s ({1e6 * t_chunk / len(idx):.1f} us/point)")

        # The scheduler's overhead per task: empty tasks, as many as the scheduler can turn round.
        def empties():
            wait(client.map(_noop, range(args.tasks), pure=False))
        t_tasks = best_of(empties, 3)
        per_task = t_tasks / args.tasks
        t_one = best_of(lambda: client.submit(_noop, 0, pure=False).result(), 20)
        print(f"  scheduler overhead: {1e3 * per_task:.2f} ms per task ({args.tasks} empty tasks in {t_tasks:.2f} s); "
              f"one task's round trip {1e3 * t_one:.2f} ms")
        print(f"  the scheduler saturates at about chunk cost / overhead = {t_chunk / per_task:.0f} worker threads "
              f"busy with chunks of {args.chunk} points")
    finally:
        client.close()
        cluster.close()


if __name__ == "__main__":
    main()
