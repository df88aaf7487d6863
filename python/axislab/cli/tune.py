"""``axislab tune SCENARIO``: a contour scenario's ``[tune]`` (docs/sweep.md, Tuning): for each controller
and path, the settings with the shortest traverse time that meet a path tolerance, and the same for
half of it, by differential evolution seeded with a coarse Sobol sweep through the core's batch entry."""

import sys

from axislab.exceptions import InputError


def run(args):
    """Check the options, call :func:`axislab.contour.tune.tune_report` with a progress bar."""
    from axislab.cli.output import Bar
    from axislab.contour.tune import read, total_runs, tune_report

    if args.threads is not None and args.threads < 1:
        raise InputError("--threads", args.threads, "a whole number >= 1")
    sw = read(args.scenario)
    bar, total, done = Bar(args.quiet), total_runs(sw), [0]

    def progress(n):
        done[0] += n
        bar(min(done[0], total), total)

    try:
        report = tune_report(sw, threads=args.threads, progress=progress)
    finally:
        bar.close()
    if report.interrupted:
        print(f"axislab: interrupted: the {sum(r.record.runs for r in report.results)} finished runs are "
              "reported", file=sys.stderr)
    return report


def add_parser(sub, common):
    """Register ``axislab tune``."""
    p = sub.add_parser("tune", help="the fastest settings that meet a path tolerance ([tune] table)",
                       description="Run a contour scenario's [tune] (docs/sweep.md, Tuning): for each controller "
                                   "and path, the settings of the [tune.parameters] with the shortest traverse "
                                   "time whose path error is within tune.tolerance (and the budgets), found by "
                                   "differential evolution seeded with a coarse Sobol sweep through the core's "
                                   "batch entry; then the same for half the tolerance (Seethaler 1993).")
    p.add_argument("scenario", help="contour scenario TOML with a [tune] table (examples/tune-corner.toml)")
    p.add_argument("--threads", type=int, metavar="N", help="core threads (default: every core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    common(p)
    p.set_defaults(func=run)
    return p
