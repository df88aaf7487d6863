"""``axislab locate``: the optical hole locator of Oei (1996) ch. 7 against the lamp's intensity.

Prints every hole's measured centre and width and every web (Table 7.1's "separation") per intensity and
method, with the errors against the true casing; ``--json`` for scripts; ``--out DIR`` for the signals with
their thresholds and the errors against intensity (all written into a temporary folder, then moved in).
"""

from __future__ import annotations

import math

from axislab.cli._legacy import _emit, _figures

_IN = 0.0254


def _f(digits):
    """A formatter: NaN (not measured) as "-", inf (lost at some intensity) as "inf"."""
    def fmt(x):
        if x is None or (isinstance(x, float) and math.isnan(x)):
            return "-"
        if isinstance(x, float) and math.isinf(x):
            return "inf"
        return f"{x:.{digits}f}"
    return fmt


HOLE_COLUMNS = [
    ("method", "method", str), ("I", "intensity", lambda x: f"{x:g}"), ("hole", "hole", str),
    ("centre [in]", "centre_in", _f(5)), ("width [in]", "width_in", _f(5)),
    ("centre err [in]", "centre_error_in", _f(5)), ("width err [in]", "width_error_in", _f(5)),
    ("threshold [V]", "threshold_v", _f(2)), ("gain [V]", "gain_v", _f(2)),
    ("status", "status_text", str),
]

SEPARATION_COLUMNS = [
    ("method", "method", str), ("I", "intensity", lambda x: f"{x:g}"), ("holes", "holes_text", str),
    ("web [in]", "gap_in", _f(5)), ("web err [in]", "gap_error_in", _f(5)),
    ("pitch [in]", "pitch_in", _f(5)), ("pitch err [in]", "pitch_error_in", _f(5)),
]

TABLE_COLUMNS = [
    ("source", "source", str), ("I or lamp", "setting", str), ("x hole", "x_hole", _f(4)),
    ("x separation", "x_separation", _f(4)), ("z hole", "z_hole", _f(4)), ("z separation", "z_separation", _f(4)),
]


def _thesis_rows():
    from axislab.locate import TABLE_7_1

    out = []
    for mv in (500, 560, 580):
        rs = [r for r in TABLE_7_1 if r[0] == mv]
        mean = [sum(r[k] for r in rs) / len(rs) for k in range(2, 6)]
        out.append({"source": "Table 7.1", "setting": f"{mv} mV",
                    **dict(zip(("x_hole", "x_separation", "z_hole", "z_separation"), mean))})
    return out


