"""``axislab actuator SCENARIO``: the hybrid actuator's step responses and the thesis's studies (Pasch 1984).

Parses the arguments and calls :func:`axislab.actuators.actuator_report`; the table, the JSON
envelope, the ``--out`` figures and the ``--csv`` time series come from the report it returns.
"""

DESCRIPTION = """\
Step responses of the hybrid air-motor / particle-brake actuator under its digital controller, and
the thesis's studies (Pasch 1984, Figs 34-40, 44-46; scenario keys in docs/actuator.md). --csv DIR
writes each step's signals; --out DIR the operating region, each step and each study.

status: a step is ok when it ends settled on its set point (within the widest of 2 % of the step,
the hold band and one encoder count, over the last 5 % of the run), not_settled when it does not,
diverged when the simulation ran away; either makes the command exit 3. A study is ok unless one of
its runs diverged (its rows show each run's status).
"""


def run(args):
    """Call :func:`axislab.actuators.actuator_report` with the scenario."""
    from axislab.actuators.report import actuator_report

    return actuator_report(args.scenario)


def add_parser(sub, common):
    """Register ``axislab actuator`` on the top-level subparsers ``sub``.

    Examples
    --------
    >>> import argparse
    >>> from axislab.cli import common
    >>> sub = argparse.ArgumentParser(prog="axislab").add_subparsers()
    >>> add_parser(sub, common).parse_args(["a.toml", "--csv", "series"]).csv
    'series'
    """
    p = sub.add_parser("actuator", help="the hybrid air-motor / particle-brake actuator (Pasch 1984)",
                       description=DESCRIPTION)
    p.add_argument("scenario", help="actuator scenario TOML (axislab examples DIR copies hybrid-actuator.toml)")
    common(p, csv=True)
    p.set_defaults(func=run)
    return p
