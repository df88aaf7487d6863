"""Real part programs through ``axislab contour`` on a 3-axis machine in mm: the table of docs/gcode.md.

    python tools/gcode_programs.py                 # every LinuxCNC-shipped program axislab reads
    python tools/gcode_programs.py --most 25 FILE.ngc ...

The programs are the ones Debian's ``linuxcnc-uspace`` and ``linuxcnc-doc-en`` install (LinuxCNC's
examples, written by its users and developers, not for axislab): each one axislab reads with at least
five feed moves is run in its own ``axislab contour SCENARIO --json`` subprocess on the machine below,
and the table gives its blocks (lines of the file), moves, programmed time, wall time, the largest path
error in µm, the status and what was ignored (words that move no axis, dwells and stops).

The machine: three of the thesis's axes (Seethaler 1993, Tables 4.2-4.4) on 4 mm lead screws with
4000-count encoders (1000 BLU/mm), Δt = 16 ms, ΔT = 0.5 ms, the velocity spline (eq 3.13) with the state
line, rapids at 5000 mm/min, feeds clamped to the axes' top speed (``max_feed``, 2000 rpm × 4 mm =
8000 mm/min, as a controller clamps to its maximum velocity), arcs within 0.005 mm per master period,
and the oracle's tool table
(tests/data/oracle-tools.tbl, inches) so that programs that call tools run with the lengths LinuxCNC's
interpreter is given in tests/test_linuxcnc_oracle.py.
"""

import argparse
import hashlib
import json
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import linuxcnc_oracle as lo  # noqa: E402  (the list of shipped programs and the tool table)

SCENARIO = """title = "{name} on a 3-axis machine in mm (tools/gcode_programs.py)"

[machine]
master_period = "16 ms"
slave_period = "0.5 ms"
integration = "rk2"
substeps = 3
hold_timeout = "1 s"

[axis_defaults]
torque_constant = "0.2967 N*m/A"
inertia = "0.9636e-3 kg*m^2"
amplifier_gain = "13.6136 A/V"
tach_gain = "0.047 V*s/rad"
encoder_counts = 4000
screw_lead = "4 mm"
current_limit = "10 A"
dac_gain = "0.0049 V"
dac_max_counts = 2048
max_speed = "2000 rpm"

[axis_defaults.filter]
zeta = 1.0
phase_lag = "3 ms"

[[axis]]
name = "x"

[[axis]]
name = "y"

[[axis]]
name = "z"

[[path]]
kind = "gcode"
name = "{name}"
file = "{program}"
rapid_feed = "5000 mm/min"
max_feed = "8000 mm/min"              # the axes' top speed: 2000 rpm on a 4 mm lead
chord_tolerance = "0.005 mm"
tool_table = "{tools}"
tool_table_units = "in"

[[controller]]
kind = "velocity_spline"
"""


def candidates(paths, least=5):
    """``(path, blocks, moves)`` of the programs axislab reads with at least ``least`` feed moves."""
    from axislab.contour.gcode import read, read_tool_table
    from axislab.exceptions import InputError

    tools = read_tool_table(lo.TOOL_TABLE, units="in")
    out = []
    for p in paths:
        try:
            program = read(p, tools=tools)
        except InputError:
            continue
        feeds = sum(m.kind != "dwell" and not m.rapid for m in program.moves)
        if feeds >= least:
            with open(p, "rb") as f:
                blocks = sum(1 for line in f if line.strip())
            out.append((str(p), blocks, len(program.moves)))
    return out


def run(path, max_time=3600):
    """One program through ``axislab contour --json``: its result dict, wall time [s] and peak RSS [MiB]."""
    name = os.path.basename(path)
    with tempfile.TemporaryDirectory(prefix="gcode-programs-") as d:
        scenario = pathlib.Path(d) / "machine.toml"
        scenario.write_text(SCENARIO.format(name=name, program=path, tools=lo.TOOL_TABLE, max_time=max_time))
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-m", "axislab", "contour", str(scenario), "--json"],
                           capture_output=True, text=True)
        wall = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    if p.returncode not in (0, 3):
        return {"error": (p.stderr.strip().splitlines() or ["?"])[-1]}, wall, rss
    return json.loads(p.stdout)["results"][0], wall, rss


def ignored_text(r):
    """What the run accepted without moving: the words with counts, the stops."""
    words = ", ".join(f"{w}×{n}" for w, n in r.get("program_words", {}).items())
    stops = ", ".join(f"{w}×{n}" for w, n in r.get("program_stops", {}).items())
    return "; ".join(x for x in (words, stops) if x) or "nothing"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("programs", nargs="*", help="programs (default: every LinuxCNC-shipped one axislab reads)")
    ap.add_argument("--most", type=int, default=30, help="at most this many programs, the longest first")
    args = ap.parse_args(argv)
    found, seen = [], set()
    for c in candidates(args.programs or lo.shipped_programs()):
        with open(c[0], "rb") as f:
            digest = hashlib.sha1(f.read()).hexdigest()
        if digest not in seen:          # LinuxCNC ships some programs twice
            seen.add(digest)
            found.append(c)
    found.sort(key=lambda c: -c[2])
    print("| program | blocks | moves | programmed [s] | wall [s] | max error [µm] | status | feed warnings | ignored |")
    print("|---|---:|---:|---:|---:|---:|---|---:|---|")
    for path, blocks, moves in found[:args.most]:
        r, wall, _ = run(path)
        short = path.replace("/usr/share/doc/linuxcnc/examples/sample-configs/", "…/sample-configs/")
        short = short.replace("/usr/share/linuxcnc/ncfiles/", "ncfiles/")
        short = short.split("/tests/trajectory-planner/circular-arcs/nc_files/")[-1]
        if "error" in r:
            print(f"| `{short}` | {blocks} | {moves} | | {wall:.2f} | | error: {r['error']} | | |")
            continue
        err = r.get("max_path_error_um")
        err = "" if err is None else f"{err:.1f}"
        print(f"| `{short}` | {blocks} | {moves} | {r['programmed_time_s']:.1f} | {wall:.2f} | {err} | "
              f"{r['status']} | {r.get('warning_count', 0)} | {ignored_text(r)} |", flush=True)


if __name__ == "__main__":
    main()
