"""The sections of a locate report (docs/locate.md, Oei 1996 ch. 7): the casing with its true holes and
every method's located ones (zoomable X-Y), the location errors per method, Table 7.1 beside the model,
and each scan's signal along its line with the true holes shaded and every method's detected edges
marked. Lengths in inches, as in the thesis."""

from __future__ import annotations

import math

from axislab.plot import COLOURS, DASHES, style
from axislab.report.contour_page import TIME_COLUMNS
from axislab.report.decimate import envelope
from axislab.report.page import counter
from axislab.units import INCH

#: Marker of each method's located holes (its colour comes from :func:`style`).
SYMBOLS = {"half_range": "circle", "local_swing": "diamond", "local_swing_autorange": "square"}

#: Why Table 7.1's columns differ from the model's (docs/locate.md, "Table 7.1 beside the model").
TABLE_7_1_NOTE = (
    "The intensities 1.0, 1.2 and 1.4 were fitted to Table 7.1's x-hole column (500, 560 and 580 mV), so the "
    "x hole agrees by construction; the x separation is predicted and comes within 0.0009 in. The z columns "
    "are not reproduced: the thesis's z hole reads 0.010-0.030 in smaller than nominal while its x hole reads "
    "larger, and its z hole + separation (0.131, 0.137, 0.142 in) is neither constant nor the 0.156 in pitch. "
    "In any threshold model of a rigid plate with equal holes the two edge shifts cancel in hole + web, which "
    "stays at the pitch (the model's does, to 0.0001 in): the thesis's z rows carry an intensity-dependent "
    "error the given dimensions cannot produce (the z stage, a line off the hole's centre or hole ends that "
    "are not square; the text does not say which). The direction (holes grow, webs shrink with more light) "
    "is reproduced in all four columns.")



def sections(page, report, progress=None):
    """Add the locate report's sections to ``page``: the setup, the casing, the errors, Table 7.1, the scans.

    Parameters
    ----------
    page : axislab.report.page.Page
    report : axislab.locate.LocateReport
        From :func:`run`.
    progress : callable, optional
        ``progress(i, n, label)``, called after each figure.
    """
    st = report.study
    total = 1 + len(st.lines) * (1 + len(st.intensities))
    drawn = counter(progress, total)

    page.heading("Setup")
    page.pre(st.setup().table())
    page.heading("The casing: true and located holes")
    _casing(page, st)
    drawn("the casing")
    page.heading("Location errors per method")
    _summary(page, st)
    _rows(page, st)
    for li in range(len(st.lines)):
        _errors(page, st, li)
        drawn(f"line {li}: errors")
    _separations(page, st)
    page.heading("Hole 0 beside Table 7.1 (Oei 1996)")
    _table_7_1(page, st)
    page.heading("The scans")
    page.text("Each scan's output against the spot's position, the true holes shaded; each method's edges are "
              "marked where its threshold is crossed, joined by a line at that threshold. The autoranged scan "
              "(its gain switched first, section 7.3) is drawn below the fixed-gain one.", cls="note")
    for li, line in enumerate(st.lines):
        for intensity in st.intensities:
            _signal(page, st, li, intensity)
            drawn(f"line {li}: scan at I = {intensity:g}")


def _series(st):
    """``[(method, intensity)]`` in the order their located holes are drawn (and styled)."""
    return [(m, i) for m in st.methods for i in st.intensities]


def _located(st, method, intensity):
    """The located holes of one method at one intensity on every line, as ``(x, z, hole, line, edges)``
    [in]: the located centre on its scan line (the line's other coordinate) and the two edges found."""
    out = []
    for li, line in enumerate(st.lines):
        m = st.measurements[(li, intensity, method)]
        at = m.at / INCH
        for h in m.holes:
            if h.status != "ok":
                continue
            c, lo, hi = h.centre / INCH, h.rising / INCH, h.falling / INCH
            if line.axis == "x":
                out.append((c, at, h, li, ((lo, at), (hi, at))))
            else:
                out.append((at, c, h, li, ((at, lo), (at, hi))))
    return out


