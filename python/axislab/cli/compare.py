"""``axislab compare SCENARIO``: every controller on every path, side by side (Seethaler 1993, Table 4.7)."""


def run(args):
    """Call :func:`axislab.contour.compare.compare_report`."""
    from axislab.cli.output import progress
    from axislab.contour.compare import compare_report

    return compare_report(args.scenario, progress=progress)


def add_parser(sub, common):
    """Register ``axislab compare``."""
    p = sub.add_parser("compare", help="run reference controllers and the state line side by side",
                       description="Every [[controller]] of a compare scenario on every [[path]], on the same "
                                   "machine (Seethaler 1993, ch. 2 and Table 4.7; docs/compare.md).")
    p.add_argument("scenario", help="compare scenario TOML (see examples/compare-thesis.toml)")
    common(p, csv=True)
    p.set_defaults(func=run)
    return p
