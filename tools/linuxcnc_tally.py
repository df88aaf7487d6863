"""Print the LinuxCNC oracle's tally as markdown for docs/gcode.md (issue 12, item 2).

Every .ngc file the LinuxCNC packages install and every example program of the project is read by
LinuxCNC (tests/linuxcnc_oracle.py) and by axislab, and classified as agree / refused / linuxcnc_error /
disagree / crash; the refusals are counted by the first unsupported feature.

Usage: ``PYTHONPATH=python python tools/linuxcnc_tally.py [--list] [PROGRAM ...]``
(``--list`` adds one line per program; without programs, all of them).
"""

import importlib.util
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _helpers():
    spec = importlib.util.spec_from_file_location("linuxcnc_oracle", ROOT / "tests" / "linuxcnc_oracle.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def main(argv):
    lo = _helpers()
    missing = lo.rs274_available()
    if missing:
        print(f"linuxcnc_tally: {missing}", file=sys.stderr)
        return 2
    listing = "--list" in argv
    paths = [a for a in argv if a != "--list"]
    if not paths:
        paths = lo.shipped_programs() + sorted(str(p) for p in (ROOT / "python" / "axislab" / "data" / "examples"
                                                                 / "gcode").glob("*.ngc"))
    t0 = time.perf_counter()
    verdicts = [lo.classify(p) for p in paths]
    wall = time.perf_counter() - t0
    full = sum(v.how == "gcode module" for v in verdicts)
    print(lo.tally(verdicts))
    print(f"\n{len(verdicts)} programs in {wall:.1f} s; {full} read by LinuxCNC at full precision (the gcode "
          f"module, 1e-6 mm), {len(verdicts) - full} at rs274's printed precision.")
    if listing:
        print()
        for v in verdicts:
            print(f"{v.category:15s} {v.how:12s} {v.path}: {v.reason}")
    return 1 if any(v.category in ("disagree", "crash") for v in verdicts) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