def _casing(page, st):
    """The casing in X-Y: the true holes (shaded) and centres, the scan lines, and for each method and
    intensity its located holes (centre marked, the two edges found joined along the scan line)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    hx, hz = [], []
    for h in st.casing.holes:
        (x0, x1), (z0, z1) = (tuple(v / INCH for v in h.extent(a)) for a in ("x", "z"))
        hx += [x0, x1, x1, x0, x0, None]
        hz += [z0, z0, z1, z1, z0, None]
    fig.add_trace(go.Scatter(x=hx, y=hz, mode="lines", fill="toself", name="true holes", hoverinfo="skip",
                             line=dict(color="#7aa6d6", width=1), fillcolor="rgba(46,145,229,0.15)"))
    cx = [h.centre[0] / INCH for h in st.casing.holes]
    cz = [h.centre[1] / INCH for h in st.casing.holes]
    fig.add_trace(go.Scatter(x=cx, y=cz, mode="markers+text", name="true centres", text=[f"hole {i}" for i in range(len(cx))],
                             textposition="top center", marker=dict(symbol="cross-thin", size=12, color="#444",
                                                                     line=dict(width=1.5, color="#444")),
                             hovertemplate="true centre (%{x:.5f}, %{y:.5f}) in<extra></extra>"))
    lx, lz = [], []
    for li, line in enumerate(st.lines):
        at = st.measurements[(li, st.intensities[0], st.methods[0])].at / INCH
        a, b = line.start / INCH, line.stop / INCH
        lx += ([a, b, None] if line.axis == "x" else [at, at, None])
        lz += ([at, at, None] if line.axis == "x" else [a, b, None])
    fig.add_trace(go.Scatter(x=lx, y=lz, mode="lines", name="scan lines", hoverinfo="skip",
                             line=dict(color="#999", dash="dot", width=1)))
    for k, (m, intensity) in enumerate(_series(st)):
        colour, dash = style(k)
        xs, zs, symbols, hover = [], [], [], []
        for x, z, h, li, (e0, e1) in _located(st, m, intensity):
            tick = "line-ns" if st.lines[li].axis == "x" else "line-ew"
            text = (f"hole {h.hole} on line {li} ({st.lines[li].axis}): centre error {1e3 * h.centre_error / INCH:+.3f}, "
                    f"width error {1e3 * h.width_error / INCH:+.3f} (0.001 in)")
            xs += [e0[0], x, e1[0], None]
            zs += [e0[1], z, e1[1], None]
            symbols += [tick, SYMBOLS.get(m, "circle"), tick, tick]
            hover += [f"edge<br>{text}", f"located centre<br>{text}", f"edge<br>{text}", ""]
        if not xs:                      # the method lost every hole at this intensity: nothing to draw
            continue
        fig.add_trace(go.Scatter(x=xs, y=zs, mode="lines+markers", name=f"{m}, I = {intensity:g}", text=hover,
                                 hovertemplate="(%{x:.5f}, %{y:.5f}) in<br>%{text}<extra>%{fullData.name}</extra>",
                                 line=dict(color=colour, dash=dash, width=1),
                                 marker=dict(symbol=symbols, size=9, color=colour, line=dict(width=1.5, color=colour))))
    fig.update_layout(title="The casing: true holes and every method's located ones (each line's holes located "
                            "on it; drag to zoom, click a legend entry to hide it)",
                      xaxis_title="x [in]", yaxis_title="z [in]", yaxis=dict(scaleanchor="x", scaleratio=1),
                      legend=dict(font=dict(size=10)))
    page.figure(fig, height=640)


def _summary(page, st):
    """Per method: holes located, lost, and the largest centre and width errors and centre spread."""
    rows = []
    for m in st.methods:
        mine = [r for r in st.rows if r.method == m]
        ok = [r for r in mine if r.status == "ok"]
        spread = [r["centre_spread_in"] for r in st.spread().rows if r["method"] == m]
        rows.append([m, len(ok), len(mine) - len(ok),
                     max((1e3 * abs(r.centre_error) / INCH for r in ok), default=None),
                     max((1e3 * abs(r.width_error) / INCH for r in ok), default=None),
                     None if not spread or any(not math.isfinite(s) for s in spread) else 1e3 * max(spread)])
    page.table(["method", "holes located", "lost", "largest |centre error| [0.001 in]",
                "largest |width error| [0.001 in]", "largest centre spread over I [0.001 in]"], rows)
    page.text("Lost: merged (the web to a neighbour never showed) or missed (the signal never crossed the "
              "threshold). The spread is blank where a method lost the hole at some intensity.", cls="note")


def _rows(page, st):
    rows = [[r.method, r.intensity, r.line, r.axis, r.hole, r.nominal_centre / INCH, r.centre / INCH,
             1e3 * r.centre_error / INCH, r.nominal_width / INCH, r.width / INCH, 1e3 * r.width_error / INCH,
             r.threshold, r.gain, r.status + (" (saturated)" if r.saturated and r.status == "ok" else "")]
            for r in st.rows]
    page.table(["method", "I", "line", "axis", "hole", "true centre [in]", "located centre [in]",
                "centre error [0.001 in]", "true width [in]", "width [in]", "width error [0.001 in]",
                "threshold [V]", "gain [V]", "status"], rows)


def _errors(page, st, li):
    """Centre and width errors of every hole on one line against intensity, per method (the PNG's
    ``errors-LINE-AXIS``)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    axis = st.lines[li].axis
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        subplot_titles=(f"centre error along {axis} [0.001 in]", f"width error along {axis} [0.001 in]"))
    holes = sorted({r.hole for r in st.rows if r.line == li})
    for mi, m in enumerate(st.methods):
        for hi, h in enumerate(holes):
            rs = [r for r in st.rows if r.line == li and r.method == m and r.hole == h]
            # A colour per method (as on the scans), a dash per hole, as in the PNG; past four holes on a
            # line the colour moves on too, so that no two series look alike.
            colour = COLOURS[(mi + len(st.methods) * (hi // len(DASHES))) % len(COLOURS)]
            dash = DASHES[hi % len(DASHES)]
            name = f"{m}, hole {h}"
            for row, y in ((1, [1e3 * r.centre_error / INCH for r in rs]), (2, [1e3 * r.width_error / INCH for r in rs])):
                fig.add_trace(go.Scatter(x=[r.intensity for r in rs], y=[v if math.isfinite(v) else None for v in y],
                                         mode="lines+markers", name=name, legendgroup=name, showlegend=row == 1,
                                         line=dict(color=colour, dash=dash, width=1.5)), row=row, col=1)
    for row in (1, 2):
        fig.add_hline(y=0, line=dict(color="#999", width=1), row=row, col=1)
    fig.update_xaxes(title_text="relative lamp intensity I", row=2, col=1)
    fig.update_layout(title=f"Line {li} ({axis} scan): errors against the true casing (gaps: the hole was lost)",
                      legend=dict(font=dict(size=10)))
    page.figure(fig, height=560)


def _separations(page, st):
    if not st.separations:
        return
    rows = [[s.method, s.intensity, s.line, s.axis, "-".join(map(str, s.holes)), s.nominal_gap / INCH, s.gap / INCH,
             1e3 * (s.gap - s.nominal_gap) / INCH, s.nominal_pitch / INCH, s.pitch / INCH,
             1e3 * (s.pitch - s.nominal_pitch) / INCH] for s in st.separations]
    page.heading("Webs and pitch between neighbours", level=3)
    page.table(["method", "I", "line", "axis", "holes", "true web [in]", "web [in]", "web error [0.001 in]",
                "true pitch [in]", "pitch [in]", "pitch error [0.001 in]"], rows)


def _table_7_1(page, st):
    """Table 7.1's means beside hole 0 by every method, the casing's own nominal sizes, and why the
    columns differ."""
    keys = ("x_hole_in", "x_separation_in", "z_hole_in", "z_separation_in")
    rows = [[r["source"], r["setting"], *(r.get(k) for k in keys)] for r in st.comparison().rows]
    nominal = []
    for axis in ("x", "z"):
        hole = next((r for r in st.rows if r.axis == axis and r.hole == 0), None)
        sep = next((s for s in st.separations if s.axis == axis and 0 in s.holes), None)
        nominal += [hole.nominal_width / INCH if hole else None, sep.nominal_gap / INCH if sep else None]
    rows.append(["nominal (this casing)", "", *nominal])
    page.table(["source", "lamp or I", "x hole [in]", "x separation [in]", "z hole [in]", "z separation [in]"],
               [[c if not (isinstance(c, float) and not math.isfinite(c)) else None for c in r] for r in rows])
    page.text(TABLE_7_1_NOTE, cls="note")


def _signal(page, st, li, intensity):
    """One line's scan(s) at one intensity: the output, the true holes shaded, each method's edges."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    keys = [k for k in ((li, intensity, False), (li, intensity, True)) if k in st.scans]
    titles = [("autoranged" if k[2] else "fixed gain") + f": gain {st.scans[k].circuit.gain:.3g} V" for k in keys]
    fig = make_subplots(rows=len(keys), cols=1, shared_xaxes=True, subplot_titles=titles, vertical_spacing=0.12)
    lost = []
    for row, key in enumerate(keys, start=1):
        s = st.scans[key]
        x = s.position / INCH
        sat = s.circuit.saturation
        hx, hy = [], []
        for i in s.casing.on_line(s.axis, s.at) if s.casing is not None else ():
            lo, hi = (v / INCH for v in s.casing.holes[i].extent(s.axis))
            hx += [lo, hi, hi, lo, lo, None]
            hy += [-0.5, -0.5, sat + 0.5, sat + 0.5, -0.5, None]
        if hx:
            fig.add_trace(go.Scatter(x=hx, y=hy, mode="lines", fill="toself", name="true holes", legendgroup="holes",
                                     showlegend=row == 1, hoverinfo="skip", line=dict(width=0),
                                     fillcolor="rgba(46,145,229,0.12)"), row=row, col=1)
        k = envelope(s.signal, TIME_COLUMNS)
        fig.add_trace(go.Scatter(x=x[k], y=s.signal[k], mode="lines", name=("autoranged " if key[2] else "") + "signal",
                                 line=dict(color="black", width=1.2)), row=row, col=1)
        for m in st.methods:
            if (m == "local_swing_autorange") != key[2]:
                continue
            meas = st.measurements[(li, intensity, m)]
            ex, ey, text = [], [], []
            for h in meas.holes:
                if h.status != "ok":
                    lost.append(f"{m}: hole {h.hole} {h.status}")
                    continue
                t = sat - h.threshold if s.circuit.inverted else h.threshold
                ex += [h.rising / INCH, h.falling / INCH, None]
                ey += [t, t, None]
                text += [f"hole {h.hole} rising edge", f"hole {h.hole} falling edge", ""]
            if not ex:                  # every hole lost: the title says so, no empty trace is drawn
                continue
            colour, _ = style(st.methods.index(m))
            fig.add_trace(go.Scatter(x=ex, y=ey, mode="lines+markers", name=f"{m} edges", text=text,
                                     hovertemplate="%{text}: %{x:.5f} in at %{y:.2f} V<extra></extra>",
                                     line=dict(color=colour, width=2), marker=dict(size=8, symbol="line-ns-open",
                                                                                  line=dict(width=2, color=colour))),
                          row=row, col=1)
        fig.update_yaxes(title_text="output [V]", range=[-0.5, sat + 0.5], row=row, col=1)
    line = st.lines[li]
    other = "z" if line.axis == "x" else "x"
    at = st.measurements[(li, intensity, st.methods[0])].at / INCH
    fig.update_xaxes(title_text=f"{line.axis} [in]", row=len(keys), col=1)
    fig.update_layout(title=f"Line {li}: {line.axis} scan at {other} = {at:.4f} in, I = {intensity:g}"
                            + (f" (lost: {'; '.join(lost)})" if lost else ""), legend=dict(font=dict(size=10)))
    page.figure(fig, height=300 + 200 * len(keys))
