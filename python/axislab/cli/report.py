"""``axislab report SCENARIO -o REPORT.html``: the scenario's results as one self-contained interactive
HTML page (docs/report.md)."""

import os

from axislab.exceptions import InputError


def _check_out(path, scenario):
    """Refuse, before any work, an output file that could not be written."""
    p = os.path.abspath(path)
    if not str(path).strip():
        raise InputError("-o", path, "a file name (it is empty)")
    if p == os.path.abspath(scenario):
        raise InputError("-o", path, "a file other than the scenario")
    if os.path.isdir(p):
        raise InputError("-o", path, "a file name (this is a folder)")
    folder = os.path.dirname(p)
    if not os.path.isdir(folder):
        raise InputError("-o", path, f"a file in an existing folder ({folder} does not exist)")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError("-o", path, f"a file in a folder this user can write ({folder} is not writable)")


def run(args):
    """Check ``-o``, write the page, and return the command's report: what was written (exit 0 once
    the page is written, whatever the runs' statuses: the page shows them)."""
    from axislab.cli.output import progress
    from axislab.report import write
    from axislab.results import Report

    _check_out(args.output, args.scenario)
    from axislab.identify import ORDER_FLAGS

    orders = {k: getattr(args, k) for k in (*ORDER_FLAGS, "delay")}
    done, report = write(args.scenario, args.output, progress=progress, **orders)
    return Report("report", args.scenario, report.title, [done])


def add_parser(sub, common):
    """Register ``axislab report``."""
    p = sub.add_parser("report", help="write one self-contained interactive HTML page of a scenario",
                       description="Run a scenario and write its results as one HTML page with interactive "
                                   "plots (zoom, pan, legends that hide runs), offline: plotly's JavaScript "
                                   "is inlined (docs/report.md). Every kind of scenario (contour, compare, sweep, tune, design, "
                                   "bend, magnet, locate, size, actuator), and a frequency-response CSV with the "
                                   "structure to fit.")
    p.add_argument("scenario", help="scenario TOML (examples/compare-thesis.toml, examples/ubc-gcode.toml, ...), "
                                    "or a frequency-response CSV to fit (with the fit's structure)")
    p.add_argument("-o", "--output", required=True, metavar="REPORT.html", help="the page to write")
    from axislab.cli.design import add_fit_options

    add_fit_options(p.add_argument_group("a frequency-response CSV's fit (docs/identify.md)"))
    common(p)
    p.set_defaults(func=run)
    return p
