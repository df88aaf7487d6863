"""``axislab locate``: the optical hole locator of Oei (1996) ch. 7 against the lamp's intensity."""


def run(args):
    """Call :func:`axislab.locate.locate_report`."""
    from axislab.locate.report import locate_report

    return locate_report(args.scenario)


DESCRIPTION = """\
Sweep a backlit casing past a fibre-optic probe and a phototransistor at each lamp intensity and
measure its holes: the thesis's fixed half-range threshold (section 7.2, Table 7.1) beside a threshold
at half each hole's own swing, with and without the gain kept in range (section 7.3). Prints every
hole's centre and width and every web per line, intensity and method, hole 0 beside Table 7.1, and
the spread over the intensities (keys in docs/locate.md).

A line measured by one method at one intensity is not ok ("lost") when a hole was missed or merged
with its neighbour; that makes the command exit 3 (the example does: the fixed threshold merges the x
holes at I = 2). A study beyond 20000000 samples is refused before the first scan.
"""


def add_parser(sub, common):
    """Register ``axislab locate`` on the top-level subparsers ``sub``."""
    p = sub.add_parser("locate", help="optical hole locator: edges against lamp intensity (Oei 1996, ch. 7)",
                       description=DESCRIPTION)
    p.add_argument("scenario", help="locate scenario TOML (see examples/locate-casing.toml)")
    common(p)
    p.set_defaults(func=run)
    return p
