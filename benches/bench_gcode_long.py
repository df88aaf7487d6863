"""Benchmark: long part programs end to end through ``axislab contour`` (issue 12, item 5).

    python benches/bench_gcode_long.py            # 1 min, 10 min and 1 h of machine time
    python benches/bench_gcode_long.py --quick    # 1 min and 10 min only

Each program is generated deterministically: a pocketing pattern in mm (concentric rounded rectangles of
short G1 lines, as CAM output is, with G3 quarter arcs at the corners and a G1 Z step down every ten
passes) at 100 000 blocks an hour, so that every program has the same density of blocks. Each runs on a
3-axis machine (x, y, z: the thesis's axis of examples/ubc-gcode.toml, 1000 BLU/mm, Δt = 16 ms,
ΔT = 0.5 ms) in its own ``axislab contour SCENARIO --json`` subprocess, which reports its wall time and
peak resident memory (``ru_maxrss`` of the children). Aims (issue 12): the 1-hour program in at most
15 s and 2 GiB, and simulated seconds per wall second within 20 % across the three. The 1-minute
program's path error is also checked against the exhaustive search (every point against every segment)
on every 20th row. The fixed cost of a process (Python's start, the imports, the scenario's units) is
measured on a 0.6 s program and the rates are also printed without it: it is what keeps the 1-minute
program's rate below the others'.
"""

import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
AXIS = ROOT / "python" / "axislab" / "data" / "examples" / "ubc-gcode.toml"
BLOCKS_PER_HOUR = 100_000
FEED = 1500.0            # mm/min before scaling to the programmed time

SCENARIO = """title = "bench_gcode_long: {minutes:g} min pocketing program on a 3-axis machine in mm"

{machine}
[[axis]]
name = "x"

[[axis]]
name = "y"

[[axis]]
name = "z"

[[path]]
kind = "gcode"
name = "pocket {minutes:g} min"
file = "{program}"
blu_per_mm = 1000
chord_tolerance = "0.01 mm"

[[controller]]
kind = "simple_servo"
"""


def machine_section():
    """The [machine], [axis_defaults] and filter tables of examples/ubc-gcode.toml, as written there."""
    text = AXIS.read_text()
    return text[text.index("[machine]"):text.index("[[axis]]")]


def pocket(minutes):
    """G-code text of a pocketing program of ``minutes`` of machine time and its block count."""
    blocks = max(1, round(BLOCKS_PER_HOUR * minutes / 60))
    seg, r = 0.9, 5.0                       # tessellation step and corner radius [mm]
    moves = []                              # (text without F, length [mm])
    x, y, z = 0.0, 0.0, 0.0
    w0, h0, passes = 100.0, 60.0, 0
    while len(moves) < blocks:
        off = 2.0 * (passes % 10)
        if passes % 10 == 0 and passes:
            z -= 0.5
            moves.append((f"G1 Z{z:.4f}", 0.5))
        w, h = w0 - 2 * off, h0 - 2 * off
        x0, y0 = off, off
        # Start of the straight bottom side, then the sides with quarter arcs at the corners (CCW).
        corners = [((x0 + r, y0), (x0 + w - r, y0), (x0 + w - r, y0 + r)),
                   ((x0 + w, y0 + r), (x0 + w, y0 + h - r), (x0 + w - r, y0 + h - r)),
                   ((x0 + w - r, y0 + h), (x0 + r, y0 + h), (x0 + r, y0 + h - r)),
                   ((x0, y0 + h - r), (x0, y0 + r), (x0 + r, y0 + r))]
        first = corners[0][0]
        if (x, y) != first:
            moves.append((f"G1 X{first[0]:.4f} Y{first[1]:.4f}", math.dist((x, y), first)))
            x, y = first
        for (a, b, c) in corners:
            n = max(1, round(math.dist(a, b) / seg))
            for k in range(1, n + 1):
                px, py = a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n
                moves.append((f"G1 X{px:.4f} Y{py:.4f}", math.dist(a, b) / n))
            x, y = b
            # The quarter arc from b about c to the start of the next side.
            nx, ny = _turn(b, c)
            moves.append((f"G3 X{nx:.4f} Y{ny:.4f} I{c[0] - x:.4f} J{c[1] - y:.4f}", math.pi / 2 * r))
            x, y = nx, ny
        passes += 1
    moves = moves[:blocks]
    minutes_at_feed = sum(length for _, length in moves) / FEED
    feed = FEED * minutes_at_feed / minutes
    lines = ["G21 G90 G17", "G0 X0 Y0 Z0", f"F{feed:.6f}"]
    lines += [text for text, _ in moves]
    return "\n".join(lines) + "\n", len(moves), feed


def _turn(b, c):
    """End of the counter-clockwise quarter arc from ``b`` about centre ``c``."""
    vx, vy = b[0] - c[0], b[1] - c[1]
    return c[0] - vy, c[1] + vx


