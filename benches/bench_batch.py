"""Benchmark: many runs of the 500 RPM corner in one call (axislab.contour.batch.run_batch, the core's
batch entry over rayon).

The points are a δ_static × allowance grid (0-80 BLU × 0.3-1.5) of the velocity-spline criterion
(Seethaler 1993, eq 3.15) on examples/ubc-corner-500rpm.toml, two axes. By default the machine ends each
run at the traverse (settle_time = 0, as the thesis's program and benches/bench_contour.py do: 572
slave periods for δ = 10 BLU); ``--settle-time 1`` keeps the scenario's second of settling, four times
the rows. Printed, in one run:

  * the batch's wall time for all the points (threads: every core);
  * the core's own single-run time, ``_core.simulate`` + ``_core.distance_to_polyline`` (what a
    ``Machine.run`` asks of the core for the same figures), averaged over a sample of the same grid, and
    that time x points / cores, with the ratio of the batch's wall time to it;
  * one thread against two on a sub-batch (the speed-up), with the CPU each used;
  * the batch's time per point on one thread beyond the core's single run (the per-point overhead).

    python benches/bench_batch.py                      # 10^6 points (a few minutes on 2 cores)
    python benches/bench_batch.py --points 20000       # smaller

Aims (issue 14): 10^6 points in at most 60 s on 2 cores; within 1.2x of single-run time x points / cores;
speed-up from one to two threads at least 1.8x; per-point overhead at most 10 %. The machines here are
shared: the load average is printed beside the numbers, and the threads' CPU use shows what they got.
"""

import argparse
import dataclasses
import os
import pathlib
import time

import numpy as np

from axislab import _core
from axislab.contour.batch import point_setup, run_batch
from axislab.contour.scenario import read
from timing import best_of  # benches/timing.py: the shared timing helper

ROOT = pathlib.Path(__file__).resolve().parents[1]
AIM_WALL_S = 60.0
AIM_RATIO = 1.2
AIM_SPEEDUP = 1.8
AIM_OVERHEAD = 0.10


def grid(n):
    """A δ × allowance grid of about ``n`` points (``n`` exactly), δ outer."""
    a = max(1, int(round(np.sqrt(n * 2))))
    deltas = np.linspace(0.0, 80.0, a)
    b = -(-n // a)
    allowances = np.linspace(0.3, 1.5, b)
    d, al = np.meshgrid(deltas, allowances, indexing="ij")
    return {"delta_static": d.ravel()[:n].copy(), "allowance": al.ravel()[:n].copy()}


def core_single_run(machine, path, controller, points, sample):
    """Mean time [s] of the core's single run (simulate + path error) over ``sample`` evenly spread points."""
    n = len(points["delta_static"])
    idx = np.linspace(0, n - 1, min(n, sample)).astype(int)
    calls = []
    for i in idx:
        m, p, c = point_setup(machine, path, controller, {k: v[i] for k, v in points.items()})
        a = m.core_arguments(p, c)
        calls.append((a.axes, a.reference, a.velocity, a.config))

    def once():
        for axes, ref, vel, cfg in calls:
            raw = _core.simulate(axes, ref, vel, cfg)
            _core.distance_to_polyline(raw["position"], ref)

    cpu = time.process_time()
    wall = best_of(once, 2)
    # CPU time as well as wall time: on a shared machine a thread's wall time includes others' work.
    return wall / len(calls), (time.process_time() - cpu) / (2 * len(calls)), len(calls)


def timed_batch(machine, path, controller, points, threads):
    """``(wall [s], CPU used [cores], result)`` of one run_batch call (CPU: this process's, every thread)."""
    c0, t0 = os.times(), time.perf_counter()
    r = run_batch(machine, path, controller, points, threads=threads)
    wall, c1 = time.perf_counter() - t0, os.times()
    return wall, (c1.user - c0.user + c1.system - c0.system) / wall, r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=10**6, help="points of the full batch (default 10^6)")
    ap.add_argument("--sub", type=int, default=10000, help="points of the 1- vs 2-thread sub-batch")
    ap.add_argument("--sample", type=int, default=400, help="points timed one by one for the single-run time")
    ap.add_argument("--settle-time", type=float, default=0.0, help="the machine's settle time [s] (default 0)")
    args = ap.parse_args()
    sc = read(ROOT / "examples" / "ubc-corner-500rpm.toml")
    machine = dataclasses.replace(sc.machine, settle_time=args.settle_time)
    path = sc.paths[0]
    controller = next(c for c in sc.controllers if c.criterion == "velocity_spline" and not c.feedforward
                      and c.spline == "constant_acceleration")
    cores = os.cpu_count() or 1
    points = grid(args.points)
    n = len(points["delta_static"])
    print(f"batch of the 500 RPM corner, {controller.name}, settle_time {args.settle_time:g} s; {cores} cores; "
          f"load average {os.getloadavg()[0]:.2f}")

    single, single_cpu, k = core_single_run(machine, path, controller, points, args.sample)
    sub = grid(min(n, args.sub))
    m = len(sub["delta_static"])
    # One thread and two, alternated three times, the best of each: the least disturbed by others' work.
    t1, t2 = (np.inf, 0.0), (np.inf, 0.0)
    for _ in range(3):
        t1 = min(t1, timed_batch(machine, path, controller, sub, 1)[:2])
        t2 = min(t2, timed_batch(machine, path, controller, sub, 2)[:2])
    wall, cpu, r = timed_batch(machine, path, controller, points, None)
    statuses = dict(zip(*np.unique(r["status"], return_counts=True)))
    expected = single * n / cores
    speedup = t1[0] / t2[0]
    overhead = t1[0] / m / single - 1.0
    overhead_cpu = t1[0] * t1[1] / m / single_cpu - 1.0

    def verdict(ok):
        return "met" if ok else "NOT met"

    print(f"  core single run (simulate + path error), mean of {k} points: {single * 1e6:.1f} us wall, "
          f"{single_cpu * 1e6:.1f} us CPU "
          f"(mean {np.mean(r['steps']):.0f} slave periods a point)")
    print(f"  {n:,} points: {wall:.2f} s wall ({wall / n * 1e6:.1f} us a point, {cpu:.2f} cores used); "
          f"aim <= {AIM_WALL_S:g} s for 10^6: {verdict(wall * 1e6 / n <= AIM_WALL_S)} "
          f"({wall * 1e6 / n:.1f} s per 10^6)")
    print(f"  single run x points / cores = {expected:.2f} s; batch / that = {wall / expected:.3f} "
          f"(aim <= {AIM_RATIO}: {verdict(wall / expected <= AIM_RATIO)})")
    print(f"  CPU time a point in the batch / single run's CPU time = {wall * cpu / n / single_cpu:.3f} (the ratio "
          f"on the cores the batch got, {cpu:.2f} of {cores})")
    print(f"  {m:,} points: 1 thread {t1[0]:.3f} s ({t1[1]:.2f} cores used), 2 threads {t2[0]:.3f} s "
          f"({t2[1]:.2f} cores used): speed-up {speedup:.2f}x (aim >= {AIM_SPEEDUP}: {verdict(speedup >= AIM_SPEEDUP)})")
    print(f"  per-point overhead on 1 thread beyond the core's single run: {100 * overhead:+.1f} % wall, "
          f"{100 * overhead_cpu:+.1f} % CPU (aim <= {100 * AIM_OVERHEAD:g} %: {verdict(overhead_cpu <= AIM_OVERHEAD)} "
          f"on CPU time)")
    print(f"  statuses: {statuses}; load average now {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
