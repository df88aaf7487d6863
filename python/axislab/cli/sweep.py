"""``axislab sweep SCENARIO``: a contour scenario's ``[sweep]`` (docs/sweep.md): every point under every
controller on every path, through the core's batch entry, in chunks, with a progress bar."""

import os
import sys
import time

from axislab.exceptions import InputError


class _Checkpoint:
    """Write the rows so far every ``--checkpoint`` seconds (and never more often than ten times the
    last write took), so that a sweep killed outright (no Ctrl-C) resumes from its last checkpoint."""

    def __init__(self, args):
        self.args, self.every = args, args.checkpoint
        self.last, self.cost = time.monotonic(), 0.0

    def __call__(self, snapshot):
        now = time.monotonic()
        if now - self.last < max(self.every, 10 * self.cost):
            return
        _write(self.args, snapshot().rows())
        self.last = time.monotonic()
        self.cost = self.last - now


def _write(args, rows):
    from axislab.contour import sweep_files

    if args.csv_file:
        sweep_files.write_rows(args.csv_file, rows, "csv")
    if args.parquet_file:
        sweep_files.write_rows(args.parquet_file, rows, "parquet")


def _check_file(option, path, scenario):
    """Refuse, before any work, an output file that could not be written."""
    if path is None:
        return
    p = os.path.abspath(path)
    if not str(path).strip():
        raise InputError(option, path, "a file name (it is empty)")
    if p == os.path.abspath(scenario):
        raise InputError(option, path, "a file other than the scenario")
    if os.path.isdir(p):
        raise InputError(option, path, "a file name (this is a folder)")
    probe = os.path.dirname(p)
    while not os.path.exists(probe) and os.path.dirname(probe) != probe:
        probe = os.path.dirname(probe)               # the folders are made when the file is written
    if not os.path.isdir(probe):
        raise InputError(option, path, f"a file in a folder ({probe} is a file)")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(option, path, f"a file in a folder this user can write ({probe} is not writable)")


def run(args):
    """Check the options, read a finished part with ``--resume``, call
    :func:`axislab.contour.sweep.sweep_report` and write ``--csv`` / ``--parquet``."""
    from axislab.contour import sweep_files
    from axislab.contour.sweep import read, sweep_report

    _check_file("--csv", args.csv_file, args.scenario)
    _check_file("--parquet", args.parquet_file, args.scenario)
    if args.parquet_file:
        sweep_files.need_pyarrow("--parquet")
    if args.resume and not (args.csv_file or args.parquet_file):
        raise InputError("--resume", True, "--csv FILE or --parquet FILE: the file of the finished chunks")
    for option, value in (("--chunk", args.chunk), ("--threads", args.threads)):
        if value is not None and value < 1:
            raise InputError(option, value, "a whole number >= 1")
    if not args.checkpoint >= 0:
        raise InputError("--checkpoint", args.checkpoint, "a number of seconds >= 0")
    if args.workers is not None:
        if args.dask != "local":
            raise InputError("--workers", args.workers, "--dask local as well (the worker processes it starts)")
        if args.workers < 1:
            raise InputError("--workers", args.workers, "a whole number >= 1")
    if args.dask is not None:
        from axislab.contour.sweep_dask import need_distributed

        need_distributed("--dask")
    sw = read(args.scenario)
    done = None
    if args.resume:
        done = (sweep_files.read_rows(args.csv_file, "csv") if args.csv_file else None)
        if done is None and args.parquet_file:
            done = sweep_files.read_rows(args.parquet_file, "parquet")
    executor = None
    if args.dask is not None:                  # docs/sweep.md "On a cluster"
        from axislab.contour.sweep_dask import DaskChunks

        executor = DaskChunks.connect(args.dask, workers=args.workers)
    from axislab.cli.output import Bar

    bar = Bar(args.quiet)
    try:
        report = sweep_report(sw, chunk=args.chunk, threads=args.threads, progress=bar, done=done,
                              checkpoint=_Checkpoint(args) if (args.csv_file or args.parquet_file) else None,
                              executor=executor)
    finally:
        bar.close()
        if executor is not None:
            executor.close()
    rows = report.rows() if (args.csv_file or args.parquet_file) else None
    if rows is not None:
        _write(args, rows)
    if report.interrupted:
        print("axislab: interrupted: the finished points are kept" +
              (" and written; rerun with --resume to run the rest" if rows is not None else
               " (give --csv FILE to keep them for --resume)"), file=sys.stderr)
    return report


def add_parser(sub, common):
    """Register ``axislab sweep``."""
    p = sub.add_parser("sweep", help="sweep a contour scenario's parameters ([sweep] table): Pareto front",
                       description="Run a contour scenario's [sweep] (docs/sweep.md): every point under every "
                                   "controller on every path, in chunks through the core's batch entry; print "
                                   "the Pareto front of traverse time against path error beside Table 4.1's "
                                   "presets (Seethaler 1993).")
    p.add_argument("scenario", help="contour scenario TOML with a [sweep] table (examples/sweep-corner.toml)")
    p.add_argument("--csv", dest="csv_file", metavar="FILE", help="write one row per point, controller and path")
    p.add_argument("--parquet", dest="parquet_file", metavar="FILE", help="the same rows as Parquet (needs pyarrow)")
    p.add_argument("--resume", action="store_true",
                   help="skip the points already in the --csv/--parquet file (same scenario and seed)")
    p.add_argument("--chunk", type=int, metavar="N", help="points per core call (default sweep.chunk, 1024)")
    p.add_argument("--threads", type=int, metavar="N", help="core threads (default: every core)")
    p.add_argument("--checkpoint", type=float, default=60.0, metavar="S",
                   help="with --csv/--parquet: write the finished chunks every S seconds (default 60; 0: every chunk)")
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run the chunks on a Dask cluster: 'local' (a LocalCluster of processes on this machine) "
                        "or a running scheduler's tcp://HOST:PORT (needs pip install \"axislab[dask]\")")
    p.add_argument("--workers", type=int, metavar="N", help="with --dask local: worker processes (default: one per core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    common(p)
    p.set_defaults(func=run)
    return p
