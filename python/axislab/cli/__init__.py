"""The ``axislab`` command (also ``python -m axislab``): one subcommand per job.

Each subcommand module parses its arguments, calls one public function of the library and hands the
:class:`~axislab.results.Report` it returns to :mod:`axislab.cli.output`. Nothing here computes.

Exit codes: 0 every result ok; 2 bad input (one message naming the key, the value and what was
expected; a traceback only with ``--debug``); 3 some result not ok (diverged, held, time limit, out
of tolerance, ...); 1 an internal failure (a bug: please report it with ``--debug``'s traceback).
"""

import argparse
import importlib
import signal
import sys
import warnings

from axislab import __version__
from axislab.exceptions import InputError

#: The subcommands, each a module of this package with ``add_parser(sub)``.
SUBCOMMANDS = ("contour", "compare", "sweep", "tune", "report", "design", "size", "actuator", "bend", "magnet", "locate",
               "examples")

EXIT_CODES = """exit codes:
  0  every result ok
  1  internal error (a bug; run with --debug and report the traceback)
  2  bad input: one message names the key, the value and what was expected
  3  some result not ok: a run diverged, held its feed, hit the time limit, left its tolerance or
     did not settle; a design missed its spec; a bend did not converge (docs/cli.md)
"""


class Formatter(argparse.HelpFormatter):
    """Descriptions wrapped to the terminal, the exit-code table kept as written."""

    def _fill_text(self, text, width, indent):
        if text.startswith("exit codes:"):
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors exit 2 with one line naming the problem."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"axislab: error: {message}", file=sys.stderr)
        sys.exit(2)


def common(p, *, csv=False):
    """Add the options every subcommand has: ``--json``, ``--out``, ``--debug`` (and ``--csv``)."""
    p.add_argument("--json", action="store_true", help="print the results as one JSON envelope")
    p.add_argument("--out", metavar="DIR", help="write PNG figures into DIR (checked before any work)")
    if csv:
        p.add_argument("--csv", metavar="DIR", help="write each run's time series as DIR/NAME.csv")
        p.add_argument("--parquet", action="store_true", help="with --csv: Parquet files instead (needs pyarrow)")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    p.formatter_class = Formatter
    p.epilog = EXIT_CODES
    p.set_defaults(_parser=p)



def build_parser():
    """The argument parser of ``axislab``."""
    p = Parser(prog="axislab", description="Drive and control chain of high-performance machine axes.",
               epilog=EXIT_CODES, formatter_class=Formatter)
    p.add_argument("--version", action="version", version=f"axislab {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in SUBCOMMANDS:
        importlib.import_module(f"axislab.cli.{name}").add_parser(sub, common)
    return p


def _inputs(args):
    return [getattr(args, k, None) for k in ("scenario", "data")]


def _check_outputs(args):
    from axislab.cli import output

    for option in ("out", "csv"):
        output.check_output_dir(f"--{option}", getattr(args, option, None), _inputs(args))
    if getattr(args, "parquet", False) and not getattr(args, "csv", None):
        raise InputError("--parquet", True, "--csv DIR as well (the folder for the Parquet files)")


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"axislab: warning: {message}", file=sys.stderr)


def _terminate(signum, frame):
    # SIGTERM as an exception, so that temporary files are removed on the way out.
    raise SystemExit(128 + signum)


def _run(args):
    from axislab.cli import output
    from axislab.plot import unmanaged

    _check_outputs(args)
    # Figures are rendered to files and dropped: none is kept by pyplot, even where pyplot is loaded.
    # numpy's floating-point RuntimeWarnings (an overflow on the way to a refused value) are not for a
    # person at a terminal: the library checks every result and says what is wrong, once.
    with unmanaged(), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        # The library's own warnings (an arc slowed for its chord tolerance, ...) say where and why in
        # their message: print that, once, not Python's file and source line.
        if not getattr(args, "debug", False):
            warnings.showwarning = _show_warning
        result = args.func(args)
        output.emit(result, args)
    return result.exit_code


def main(argv=None):
    """Entry point of the ``axislab`` command; returns the exit code."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        # Say it with the subcommand's own usage, which lists the options it does take.
        getattr(args, "_parser", parser).error(f"unrecognized arguments: {' '.join(extra)}")
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    debug = getattr(args, "debug", False)
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread: leave signals alone
        previous = None
    try:
        return _run(args)
    except InputError as e:
        if debug:
            import traceback

            traceback.print_exc()
        print(f"axislab: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader went away (``axislab ... --json | head``): end quietly, as a Unix filter does.
        _silence_stdout()
        return 0
    except KeyboardInterrupt:
        return 130
    except Exception as e:  # an internal failure, not the user's input
        if debug:
            import traceback

            traceback.print_exc()
        print(f"axislab: internal error: {type(e).__name__}: {e} (run with --debug for the traceback)",
              file=sys.stderr)
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _silence_stdout():
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
