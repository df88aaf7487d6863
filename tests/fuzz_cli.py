"""A bad-input campaign against every subcommand: each example mutated in its values, types, encoding,
nesting and sizes, and in its output folder; every case must end as a person would want.

Run standalone for a larger budget (docs/cli.md)::

    python tests/fuzz_cli.py --cases 3000 --seed 7

A case passes when the command exits 0 or 3 on input that may be valid, and 2 on input that cannot be;
never 1 (an internal error); with exactly one line ``axislab: error: ...`` on stderr for exit 2, never a
traceback; and within 10 s. ``tests/test_fuzz.py`` runs a fixed sample of the cases in CI.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import io
import json
import os
import pathlib
import random
import re
import shutil
import signal
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
LIMIT_S = 10.0

# Every example and the command lines that read it ("{}" is the file).
TARGETS = {
    "ubc-corner-500rpm.toml": [["contour", "{}"]],
    "ubc-circle-3hz.toml": [["contour", "{}"]],
    "ubc-disturbance.toml": [["contour", "{}"]],
    "ubc-mismatched-gains.toml": [["contour", "{}"]],
    "ubc-gcode.toml": [["contour", "{}"]],
    "compare-thesis.toml": [["compare", "{}"]],
    "sweep-corner.toml": [["sweep", "{}", "--quiet"]],
    "tune-corner.toml": [["tune", "{}", "--quiet"]],
    "bender-design.toml": [["design", "loop", "{}"], ["design", "discretize", "{}"], ["design", "card", "{}"]],
    "bender-tach-response.csv": [["design", "identify", "{}", "--real-poles", "1", "--complex-poles", "1",
                                  "--complex-zeros", "1"]],
    "mit-robot-axis.toml": [["size", "{}"]],
    "hybrid-actuator.toml": [["actuator", "{}"]],
    "bend-45.toml": [["bend", "{}"]],
    "bend-learning.toml": [["bend", "{}"]],
    "bend-compare.toml": [["bend", "{}"]],
    "clamp-magnet.toml": [["magnet", "{}"]],
    "clamp-magnet-thesis-curve.toml": [["magnet", "{}"]],
    "size-pasch-hybrid.toml": [["size", "{}"]],
    "bender-slow-pole.toml": [["design", "loop", "{}"]],
    "bender-eq42.toml": [["design", "discretize", "{}"]],
    "locate-casing.toml": [["locate", "{}"]],
    "gcode/corner.ngc": [["contour", "@ubc-gcode.toml"]],   # the program, read through its scenario
}

# Values put in place of a value: (TOML text, True if no key can accept it).
VALUES = [
    ('"x"', False), ('"9**9**9 ms"', True), ('"2**100000 m"', True), ('"1e400 s"', True), ('"((((((((((1))))))))))"', True),
    ("1e300", False), ("-1e300", False), ("1e-300", False), ("nan", True), ("inf", True), ("-inf", True),
    ("0", False), ("-1", False), ("1" + "0" * 400, True), ("true", False), ("[]", False), ("{}", False),
    ("[1, 2, 3]", False), ('"10 parsec"', False), ('""', False), ('"\\u0000"', False), ("1000000000", False),
    ("-0.0", False), ('"nan s"', True), ('"inf BLU"', True), ("[" * 3000 + "]" * 3000, True),
]

# Whole-file changes: (name, function of the original bytes, True if it can only be refused).
FILE_CHANGES = [
    ("bom", lambda b: b"\xef\xbb\xbf" + b, False),
    ("latin-1 byte", lambda b: b.replace(b"\n", b" \xe9\n", 1), True),
    ("nul bytes", lambda b: b[: len(b) // 2] + b"\x00\x00" + b[len(b) // 2:], True),
    ("utf-16", lambda b: b.decode("utf-8").encode("utf-16"), True),
    ("empty", lambda b: b"", True),
    ("truncated", lambda b: b[: len(b) // 3], False),
    ("crlf", lambda b: b.replace(b"\n", b"\r\n"), False),
    ("unknown key", lambda b: b + b"\nno_such_key_anywhere = 1\n", True),
    ("deep nesting", lambda b: b + b"\ndeep = " + b"[" * 5000 + b"]" * 5000 + b"\n", True),
    ("binary", lambda b: bytes(range(256)) * 4, True),
]

_ASSIGN = re.compile(rb"^(\s*[A-Za-z_][\w.\-]*\s*=\s*)([^#\n]+?)(\s*(#.*)?)$", re.M)
_QUANTITY_LIKE = re.compile(rb'^"?[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?(\s*[A-Za-z\xc2\xb0\xce\xbc*/^0-9_()\s]*)?"?$')


def _refused(value, refuse, original):
    """Whether ``value`` in place of ``original`` can only be refused: a string that is not a quantity
    (``"9**9**9 ms"``) is a fine name or title, so it must be refused only where a number or a quantity
    stood."""
    if value.startswith('"'):
        return refuse and bool(_QUANTITY_LIKE.match(original.strip()))
    return refuse


def cases(seed, n):
    """``n`` cases drawn with ``seed``: (label, example, command, how to build the input, must refuse)."""
    rng = random.Random(seed)
    pool = []
    for example, commands in TARGETS.items():
        data = (EXAMPLES / example).read_bytes()
        spots = [m for m in _ASSIGN.finditer(data)] if example.endswith(".toml") else []
        for cmd in commands:
            for m in spots:
                for value, refuse in VALUES:
                    key = m.group(1).decode().split("=")[0].strip()
                    pool.append((f"{example} {key} = {value[:20]}", example, cmd, ("value", m.start(2), m.end(2),
                                 value.encode()), _refused(value, refuse, m.group(2))))
            for name, _, refuse in FILE_CHANGES:
                # After its end marker (%, M2) a G-code program may hold anything: RS-274 ignores it.
                if example.endswith(".ngc") and name in ("unknown key", "deep nesting"):
                    refuse = False
                pool.append((f"{example}: {name}", example, cmd, ("file", name), refuse))
            pool.append((f"{example}: a folder", example, cmd, ("folder",), True))
            for bad in ("file", "input", "empty"):
                pool.append((f"{example}: --out {bad}", example, cmd, ("out", bad), True))
    for flags, refuse in [(["bend", "--parts", "0"], True), (["bend", "--parts", "-3"], True),
                          (["bend", "--angle", "nan"], True), (["bend", "--tolerance", "0"], True),
                          (["bend", "--max-iterations", "0"], True), (["bend", "--parts", "100000000000"], True),
                          (["bend", "--spread", "-1"], True), (["bend", "--angle", "1e300"], True),
                          (["size", "@mit-robot-axis.toml", "--top", "-1"], True),
                          (["design", "identify", "@bender-tach-response.csv", "--real-poles", "-1"], True),
                          (["design", "identify", "@bender-tach-response.csv", "--complex-poles", "100000"], True),
                          (["design", "identify", "@bender-tach-response.csv"], False),
                          (["contour", "@ubc-corner-500rpm.toml", "--controller", "nope"], True),
                          (["contour", "@ubc-corner-500rpm.toml", "--parquet"], True)]:
        pool.append((" ".join(flags), None, flags, ("flags",), refuse))
    rng.shuffle(pool)
    # Whole-file, folder, output and flag cases (a few hundred) come first up to 40 % of the budget, then
    # changed values; a budget larger than the pool runs all of it.
    fixed = [c for c in pool if c[3][0] != "value"]
    values = [c for c in pool if c[3][0] == "value"]
    k = min(len(fixed), max(n - len(values), int(0.4 * n)))
    return fixed[:k] + values[: n - k]


def _materialise(case, tmp):
    """Write the case's input into ``tmp``; returns the command line."""
    label, example, cmd, how, _ = case
    work = pathlib.Path(tmp)
    shutil.copytree(EXAMPLES, work / "examples", dirs_exist_ok=True)
    argv = []
    for a in cmd:
        if a.startswith("@"):
            argv.append(str(work / "examples" / a[1:]))
        elif a == "{}":
            argv.append(str(work / "examples" / example))
        else:
            argv.append(a)
    if example is None:
        return argv
    target = work / "examples" / example
    original = target.read_bytes()
    kind = how[0]
    if kind == "value":
        _, start, end, value = how
        target.write_bytes(original[:start] + value + original[end:])
    elif kind == "file":
        change = dict((n, f) for n, f, _ in FILE_CHANGES)[how[1]]
        target.write_bytes(change(original))
    elif kind == "folder":
        target.unlink()
        target.mkdir()
    elif kind == "out":
        scenario = argv[argv.index(str(target))] if str(target) in argv else argv[-1]
        where = {"file": str(work / "a-file"), "input": scenario, "empty": ""}[how[1]]
        (work / "a-file").write_text("not a folder")
        argv += ["--out", where]
    return argv


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def run_case(case):
    """Run one case in this process; returns (code, stderr, seconds)."""
    from axislab.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        argv = _materialise(case, tmp)
        err = io.StringIO()
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, LIMIT_S * 3)
        t0 = time.perf_counter()
        try:
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
                code = main(argv)
        except _Timeout:
            code = "hang"
        except SystemExit as e:  # argparse's own errors exit 2
            code = e.code
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
        return code, err.getvalue(), time.perf_counter() - t0


