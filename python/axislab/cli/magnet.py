"""``axislab magnet``: the clamp's force against current, the coil's duty, and a design search (Oei ch. 6)."""


def run(args):
    """Call :func:`axislab.magnet.magnet_report`."""
    from axislab.magnet.report import magnet_report

    return magnet_report(args.scenario)


DESCRIPTION = """\
Force against current of a pot-core electromagnet by eq 6.24, the thesis's permeability iteration
(eqs 6.25-6.37) and the non-linear magnetic circuit; the coil's continuous duty; and, with a [design]
table, a search for turns, wire and gap (Oei 1996, ch. 6; keys in docs/magnet.md).

A current's row is not ok when the thesis's iteration did not converge ("not_converged") or the coil
has no steady temperature ("thermal_runaway"); the design search is not ok when no candidate meets its
limits ("infeasible"). Either makes the command exit 3. At most 500 currents and 100000 candidates.
"""


def add_parser(sub, common):
    """Register ``axislab magnet``."""
    p = sub.add_parser("magnet", help="the clamp's electromagnet (Oei 1996, ch. 6)", description=DESCRIPTION)
    p.add_argument("scenario", help="magnet scenario TOML (see examples/clamp-magnet.toml)")
    common(p)
    p.set_defaults(func=run)
    return p
