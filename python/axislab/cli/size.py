"""``axislab size AXIS.toml``: rank a motor catalogue for an axis (Pasch 1984, ch. 2).

Parses the arguments and calls :func:`axislab.sizing.size_report`; the table, the JSON envelope and
the ``--out`` figures come from the report it returns.
"""

DESCRIPTION = """\
Rank a motor catalogue for an axis: each motor at its best ratio (or lead, or pulley), with peak and
RMS torque, speed, inertia ratio and I²R checks (Pasch 1984, ch. 2; scenario keys in docs/sizing.md).
--out DIR writes Fig 3 and Fig 12 for the scenario's load and the chosen ratios on Fig 2.

status: a motor that fails a check is listed as "infeasible" with the reasons; that alone does not
make the command fail. The command exits 3 (status no_feasible_motor) only when no motor of the
catalogue passes every check.
"""


def run(args):
    """Call :func:`axislab.sizing.size_report` with the scenario and ``--top``."""
    from axislab.sizing.report import size_report

    return size_report(args.scenario, top=args.top)


def add_parser(sub, common):
    """Register ``axislab size`` on the top-level subparsers ``sub``; ``common`` adds --json/--out/--debug.

    Examples
    --------
    >>> import argparse
    >>> from axislab.cli import common
    >>> sub = argparse.ArgumentParser(prog="axislab").add_subparsers()
    >>> add_parser(sub, common).parse_args(["axis.toml", "--json", "--top", "5"]).top
    5
    """
    p = sub.add_parser("size", help="rank motors and transmission ratios for an axis (Pasch 1984, ch. 2)",
                       description=DESCRIPTION)
    p.add_argument("scenario", help="sizing scenario TOML (axislab examples DIR copies mit-robot-axis.toml)")
    p.add_argument("--top", type=int, default=0, metavar="N", help="keep only the first N motors (0: all)")
    common(p)
    p.set_defaults(func=run)
    return p
