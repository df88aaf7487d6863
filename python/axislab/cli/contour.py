"""``axislab contour SCENARIO``: every controller of a contour scenario on every path (Seethaler 1993)."""

import argparse


def run(args):
    """Parse nothing more: call :func:`axislab.contour.contour_report`."""
    from axislab.cli.output import progress
    from axislab.contour.report import contour_report

    return contour_report(args.scenario, controllers=args.controller, progress=progress)


def add_parser(sub, common):
    """Register ``axislab contour``."""
    p = sub.add_parser("contour", help="run the UBC master/slave contouring controller on a scenario",
                       description="Run every controller of a contour scenario on every path and compare them "
                                   "(Seethaler 1993, Table 4.1; scenario keys in docs/scenario.md).")
    p.add_argument("scenario", help="contour scenario TOML (axislab examples DIR copies the examples)")
    p.add_argument("--controller", action="append", metavar="NAME", help="run only this controller (repeatable)")
    p.add_argument("--strategy", action="append", dest="controller", help=argparse.SUPPRESS)  # the older word
    common(p, csv=True)
    p.set_defaults(func=run)
    return p
