"""``axislab bend``: bend parts to an angle with the proportional, the curvature (Oei ch. 5) or the learning
algorithm."""

#: Options that set up the bend itself, meaningless with --moves (which studies the arm alone).
BEND_ONLY = ("angle", "material", "algorithm", "gain", "bound", "tolerance", "hardening", "max_iterations",
             "parts", "spread", "seed", "move", "shaper")


def run(args):
    """Call :func:`axislab.bending.bend_report`, or with ``--moves`` :func:`axislab.bending.moves_report`."""
    from axislab.bending.report import bend_report, moves_report
    from axislab.exceptions import InputError

    if args.moves:
        for key in BEND_ONLY:
            if getattr(args, key) is not None:
                flag = "--" + key.replace("_", "-")
                raise InputError(flag, getattr(args, key), "no value with --moves (it studies the arm's moves "
                                                           "alone; --mode applies)")
        return moves_report(args.scenario, mode=args.mode)
    return bend_report(args.scenario, material=args.material, angles=args.angle, algorithm=args.algorithm,
                       gain=args.gain, bound=args.bound, tolerance=args.tolerance, hardening=args.hardening,
                       max_iterations=args.max_iterations, parts=args.parts, spread=args.spread, seed=args.seed,
                       mode=args.mode, move=args.move, shaper=args.shaper)


DESCRIPTION = """\
Bend a part to each --angle with the proportional (eqs 5.3-5.4), the curvature-compensation
(eqs 5.7-5.14) or the learning algorithm (it fits the part's springback as it goes), measuring by
continuity (eqs 5.1-5.2); with --parts N a batch of N parts per angle and Table 5.4's statistics. A scenario file gives every setting, the options override it; without
one: phosphor bronze, 45 degrees, curvature algorithm, 0.5 degree tolerance, 10 bends at most.

A run is ok when its last measured angle is within the tolerance; "overshoot" (a bend went past the
target by more than the tolerance) and "not_converged" (still short after --max-iterations bends) are
not ok and make the command exit 3. A batch is refused before it starts beyond 100000 bends
(parts x angles x max-iterations). --moves instead shows the arm's response to each move shape
(Figs 4.3-4.9); a move is not ok only if its loop diverged. See docs/bending.md.
"""


def _degrees(text):
    """An angle flag: degrees as a bare number (``45``) or with units (``"45 deg"``, ``"0.5 deg"``).

    Unknown text is kept as it is, for the library to refuse by name."""
    from axislab.exceptions import InputError
    from axislab.units import to_si

    try:
        return to_si("angle", text, "deg")
    except InputError:
        return text


def add_parser(sub, common):
    """Register ``axislab bend``."""
    p = sub.add_parser("bend", help="bend parts to an angle (Oei 1996, ch. 5)", description=DESCRIPTION)
    p.add_argument("scenario", nargs="?", help="optional bend scenario TOML (see examples/bend-45.toml)")
    p.add_argument("--angle", type=_degrees, action="append", metavar="DEG",
                   help="target angle in (0, 180) (repeatable)")
    p.add_argument("--material", metavar="NAME", help="a named material (see docs/bending.md)")
    p.add_argument("--algorithm", choices=("curvature", "proportional", "learning"))
    p.add_argument("--gain", type=float, metavar="B", help="b of eq 5.3 in (0, 2) (proportional)")
    p.add_argument("--bound", type=_degrees, metavar="DEG", help="largest error used in eq 5.3, > 0 (proportional)")
    p.add_argument("--tolerance", type=_degrees, metavar="DEG", help="tolerance band, > 0 (default 0.5°)")
    p.add_argument("--hardening", type=float, metavar="H",
                   help="the material's hardening h in [0, 1): plastic slope over the elastic bending stiffness")
    p.add_argument("--max-iterations", type=int, metavar="N", help="most bends per part, >= 1 (default 10)")
    p.add_argument("--parts", type=int, metavar="N", help="bend N >= 1 parts per angle (Table 5.4's statistics)")
    p.add_argument("--spread", type=float, metavar="X",
                   help="part-to-part variation of the material in a batch, relative, in [0, 1] (default 0.03)")
    p.add_argument("--seed", type=int, metavar="N", help="seed of the measurement scatter and the parts, >= 0")
    p.add_argument("--mode", choices=("linear", "card"), help="the arm's controller model")
    p.add_argument("--move", choices=("trapezoid", "half_sine", "step", "s_curve"))
    p.add_argument("--shaper", choices=("zv", "zvd", "ei", "none"))
    p.add_argument("--moves", action="store_true",
                   help="instead of bending, show the arm's response to each move shape (Figs 4.3-4.9)")
    common(p, csv=True)
    p.set_defaults(func=run)
    return p