def cmd_locate(args):
    """Scan the casing at each intensity and measure its holes with each method."""
    from axislab.cli._legacy import table
    from axislab.locate import intensity_study
    from axislab.locate.scenario import read

    s = read(args.scenario)
    st = intensity_study(s.casing, s.intensities, sensor=s.sensor, circuit=s.circuit, lines=s.lines,
                         methods=s.methods, seed=s.seed, autorange_target=s.autorange_target)
    se, c = s.sensor, s.circuit
    lines = [s.title,
             f"casing: {len(s.casing.holes)} holes; probe: aperture {se.aperture / _IN:.4f} in at "
             f"{se.standoff / _IN:.4f} in, cone half-angle {math.degrees(se.half_angle):.3g}°, {se.profile} spot "
             f"{se.spot_diameter / _IN:.4f} in",
             f"circuit: gain {c.gain:g} V at full exposure and I = 1, 0-{c.saturation:g} V ({c.response}), "
             f"dark {c.dark:g} V, noise {c.noise:g} V rms" + (", inverted" if c.inverted else "")]
    line_info = []
    for li, line in enumerate(st.lines):
        ms = [m for (l, _, _), m in st.measurements.items() if l == li]
        holes = [h.hole for h in ms[0].holes]
        other = "z" if line.axis == "x" else "x"
        line_info.append({"line": li, "axis": line.axis, "at_in": ms[0].at / _IN, "start_in": line.start / _IN,
                          "stop_in": line.stop / _IN, "step_in": line.step / _IN, "holes": holes})
        rows = []
        for m in st.methods:
            for r in st.rows:
                if r.line == li and r.method == m:
                    d = r.as_dict()
                    d["status_text"] = r.status + (" (saturated)" if r.saturated and r.status == "ok" else "")
                    rows.append(d)
        lines += ["", f"line {li}: {line.axis} scan at {other} = {ms[0].at / _IN:.4f} in, {line.start / _IN:.4f} to "
                      f"{line.stop / _IN:.4f} in in steps of {line.step / _IN:.4g} in; holes "
                      + ", ".join(map(str, holes)), table(rows, HOLE_COLUMNS)]
        seps = []
        for m in st.methods:
            for sp in st.separations:
                if sp.line == li and sp.method == m:
                    d = sp.as_dict()
                    d["holes_text"] = "-".join(map(str, sp.holes))
                    seps.append(d)
        if seps:
            lines += ["webs between neighbours (Table 7.1's 'separation') and centre-to-centre pitch:",
                      table(seps, SEPARATION_COLUMNS)]
    like = {m: st.like_table_7_1(m) for m in st.methods}
    variation = []
    for m in st.methods:
        for li, line in enumerate(st.lines):
            for hole in line_info[li]["holes"]:
                variation.append({"method": m, "line": li, "axis": line.axis, "hole": hole,
                                  "centre_in": st.variation(m, "centre", line.axis, hole) / _IN,
                                  "width_in": st.variation(m, "width", line.axis, hole) / _IN})
    if {"x", "z"} <= {line.axis for line in st.lines}:
        rows = _thesis_rows() + [{"source": m, "setting": f"I = {r['intensity']:g}", **r}
                                 for m in st.methods for r in like[m]]
        lines += ["", "hole 0 (the 'upper left hole') beside Table 7.1 [in] (nominal 0.036, 0.015, 0.106, 0.050):",
                  table(rows, TABLE_COLUMNS)]
    lines += ["", "spread of hole 0's centre and width over the intensities [in] (inf: lost at some intensity):"]
    for v in variation:
        if v["hole"] == 0:
            lines.append(f"  {v['method']:<22} {v['axis']}: centre {_f(5)(v['centre_in'])}, "
                         f"width {_f(5)(v['width_in'])}")
    payload = {
        "scenario": str(args.scenario), "title": s.title,
        "model": {"aperture_in": se.aperture / _IN, "standoff_in": se.standoff / _IN,
                  "half_angle_deg": math.degrees(se.half_angle), "profile": se.profile,
                  "spot_diameter_in": se.spot_diameter / _IN, "gain_v": c.gain, "saturation_v": c.saturation,
                  "dark_v": c.dark, "noise_v": c.noise, "response": c.response, "inverted": c.inverted,
                  "autorange_target": s.autorange_target, "seed": s.seed},
        "holes": [{"hole": i, "centre_in": [x / _IN for x in h.centre], "size_in": [x / _IN for x in h.size]}
                  for i, h in enumerate(s.casing.holes)],
        "lines": line_info, "intensities": list(s.intensities), "methods": list(s.methods),
        "rows": [r.as_dict() for r in st.rows],
        "separations": [sp.as_dict() for sp in st.separations],
        "like_table_7_1": like, "table_7_1": _thesis_rows(), "variation": variation,
    }
    text = "\n".join(lines)
    if args.out:
        figs = {}
        for li, line in enumerate(st.lines):
            for intensity in st.intensities:
                figs[f"signal-{li}-{line.axis}-I{intensity:g}"] = st.signal_figure(li, intensity)
            figs[f"errors-{li}-{line.axis}"] = st.error_figure(li)
        text += _figures(args, figs)
    _emit(args, payload, text)
    return 0


def add_parser(sub, common):
    """Register ``axislab locate`` on the top-level subparsers ``sub``."""
    p = sub.add_parser("locate", help="optical hole locator: edges against lamp intensity (Oei 1996, ch. 7)",
                       description="Sweep a backlit casing past a fibre-optic probe and a phototransistor at "
                                   "each lamp intensity and measure its holes: the thesis's fixed half-range "
                                   "threshold (section 7.2, Table 7.1) beside a threshold at half each hole's "
                                   "own swing, with and without the gain kept in range.")
    p.add_argument("scenario", help="locate scenario TOML (see examples/locate-casing.toml)")
    common(p)
    p.set_defaults(func=cmd_locate)
    return p