def run_cli(scenario):
    """``axislab contour SCENARIO --json`` in a fresh process: (wall s, peak RSS bytes, envelope)."""
    code = ("import resource, subprocess, sys, time\n"
            "t0 = time.perf_counter()\n"
            "p = subprocess.run([sys.executable, '-m', 'axislab', 'contour', sys.argv[1], '--json'],"
            " capture_output=True, text=True)\n"
            "t = time.perf_counter() - t0\n"
            "rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss\n"
            "print(t, rss * 1024, p.returncode)\n"
            "sys.stdout.write(p.stdout)\n"
            "sys.stderr.write(p.stderr)\n")
    p = subprocess.run([sys.executable, "-c", code, str(scenario)], capture_output=True, text=True)
    head, _, body = p.stdout.partition("\n")
    wall, rss, rc = head.split()
    if int(rc) == 2:                      # refused: the message names the budget or the block
        return float(wall), int(rss), p.stderr.strip().splitlines()[-1]
    if int(rc) not in (0, 3):
        raise SystemExit(f"axislab contour {scenario} failed ({rc}):\n{p.stderr[-2000:]}")
    return float(wall), int(rss), json.loads(body)


def agreement(scenario, stride=20):
    """Largest difference [BLU] between the indexed and the exhaustive path error on every ``stride``-th
    row of the scenario's run, against the slave reference and the master polyline, and the rows checked."""
    from axislab import _core
    from axislab.contour import contour_report

    run = contour_report(scenario).results[0]
    pos = np.ascontiguousarray(run.position[::stride], float)
    worst = 0.0
    for path, indexed in ((run.slave_reference, run.path_error), (run.master, run.path_error_master)):
        exhaustive = _core.distance_to_polyline(pos, np.ascontiguousarray(path, float), exhaustive=True)
        worst = max(worst, float(np.max(np.abs(indexed[::stride] - exhaustive))))
    return worst, len(pos)


def write_program(tmp, machine, mins):
    """The program of ``mins`` minutes and its scenario in ``tmp``: (scenario path, blocks, feed)."""
    text, blocks, feed = pocket(mins)
    prog = tmp / f"pocket-{mins:g}min.ngc"
    prog.write_text(text)
    scen = tmp / f"pocket-{mins:g}min.toml"
    scen.write_text(SCENARIO.format(minutes=mins, machine=machine, program=prog.name))
    return scen, blocks, feed


def main():
    quick = "--quick" in sys.argv[1:]
    minutes = (1, 10) if quick else (1, 10, 60)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        machine = machine_section()
        # The fixed cost of a run: Python's start, the imports, the scenario's units, for a program of
        # 0.6 s (17 blocks), best of three. Not part of the aims; it explains the rate of short programs.
        start_scen = write_program(tmp, machine, 0.01)[0]
        start = min(run_cli(start_scen)[0] for _ in range(3))
        print(f"start-up (a 0.6 s program, best of 3): {start:.2f} s", flush=True)
        for mins in minutes:
            scen, blocks, feed = write_program(tmp, machine, mins)
            wall, rss, env = run_cli(scen)
            if isinstance(env, str):
                print(f"{mins:>3} min program: {blocks} blocks at F{feed:.0f} mm/min: refused after {wall:.2f} s "
                      f"(peak RSS {rss / 2**30:.2f} GiB): {env}", flush=True)
                continue
            res = env["results"][0]
            simulated = res["steps"] * 0.5e-3
            rows.append((mins, blocks, feed, wall, rss, res, simulated))
            print(f"{mins:>3} min program: {blocks} blocks at F{feed:.0f} mm/min, programmed "
                  f"{res['programmed_time_s']:.1f} s, simulated {simulated:.1f} s ({res['steps']} steps), "
                  f"status {res['status']}; wall {wall:.2f} s, {simulated / wall:.0f} simulated s per wall s "
                  f"({simulated / max(wall - start, 1e-9):.0f} after the start-up), "
                  f"peak RSS {rss / 2**30:.2f} GiB, max path error {res['max_path_error_blu']:.2f} BLU",
                  flush=True)
            if mins == 1:
                t0 = time.perf_counter()
                worst, n = agreement(scen)
                print(f"    1-minute path error against the exhaustive search on {n} rows (every 20th): "
                      f"largest difference {worst:.3g} BLU (aim <= 1e-9) [{time.perf_counter() - t0:.1f} s]",
                      flush=True)
    rates = [sim / wall for *_, wall, _, _, sim in rows]
    spread = max(rates) / min(rates) - 1
    print(f"simulated s per wall s: {', '.join(f'{r:.0f}' for r in rates)}; spread {spread:.0%} "
          f"(aim <= 20 %: {'met' if spread <= 0.2 else 'NOT met'})")
    net = [sim / max(wall - start, 1e-9) for *_, wall, _, _, sim in rows]
    print(f"after the {start:.2f} s start-up: {', '.join(f'{r:.0f}' for r in net)}; spread "
          f"{max(net) / min(net) - 1:.0%}")
    if not quick and rows[-1][0] == 60:
        mins, blocks, feed, wall, rss, res, sim = rows[-1]
        print(f"1-hour program: {wall:.1f} s (aim <= 15 s: {'met' if wall <= 15 else 'NOT met'}), "
              f"{rss / 2**30:.2f} GiB (aim <= 2 GiB: {'met' if rss <= 2 * 2**30 else 'NOT met'}), "
              f"status {res['status']}")


if __name__ == "__main__":
    os.environ.setdefault("PYTHONDONTWRITEBYTECODE", "1")
    main()