def verdict(case, code, stderr, seconds):
    """None if the case ended well, else what was wrong."""
    refuse = case[4]
    lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
    if code == "hang" or seconds > LIMIT_S:
        return f"took {seconds:.1f} s"
    if "Traceback" in stderr:
        return "traceback"
    if code == 1:
        return f"internal error: {stderr.strip()[-200:]}"
    if code == 2:
        msg = [ln for ln in lines if ln.startswith("axislab: error:")]
        if len(msg) != 1 or len([ln for ln in lines if not ln.startswith("usage:")]) != 1:
            return f"exit 2 without one message: {stderr.strip()[-200:]}"
        return None
    if refuse:
        return f"accepted (exit {code}) what must be refused"
    return None if code in (0, 3) else f"exit {code}"


def campaign(seed, n, stream=None):
    """Run ``n`` cases in this process; returns a list of (case label, command, verdict or None, code).

    With ``stream``, one line per case (its verdict, code and time) as it ends.
    """
    out = []
    for case in cases(seed, n):
        code, stderr, seconds = run_case(case)
        bad = verdict(case, code, stderr, seconds)
        out.append((case[0], case[2][0] if case[2][0] != "design" else " ".join(case[2][:2]), bad, code))
        if stream:
            print(f"{'FAIL' if bad else 'ok  '} {code!s:>4} {seconds:6.2f} s  {case[0]}" + (f"  -> {bad}" if bad else ""),
                  file=stream, flush=True)
    return out


def tally(results):
    """``{command: Counter(cases, clean, wrong)}``."""
    t = collections.defaultdict(collections.Counter)
    for _, cmd, bad, code in results:
        t[cmd]["cases"] += 1
        t[cmd]["refused (exit 2)" if code == 2 else "ran (exit 0/3)" if code in (0, 3) else "other"] += 1
        if bad:
            t[cmd]["wrong"] += 1
    return t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--log", metavar="FILE", help="write one line per case as it ends")
    args = ap.parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    log = open(args.log, "w") if args.log else None
    results = campaign(args.seed, args.cases, stream=log)
    t = tally(results)
    if args.json:
        print(json.dumps({"tally": {k: dict(v) for k, v in t.items()},
                          "failures": [(lbl, cmd, bad) for lbl, cmd, bad, _ in results if bad]}, indent=1))
    else:
        for cmd, c in sorted(t.items()):
            print(f"{cmd:<20} " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())))
        for lbl, cmd, bad, _ in results:
            if bad:
                print(f"FAIL {cmd}: {lbl}: {bad}")
    return 1 if any(bad for *_, bad, _ in results) else 0


if __name__ == "__main__":
    sys.exit(main())
