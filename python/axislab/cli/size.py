"""``axislab size AXIS.toml``: rank a motor catalogue for an axis (Pasch 1984, ch. 2).

Prints a table of every motor at its best ratio (or lead, or pulley) with the checks of
:mod:`axislab.sizing.checks`, or JSON with ``--json`` (a ``motors`` list); ``--out DIR`` writes Fig 3
and Fig 12 for the scenario's mass and distance and ``a*`` against ``r*`` with the chosen ratios
marked, all into a temporary folder first and then moved in. The scenario keys are in
:mod:`axislab.sizing.scenario` and ``docs/sizing.md``.
"""

from __future__ import annotations

import json
import math
import os
import sys

from axislab import plot

COLUMNS_HELP = "r* = r/r'; use = required/available; J ratio = (M r² + J_s)/J_m"


def _pct(x):
    return "-" if x is None else f"{100 * x:.0f}"


def _g(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.{digits}g}"


def _status(res):
    if res.feasible:
        return "ok"
    failed = [c.name.replace("_", " ") for c in res.checks if c.passed is False]
    return "no: " + (", ".join(failed) if failed else "loads exceed torque")


COLUMNS = [
    ("#", "rank", str), ("motor", "motor", str), ("ratio", "option", str), ("r*", "r_star", lambda x: f"{x:.2f}"),
    ("a [g]", "acceleration_g", lambda x: _g(x)), ("move [s]", "move_time_s", lambda x: _g(x, 4)),
    ("peak %", "peak_torque_use", _pct), ("RMS %", "rms_torque_use", _pct), ("speed %", "speed_use", _pct),
    ("J ratio", "inertia_ratio", lambda x: _g(x)), ("I²R [W]", "dissipation_W", lambda x: _g(x)),
]


def _table(rows):
    """``axislab.cli.table`` with a left-aligned status column appended (it right-aligns numbers)."""
    from axislab.cli._legacy import table

    lines = table(rows, COLUMNS).split("\n")
    status = ["status", "-" * max(6, *(len(r["status"]) for r in rows))] + [r["status"] for r in rows]
    return "\n".join(f"{ln}  {st}" for ln, st in zip(lines, status))


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    return x


def _spec_lines(scen):
    from axislab.sizing.spec import G

    sp = scen.spec
    ld, mv = sp.load, sp.move
    parts = [f"M = {ld.mass:.4g} kg", f"d = {mv.distance:g} m"]
    notes = []
    if mv.mode == "acceleration":
        p = mv.profile()
        parts += [f"a = {mv.acceleration / G:.3g} g", f"v = {mv.speed:g} m/s"]
        notes.append(f"specified move: {p.move_time:.4g} s" + (" (triangular)" if p.triangular else ""))
        if p.triangular:
            notes.append(p.note(mv.speed))
    else:
        parts.append(f"t = {mv.time:g} s")
    if mv.duty_cycle is not None:
        parts.append(f"duty cycle {mv.duty_cycle:g}")
    elif mv.dwell:
        parts.append(f"dwell {mv.dwell:g} s")
    cat = scen.catalogue
    src = f"{len(cat)} motors from {cat.path}"
    if cat.skipped:
        src += f" ({len(cat.skipped)} rows skipped for missing " + ", ".join(
            sorted({k for s in cat.skipped for k in s.missing})) + ")"
    trans = "any ratio (continuous)" if scen.options is None else ", ".join(o.label for o in scen.options)
    return [", ".join(parts), *notes, f"transmissions: {trans}", src]


def _figures(scen, results, out):
    from axislab.cli._legacy import write_atomically
    from axislab.sizing import charts

    sp = scen.spec
    top = [r.motor.name for r in results[:5]]
    speeds = [sp.move.speed] if sp.move.speed else None
    w = max((r.motor.max_speed for r in results[:1]), default=None)
    figs = {
        "fig3-catalogue": charts.fig3_catalogue(scen.catalogue, sp.load.mass, top_speeds=speeds, w_max=w,
                                                highlight=top),
        "fig12-velocity-limited": charts.fig12_velocity_limited(scen.catalogue, sp.load.mass, sp.move.distance,
                                                                highlight=top),
        "ratio-choice": charts.ratio_choice_chart(results),
    }

    def write(tmp):
        return [plot.save(fig, os.path.join(tmp, f"{name}.png")) for name, fig in figs.items()]

    write_atomically(out, write)
    return sorted(f"{n}.png" for n in figs)


def cmd_size(args):
    """Rank the catalogue of a sizing scenario: the table, or JSON, and the charts into ``--out``.

    Examples
    --------
    >>> import argparse
    >>> cmd_size(argparse.Namespace(scenario="no-such.toml", json=False, out=None, top=0))
    Traceback (most recent call last):
    ...
    axislab.exceptions.ScenarioError: scenario = 'no-such.toml': expected an existing TOML file
    """
    from axislab.sizing import rank_motors
    from axislab.sizing import scenario as sc

    scen = sc.read(args.scenario)
    results = rank_motors(scen.catalogue, scen.spec, scen.options)
    rows = []
    for r in results:
        s = r.summary()
        s["status"] = _status(r)
        rows.append(s)
    written = _figures(scen, results, args.out) if args.out else []
    if args.json:
        payload = {"scenario": str(args.scenario), "title": scen.title, "mode": scen.spec.move.mode,
                   "transmission": scen.kind, "catalogue": scen.catalogue.path,
                   "skipped": [{"line": s.line, "model": s.model, "missing": list(s.missing)}
                               for s in scen.catalogue.skipped],
                   "motors": [{k: v for k, v in s.items() if k != "status"} for s in rows]}
        if scen.spec.move.mode == "acceleration":
            p = scen.spec.move.profile()
            payload["profile"] = {"move_time_s": p.move_time, "peak_speed_m_s": p.peak_speed,
                                  "triangular": p.triangular, "note": p.note(scen.spec.move.speed)}
        json.dump(_clean(payload), sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    shown = rows[: args.top] if args.top else rows
    lines = [scen.title] if scen.title else []
    lines += _spec_lines(scen)
    lines += [_table(shown), COLUMNS_HELP]
    if len(shown) < len(rows):
        lines.append(f"({len(rows) - len(shown)} more motors not shown; --top 0 shows all)")
    for r in results[: len(shown)]:
        if not r.feasible:
            lines.append(f"  {r.rank}. {r.motor.name}: " + "; ".join(r.reasons))
    if written:
        lines.append(f"plots written to {args.out}: " + ", ".join(written))
    print("\n".join(lines))
    return 0


def add_parser(sub, common):
    """Register ``axislab size`` on the top-level subparsers ``sub``; ``common`` adds --json/--out/--debug.

    Examples
    --------
    >>> import argparse
    >>> from axislab.cli import _common
    >>> sub = argparse.ArgumentParser(prog="axislab").add_subparsers()
    >>> add_parser(sub, _common).parse_args(["axis.toml", "--json", "--top", "5"]).top
    5
    """
    p = sub.add_parser("size", help="rank motors and transmission ratios for an axis (Pasch 1984, ch. 2)",
                       description="Rank a motor catalogue for an axis: each motor at its best ratio, with "
                                   "peak and RMS torque, speed, inertia ratio and I²R checks "
                                   "(Pasch 1984, ch. 2; see docs/sizing.md).")
    p.add_argument("scenario", help="sizing scenario TOML (see examples/mit-robot-axis.toml)")
    p.add_argument("--top", type=int, default=0, metavar="N", help="show only the first N motors (0: all)")
    common(p)
    p.set_defaults(func=cmd_size)
    return p
