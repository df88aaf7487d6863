"""Start-up: the whole main job and ``axislab --help`` against ``python -c "import numpy, pint"``.

The main job, ``axislab contour examples/ubc-corner-500rpm.toml --json``, needs numpy (the runs' arrays)
and pint (the scenario's units) and nothing heavier: its six simulations take about 2 ms, so what it costs
is start-up. The aims (issue 11): the main job within 1.5x, ``--help`` within 1.2x of importing numpy
and pint, measured in the same run. Each command is a fresh process; the best and the median of
``--reps`` runs are printed.

    python benches/bench_startup.py            # ~30 s
    python benches/bench_startup.py --reps 5
"""

import argparse
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "ubc-corner-500rpm.toml"


def _axislab():
    exe = shutil.which("axislab")
    return [exe] if exe else [sys.executable, "-m", "axislab"]


def _times(argv, reps):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        p = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=ROOT)
        out.append(time.perf_counter() - t0)
        if p.returncode not in (0, 3):
            raise SystemExit(f"{' '.join(map(str, argv))} failed: {p.stderr.decode()[-400:]}")
    return min(out), statistics.median(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=15)
    args = ap.parse_args()
    cases = [
        ("python -c 'import numpy, pint'", [sys.executable, "-c", "import numpy, pint"]),
        ("axislab contour <main job> --json", _axislab() + ["contour", str(EXAMPLE), "--json"]),
        ("axislab --help", _axislab() + ["--help"]),
        ("python -c 'pass' (interpreter alone)", [sys.executable, "-c", "pass"]),
    ]
    # One warm-up each, so that pint's cached registry and the OS file cache are as a user's second run.
    for _, argv in cases:
        _times(argv, 1)
    # Interleave the repetitions so that a load change on the machine hits every case alike.
    results = {name: [] for name, _ in cases}
    for _ in range(args.reps):
        for name, argv in cases:
            results[name].append(_times(argv, 1)[0])
    base = min(results[cases[0][0]])
    print(f"{'command':<40} {'best [s]':>9} {'median [s]':>11} {'best / numpy+pint':>18}")
    for name, ts in results.items():
        print(f"{name:<40} {min(ts):9.3f} {statistics.median(ts):11.3f} {min(ts) / base:18.2f}")
    print(f"\nmachine: {os.cpu_count()} cores; python {sys.version.split()[0]}; aims: main job <= 1.5, --help <= 1.2")


if __name__ == "__main__":
    main()
