"""``axislab design``: identification, loop design, discretisation, the servo card, the third-order chart.

Each subcommand turns its arguments into one call of a library function and returns the report:
``identify`` → :func:`axislab.identify.identify_report`; ``loop``, ``discretize``, ``card``,
``third-order`` → :func:`axislab.design.loop_report`, :func:`~axislab.design.discretize_report`,
:func:`~axislab.design.card_report`, :func:`~axislab.design.third_order_report`.
"""

import argparse

IDENTIFY_HELP = """Fit poles, zeros, integrators and a delay to measured (frequency, magnitude, phase) data by
weighted least squares (Oei 1996, section 2.5.1). The structure is never guessed: give at least one of
--real-poles, --complex-poles, --real-zeros, --complex-zeros, --integrators (the others are 0;
--real-poles 0 fits a pure gain). Not ok (exit 3): the least squares did not converge (not_converged).
A root that ends at a bound of its parameter is reported as a warning."""

LOOP_HELP = """Run every [[loop]] design of a design scenario on its [plant] and measure it with python-control
(Oei 1996, ch. 3). Not ok (exit 3): a design that misses its spec, crosses |L| = 1 more than once or has an
unstable closed loop (infeasible); it is still shown, with warnings saying why."""

DISCRETIZE_HELP = """Discretise the [plant] and the named [[loop]] designs by each method of [discretize]: ZOH,
Tustin (with prewarp), forward, backward, matched (Oei 1996, eqs 3.7-3.9, 4.1-4.2; Pasch 1984, appendix ii).
Not ok (exit 3): a stable continuous pole mapped onto or outside the unit circle (unstable)."""

CARD_HELP = """Run the servo card's integer PD filter against the [plant] in the core for each [card] gains pair
and search for the best pair (Oei 1996, eqs 4.3-4.8). Not ok (exit 3): a run that diverged, or a search in
which no pair met max_overshoot_percent and max_steady_state_error (infeasible)."""

THIRD_ORDER_HELP = """Pasch's root-choice chart for s^3 + Aw s^2 + Bw^2 s + w^3: the criteria table, the borders,
the constrained ITAE, the border tables of Figs 33 and 36, the sample-rate rule (Pasch 1984, ch. 5,
appendices i-ii); with --families the step-response families of the sampled loop (Figs 34, 37, 39). Not ok
(exit 3): a family member that diverged, a minimisation that did not converge."""


def run_identify(args):
    """Call :func:`axislab.identify.identify_report`."""
    from axislab.identify import identify_report

    return identify_report(args.data, real_poles=args.real_poles, complex_poles=args.complex_poles,
                           real_zeros=args.real_zeros, complex_zeros=args.complex_zeros,
                           integrators=args.integrators, delay=args.delay)


def run_loop(args):
    """Call :func:`axislab.design.loop_report`."""
    from axislab.design.reports import loop_report

    return loop_report(args.scenario, loops=args.loop)


def run_discretize(args):
    """Call :func:`axislab.design.discretize_report`."""
    from axislab.design.reports import discretize_report

    return discretize_report(args.scenario)


def run_card(args):
    """Call :func:`axislab.design.card_report`."""
    from axislab.design.reports import card_report

    return card_report(args.scenario, search=args.search)


def run_third_order(args):
    """Call :func:`axislab.design.third_order_report`."""
    from axislab.design.reports import third_order_report

    return third_order_report(families=args.families)


def add_fit_options(p):
    """Add the fit's structure (``--real-poles N`` ... ``--delay``: the keywords of
    :func:`axislab.identify.identify_report`) to the parser or argument group ``p``."""
    for k in ("real-poles", "complex-poles", "real-zeros", "complex-zeros"):
        p.add_argument(f"--{k}", type=int, default=None, metavar="N",
                       help=f"number of {k.replace('-', ' ')}" + (" (pairs)" if "complex" in k else ""))
    p.add_argument("--integrators", type=int, default=None, metavar="N",
                   help="free integrators (negative: differentiators)")
    p.add_argument("--delay", action="store_true", help="fit a time delay too")


def add_parser(sub, common):
    """Register ``axislab design`` and its subcommands on the top-level subparsers ``sub``."""
    d = sub.add_parser("design", help="servo loop design: identify, loop, discretize, card, third-order",
                       description="Servo loop design (Oei 1996 ch. 2-4, Pasch 1984 ch. 5).")
    dsub = d.add_subparsers(dest="design_command", metavar="SUBCOMMAND", parser_class=type(d))
    d.set_defaults(func=_no_subcommand, debug=False)

    p = dsub.add_parser("identify", help="fit a transfer function to frequency-response data (CSV)",
                        description=IDENTIFY_HELP)
    p.add_argument("data", help="CSV with columns frequency_rad_s (or frequency_hz), magnitude (or "
                                "magnitude_db), phase_deg (docs/identify.md)")
    add_fit_options(p)
    common(p)
    p.set_defaults(func=run_identify)

    p = dsub.add_parser("loop", help="compensator designs ([[loop]]) on a scenario's plant", description=LOOP_HELP)
    p.add_argument("scenario", help="design scenario TOML (see examples/bender-design.toml)")
    p.add_argument("--loop", action="append", metavar="NAME",
                   help="run only this design (and the one it builds on); repeatable")
    common(p)
    p.set_defaults(func=run_loop)

    p = dsub.add_parser("discretize", help="discretise the plant and designs ([discretize])",
                        description=DISCRETIZE_HELP)
    p.add_argument("scenario", help="design scenario TOML (see examples/bender-design.toml)")
    common(p)
    p.set_defaults(func=run_discretize)

    p = dsub.add_parser("card", help="the servo card's PD filter against the plant ([card])", description=CARD_HELP)
    p.add_argument("scenario", help="design scenario TOML (see examples/bender-design.toml)")
    p.add_argument("--search", action=argparse.BooleanOptionalAction, default=None,
                   help="run the gain search (default: the scenario's [card] search)")
    common(p, csv=True)
    p.set_defaults(func=run_card)

    p = dsub.add_parser("third-order", help="Pasch's third-order root-choice chart and families",
                        description=THIRD_ORDER_HELP)
    p.add_argument("--families", action="store_true",
                   help="also run the step-response families (Figs 34, 37, 39; with --csv, their time series)")
    common(p, csv=True)
    p.set_defaults(func=run_third_order)


def _no_subcommand(args):
    from axislab.exceptions import InputError

    raise InputError("axislab design", "no subcommand", "one of identify, loop, discretize, card, third-order")
