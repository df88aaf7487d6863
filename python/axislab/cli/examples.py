"""``axislab examples [DIR]``: list the example scenarios, or copy them into DIR."""


def run(args):
    """Call :func:`axislab.examples.copy_examples`."""
    from axislab.examples import copy_examples

    return copy_examples(args.destination, overwrite=args.overwrite)


def add_parser(sub, common):
    """Register ``axislab examples``."""
    p = sub.add_parser("examples", help="list the example scenarios, or copy them into a folder",
                       description="List the example scenarios shipped with axislab, or copy them all into "
                                   "DIR (made if missing), keeping the gcode/ folder the G-code scenario needs.")
    p.add_argument("destination", nargs="?", metavar="DIR", help="folder to copy the examples into")
    p.add_argument("--overwrite", action="store_true", help="replace example files already in DIR")
    p.add_argument("--json", action="store_true", help="print the list as one JSON envelope")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    p.set_defaults(func=run)
    return p
