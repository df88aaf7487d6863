"""The sections of a size report (docs/sizing.md, Pasch 1984 ch. 2): the ranked candidates (sortable), each
candidate's operating points against its limits on the speed-torque plane, the ratio each was given among
the transmissions offered (against ``r'`` and the smallest ratio that reaches the speed) and on Fig 2, and,
when the catalogue holds the thesis's own actuator, section 3.2's claim beside axislab's figures."""

from __future__ import annotations

import math

import numpy as np

from axislab.plot import style
from axislab.report.page import counter
from axislab.sizing.spec import G
from axislab.units import RPM

#: The pound (mass) [kg], exact by definition: Fig 3 of the thesis was drawn for 50 lbm.
LBM = 0.45359237

#: Section 3.2's design case: "weight 60lbs, acceleration 2-3g's, and top speed 2m/s".
THESIS_CASE = "60 lb at 2-3 g and 2 m/s"

#: Why the thesis's claim and axislab's figures differ (docs/sizing.md, "The conflict").
CONFLICT_NOTE = (
    "Section 3.2 reads Fig 3 as showing the Gast motor \"sufficient\" for 60 lb at 2-3 g and 2 m/s. With the "
    "thesis's own constants it is not: the actuator as built (the brake's disc on the same shaft, J = 2 J_motor) "
    "reaches 0.94 g at the optimal ratio with the model's torque (1.5 hp with section 5.2's slopes) and 1.52 g "
    "with K_b's; only the air motor's rotor alone with K_b's torque passes 2 g on Fig 3 (2.15 g), which leaves out "
    "the brake the design needs, and on real screws at the 2000 rpm full scale it is 1.96 g. Nor can the rating "
    "allow it whatever the torque: at the top speed V the motor delivers at least M a V, and 2 M a V at r' "
    "(eq 18), so 1.5 hp at 2 m/s and 60 lb caps the acceleration at 2.10 g with a massless rotor and 1.05 g at "
    "r'. The top speed does fit: eq 7 with the whole shaft's inertia gives 1.98 m/s at 2000 rpm. Fig 3 itself "
    "was drawn for 50 lbm (its column here); its motor data are not in the text, so the thesis's own chart "
    "cannot be redrawn.")



def sections(page, report, progress=None):
    """Add the sizing report's sections to ``page``: the axis, the ranking, the operating points, the ratio
    choice and, with the thesis's own actuator in the catalogue, section 3.2's claim beside axislab's figures.

    Parameters
    ----------
    page : axislab.report.page.Page
    report : axislab.sizing.SizingReport
        From :func:`run`.
    progress : callable, optional
        ``progress(i, n, label)``, called after each figure.
    """
    from axislab.sizing.motor_table import COLUMNS_NOTE
    from axislab.sizing.report import spec_lines

    results = report.results
    total = 4

    drawn = counter(progress, total)

    page.heading("The axis")
    page.pre("\n".join(spec_lines(report.parsed_scenario)))
    if not report.ok:
        page.text("No motor of the catalogue passes every check (status no_feasible_motor): the candidates "
                  "are ranked all the same, the reasons beside each.", cls="note")
    page.heading("Candidates, ranked")
    _ranking(page, results)
    page.text(COLUMNS_NOTE + "; ranked feasible first, then by the achievable acceleration (or move time).",
              cls="note")
    page.heading("Operating points against the limits")
    _speed_torque(page, results)
    drawn("speed-torque")
    _use(page, results)
    drawn("use of the limits")
    page.heading("The transmission ratio")
    _ratios(page, results, report.parsed_scenario.options)
    drawn("ratios")
    _fig2(page, results)
    drawn("Fig 2")
    thesis = thesis_rows(report)
    if thesis:
        page.heading("The thesis's own actuator beside axislab (Pasch 1984, sections 3.1-3.2)")
        _thesis(page, thesis, report)


def _ranking(page, results):
    from axislab.sizing.motor_table import COLUMNS

    heads = [h for h, _, _ in COLUMNS]
    rows = []
    for r in results:
        d = r.to_dict()
        rows.append([d[k] for _, k, _ in COLUMNS] + [d["family"], r.status, "; ".join(r.reasons)])
    page.table(heads + ["family", "status", "why not"], rows)


def operating_points(r):
    """What a candidate needs: the required figures of its checks (:attr:`MotorResult.checks`).

    Parameters
    ----------
    r : axislab.sizing.MotorResult

    Returns
    -------
    tuple of float
        ``(speed [rpm], peak torque [N·m], RMS torque [N·m])``: the move's top motor speed, its largest
        torque and the RMS torque over the cycle.

    Examples
    --------
    >>> from axislab.sizing import Load, Motor, Move, SizingSpec, check_motor
    >>> res = check_motor(Motor("m", "", 10.0, 3.0, 1e-4, 600.0), SizingSpec(Load(10.0), Move(0.5, time=0.4)), 0.005)
    >>> [round(x, 2) for x in operating_points(res)]
    [3563.17, 0.99, 0.8]
    """
    return (r.check("speed").required / RPM, r.check("peak_torque").required, r.check("rms_torque").required)


def limit_envelope(m, floor):
    """A motor's limits on the speed-torque plane as one polyline.

    The peak torque (its curve where the catalogue gives one) up to the speed limit, down that limit to
    the continuous torque and back along it to standstill; down to ``floor`` when the continuous torque
    is not known.

    Parameters
    ----------
    m : axislab.sizing.Motor
    floor : float
        The plot's bottom [N·m].

    Returns
    -------
    xs, ys : list of float
        Speeds [rpm] and torques [N·m].

    Examples
    --------
    >>> from axislab.sizing import Motor
    >>> xs, ys = limit_envelope(Motor("m", "", 2.0, 0.6, 1e-5, 600.0), 0.01)
    >>> [round(x) for x in xs], ys
    ([0, 5730, 5730, 0], [2.0, 2.0, 0.6, 0.6])
    >>> limit_envelope(Motor("m", "", 2.0, None, 1e-5, 600.0), 0.01)[1]
    [2.0, 2.0, 0.01]
    """
    wmax = m.max_speed / RPM
    if m.curve_speed is not None:
        sp = np.asarray(m.curve_speed) / RPM
        tq = np.asarray(m.curve_torque)
        keep = sp < wmax
        xs = [*sp[keep], wmax]
        ys = [*tq[keep], float(np.interp(wmax, sp, tq))]
    else:
        xs, ys = [0.0, wmax], [m.peak_torque, m.peak_torque]
    if m.continuous_torque is not None:
        xs += [wmax, 0.0]
        ys += [m.continuous_torque, m.continuous_torque]
    else:
        xs.append(wmax)
        ys.append(floor)
    return xs, ys


def _speed_torque(page, results):
    """Each candidate's limits (peak torque up to its speed limit, continuous torque) and its two
    operating points: the move's largest torque and the cycle's RMS torque, at the move's top speed."""
    import plotly.graph_objects as go

    # The log axis's bottom: below every torque drawn, so that a limit without a continuous torque
    # drops out of the plot at its speed limit.
    floor = 0.5 * min(min(operating_points(r)[1:] + (r.motor.continuous_torque or math.inf, r.motor.peak_torque))
                      for r in results)
    fig = go.Figure()
    for i, r in enumerate(results):
        colour, dash = style(i)
        name = f"{r.rank}. {r.motor.name}"
        xs, ys = limit_envelope(r.motor, floor)
        fig.add_trace(go.Scatter(x=xs, y=ys, mode="lines", name=name, legendgroup=name,
                                 line=dict(color=colour, dash=dash, width=1.5),
                                 hovertemplate=f"{r.motor.name} limit: %{{y:.4g}} N·m at %{{x:.0f}} rpm<extra></extra>"))
        w, peak, rms = operating_points(r)
        checks = {c.name: c for c in r.checks}
        txt = []
        for what, key in (("peak torque", "peak_torque"), ("RMS torque", "rms_torque")):
            c = checks[key]
            use = "" if c.use is None else f", {100 * c.use:.0f} % of {c.limit:.4g} N·m"
            ok = {True: "passes", False: "FAILS", None: "not checked"}[c.passed]
            txt.append(f"{r.motor.name}: {what} {c.required:.4g} N·m{use} ({ok}) at {w:.0f} rpm "
                       f"({100 * checks['speed'].use:.0f} % of the speed limit)")
        fig.add_trace(go.Scatter(x=[w, w], y=[peak, rms], mode="markers", name=name, legendgroup=name,
                                 showlegend=False, text=txt, hovertemplate="%{text}<extra></extra>",
                                 marker=dict(color=colour, size=10, symbol=["circle", "diamond-open"],
                                             line=dict(width=2, color=colour))))
    fig.update_layout(title="Each candidate's limits (peak torque to its speed limit, continuous torque) and "
                            "its operating points: ● the move's largest torque, ◇ the cycle's RMS torque, at the "
                            "move's top motor speed", xaxis_title="motor speed [rpm]", yaxis_title="torque [N·m]",
                      yaxis=dict(type="log", range=[math.log10(floor), None]), legend=dict(font=dict(size=10)),
                      title_font=dict(size=14))
    page.figure(fig, height=640)
    page.text("Click a legend entry to hide a candidate, double-click it to show that candidate alone. A "
              "candidate passes where its ● lies under its peak-torque line, its ◇ under its continuous-torque "
              "line (none drawn where the catalogue gives none) and both left of its speed limit.", cls="note")


def around_limit(values, log=False, inside=0.25, pad=0.05):
    """An axis range [%] holding ``values`` and the 100 % line with room on both sides of it: the line at
    least ``inside`` of the values' span (with the line) from either end, and ``pad`` of it beyond the
    outermost value. So that the pass region (under 100 %) is in view when every candidate fails.

    Parameters
    ----------
    values : sequence of float
        Uses [%], > 0 on a log axis.
    log : bool
        A log axis: the range in decades.
    inside, pad : float

    Returns
    -------
    list of float
        ``[low, high]`` (in log10 units on a log axis, as plotly takes it).

    Examples
    --------
    >>> around_limit([120.0, 120.0])          # every candidate over its speed limit
    [94.0, 121.0]
    >>> [round(x, 3) for x in around_limit([127.0, 285.0], log=True)]
    [1.864, 2.478]
    """
    v = np.log10(values) if log else np.asarray(values, float)
    line = 2.0 if log else 100.0
    lo, hi = min(float(np.min(v)), line), max(float(np.max(v)), line)
    span = max(hi - lo, 0.1 if log else 10.0)
    lo, hi = min(lo, line - inside * span), max(hi, line + inside * span)
    return [lo - pad * span, hi + pad * span]


def spaced(points, ranges, gap=(0.03, 0.06)):
    """Which points get a static label: in the order given (by rank), a point is labelled unless an
    already labelled one lies within ``gap`` (fractions of the axes' spans) in both x and y; the others
    keep their hover. Rank numbers drawn at every point of a crowded plot print over each other.

    Parameters
    ----------
    points : sequence of (x, y)
        In the axes' own units (log10 of the value on a log axis).
    ranges : ((x0, x1), (y0, y1))
        The axes' ranges, in the same units.
    gap : (float, float)

    Returns
    -------
    list of bool

    Examples
    --------
    >>> spaced([(0, 0), (0.01, 0.01), (0.5, 0.5), (0.5, 0.6)], ((0, 1), (0, 1)))
    [True, False, True, True]
    """
    (x0, x1), (y0, y1) = ranges
    kept, out = [], []
    for x, y in points:
        u, v = (x - x0) / (x1 - x0), (y - y0) / (y1 - y0)
        ok = all(abs(u - a) >= gap[0] or abs(v - b) >= gap[1] for a, b in kept)
        if ok:
            kept.append((u, v))
        out.append(ok)
    return out


def _use(page, results):
    """Every candidate's use of its limits (required over available, %): the move's largest torque and the
    cycle's RMS torque against the top motor speed; the candidates inside the 100 % box pass those checks.
    The ranges hold the 100 % lines well inside (:func:`around_limit`); ranks are printed where they do
    not overlap (:func:`spaced`), every point has its candidate in the hover."""
    import plotly.graph_objects as go

    fig = go.Figure()
    speed = [100 * r.check("speed").use for r in results]
    names = [f"{r.rank}. {r.motor.name}" for r in results]
    series = []
    for what, key, symbol in (("largest torque of the move", "peak_torque", "circle"),
                              ("RMS torque over the cycle", "rms_torque", "diamond")):
        use = [r.check(key).use for r in results]
        series.append((what, key, symbol, [i for i, u in enumerate(use) if u is not None and u > 0], use))
    xs = [speed[i] for *_, keep, _ in series for i in keep]
    ys = [100 * use[i] for *_, keep, use in series for i in keep]
    xr, yr = around_limit(xs), around_limit(ys, log=True)
    # Label by rank, the better first, the peak torque's point before the RMS one's.
    order = sorted(((results[i].rank, k, i) for k, (*_, keep, _) in enumerate(series) for i in keep))
    ok = spaced([(speed[i], math.log10(100 * series[k][4][i])) for _, k, i in order], (xr, yr))
    labelled = {(k, i) for (_, k, i), show in zip(order, ok) if show}
    for k, (what, key, symbol, keep, use) in enumerate(series):
        if not keep:                  # no candidate has the limit (no continuous torque): no empty entry
            continue
        colour, _ = style(k)
        fig.add_trace(go.Scatter(x=[speed[i] for i in keep], y=[100 * use[i] for i in keep], mode="markers+text",
                                 name=f"{what} (% of {'peak' if key == 'peak_torque' else 'continuous'} torque)",
                                 text=[str(results[i].rank) if (k, i) in labelled else "" for i in keep],
                                 textposition="middle right", customdata=[names[i] for i in keep],
                                 hovertemplate="%{customdata}<br>speed %{x:.0f} %, torque %{y:.0f} %<extra></extra>",
                                 marker=dict(symbol=symbol, size=9, color=colour)))
    fig.add_hline(y=100, line=dict(color="#c00", dash="dash", width=1))
    fig.add_vline(x=100, line=dict(color="#c00", dash="dash", width=1))
    fig.update_layout(title="Use of each limit, required over available (numbered by rank where the numbers do not "
                            "overlap; hover a point for its candidate; the checks pass inside the 100 % lines)",
                      xaxis=dict(title="motor speed [% of the speed limit]", range=xr),
                      yaxis=dict(title="torque [% of the limit]", type="log", range=yr),
                      legend=dict(font=dict(size=10)),
                      title_font=dict(size=14))
    page.figure(fig, height=520)


def _ratios(page, results, options):
    """For each candidate, the transmissions offered, its ``r'`` (eq 2, every inertia at the motor),
    the smallest ratio that reaches the move's top speed at its speed limit, and the ratio chosen."""
    import plotly.graph_objects as go

    names = [f"{r.rank}. {r.motor.name}" for r in results]
    fig = go.Figure()
    if options:
        xs = [1e3 * o.ratio for _ in results for o in options]
        ys = [n for n in names for _ in options]
        fig.add_trace(go.Scatter(x=xs, y=ys, mode="markers", name="transmissions offered",
                                 text=[o.label for _ in results for o in options],
                                 hovertemplate="%{text}: r = %{x:.4g} mm/rad<extra></extra>",
                                 marker=dict(symbol="line-ns-open", size=12, color="#999", line=dict(width=2))))
    fig.add_trace(go.Scatter(x=[1e3 * r.r_prime for r in results], y=names, mode="markers",
                             name="r' = sqrt(J/M) (eq 2, with the chosen transmission's inertia)",
                             hovertemplate="r' = %{x:.4g} mm/rad<extra></extra>",
                             marker=dict(symbol="diamond-open", size=10, color="#1CA71C", line=dict(width=2))))
    fig.add_trace(go.Scatter(x=[1e3 * r.profile.peak_speed / r.motor.max_speed for r in results], y=names,
                             mode="markers", name="smallest ratio reaching the top speed (v / w_max)",
                             hovertemplate="v / w_max = %{x:.4g} mm/rad<extra></extra>",
                             marker=dict(symbol="triangle-right", size=10, color="#FB0D0D")))
    fig.add_trace(go.Scatter(x=[1e3 * r.ratio for r in results], y=names, mode="markers", name="chosen",
                             text=[f"{r.option_label}: r* = {r.r_star:.3f}, a* = {r.a_star:.3f}, {r.acceleration / G:.3g} g, "
                                   f"{r.status}" for r in results],
                             hovertemplate="%{text}<extra></extra>",
                             marker=dict(symbol="star", size=14, color=["#2E91E5" if r.feasible else "#999" for r in results],
                                         line=dict(width=1, color="black"))))
    fig.update_layout(title="The ratio chosen for each candidate among those offered (★; grey: infeasible), "
                            "against its r' and the speed limit's bound", xaxis_title="ratio r [mm/rad] (a lead of "
                            "2π r)", xaxis_type="log", yaxis=dict(autorange="reversed", type="category"),
                      # The legend at the figure's foot (container coordinates), under the x axis's title:
                      # at y = -0.12 of a short plot it overprinted it.
                      legend=dict(font=dict(size=10), orientation="h", yref="container", y=0, yanchor="bottom",
                                  x=0, xanchor="left"),
                      margin=dict(b=110), title_font=dict(size=14))
    page.figure(fig, height=max(400, 170 + 24 * len(results)))


def _fig2(page, results):
    """Fig 2, ``a* = 2/(r* + 1/r*)`` (eqs 3-5), its 95 % band, and each candidate's chosen ``r*`` and
    its ``a*`` (the acceleration kept against the optimal ratio)."""
    import plotly.graph_objects as go

    from axislab.sizing.ratio import dimensionless_acceleration, ratio_band

    rs = [r.r_star for r in results]
    lo_r = min([0.1, *(x / 1.5 for x in rs)])
    hi_r = max([10.0, *(x * 1.5 for x in rs)])
    x = np.geomspace(lo_r, hi_r, 400)
    lo, hi = ratio_band(0.95)
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=x, y=dimensionless_acceleration(x), mode="lines", name="a* = 2/(r* + 1/r*) (Fig 2)",
                             line=dict(color="#2E91E5")))
    fig.add_trace(go.Scatter(x=[lo, hi, hi, lo, lo], y=[0, 0, 1.1, 1.1, 0], mode="lines", fill="toself",
                             name=f"a* >= 0.95: {lo:.3f} <= r* <= {hi:.3f}", line=dict(width=0),
                             fillcolor="rgba(46,145,229,0.1)", hoverinfo="skip"))
    # Ranks printed where they do not overlap (:func:`spaced`, the better rank first); the hover names all.
    ok = spaced([(math.log10(r.r_star), r.a_star) for r in results], ((math.log10(lo_r), math.log10(hi_r)), (0, 1.12)),
                gap=(0.025, 0.07))
    fig.add_trace(go.Scatter(x=rs, y=[r.a_star for r in results], mode="markers+text", name="chosen r* per candidate",
                             text=[str(r.rank) if show else "" for r, show in zip(results, ok)],
                             textposition="top center",
                             customdata=[f"{r.rank}. {r.motor.name}, {r.option_label}" for r in results],
                             hovertemplate="%{customdata}<br>r* = %{x:.3f}, a* = %{y:.3f}<extra></extra>",
                             marker=dict(size=9, color=["#FB0D0D" if r.feasible else "#999" for r in results])))
    fig.update_layout(title="Fig 2: acceleration kept against the ratio; each candidate's chosen r* (numbered by "
                            "rank where the numbers do not overlap, hover for each; grey: infeasible)",
                      xaxis=dict(title="r* = r / r'", type="log", range=[math.log10(lo_r), math.log10(hi_r)]),
                      title_font=dict(size=14),
                      yaxis=dict(title="a* = a / a_max", range=[0, 1.12]), legend=dict(font=dict(size=10)))
    page.figure(fig, height=460)


def thesis_rows(report):
    """The rows of the thesis's own actuator (:mod:`axislab.sizing.hybrid_motor`) in the ranking.

    Parameters
    ----------
    report : axislab.sizing.SizingReport

    Returns
    -------
    list of dict
        Per row: ``motor``, ``rank``, section 3.1's ``figure_of_merit`` ``T/sqrt(J)``, Fig 3's reading
        ``fig3_g`` (eq 5: at ``r'``, no speed limit) at the scenario's mass and ``fig3_50lbm_g`` at the
        chart's 50 lbm, eq 7's ``top_speed_m_s`` at ``r'``, axislab's achievable ``acceleration_g``, the
        chosen ``option`` and the ``status``; ``[]`` when the catalogue does not hold the actuator.

    Examples
    --------
    >>> from axislab import examples
    >>> from axislab.sizing import size_report
    >>> rows = thesis_rows(size_report(examples.path("size-pasch-hybrid.toml")))
    >>> [(d["motor"][11:], round(d["fig3_g"], 2), round(d["acceleration_g"], 2)) for d in rows]
    [('air motor alone (K_b reading)', 2.15, 1.96), ('hybrid (K_b reading)', 1.52, 1.42), ('air motor alone (model constants)', 1.33, 1.21), ('hybrid (model constants)', 0.94, 0.88)]
    """
    from axislab.sizing import hybrid_motor as hm
    from axislab.sizing.ratio import max_acceleration, optimal_top_speed

    M = report.parsed_scenario.spec.load.mass
    rows = []
    for r in report.results:
        m = r.motor
        if m.family not in (hm.HYBRID_FAMILY, hm.AIR_MOTOR_FAMILY):
            continue
        rows.append({"motor": m.name, "rank": r.rank, "figure_of_merit": m.figure_of_merit,
                     "fig3_g": max_acceleration(m.peak_torque, m.rotor_inertia, M) / G,
                     "fig3_50lbm_g": max_acceleration(m.peak_torque, m.rotor_inertia, 50 * LBM) / G,
                     "top_speed_m_s": optimal_top_speed(m.max_speed, m.rotor_inertia, M),
                     "acceleration_g": r.acceleration / G, "option": r.option_label, "status": r.status})
    return rows


def _thesis(page, rows, report):
    sp = report.parsed_scenario.spec
    mass = f"{sp.load.mass:.4g} kg"
    page.text(f"Section 3.2: \"The motor selection curves of Figure 3 illustrate that the Gast rotary vane motor is "
              f"sufficient for the task\" ({THESIS_CASE}). This scenario: M = {mass}"
              + (f", a = {sp.move.acceleration / G:.3g} g, v = {sp.move.speed:g} m/s" if sp.move.acceleration else "")
              + ". The rows below are the actuator built from the thesis's constants (docs/sizing.md, \"The thesis's "
              "own actuator\").")
    page.table(["#", "row", "the thesis", "T/sqrt(J) [N·m/√(kg·m²)]", f"Fig 3 at {mass} (eq 5) [g]",
                "Fig 3 at 50 lbm (the thesis's chart) [g]", "top speed at r' (eq 7) [m/s]", "axislab size: a [g]",
                "ratio", "status"],
               [[d["rank"], d["motor"], f"sufficient: {THESIS_CASE}", d["figure_of_merit"], d["fig3_g"],
                 d["fig3_50lbm_g"], d["top_speed_m_s"], d["acceleration_g"], d["option"], d["status"]] for d in rows])
    page.text(CONFLICT_NOTE, cls="note")
    if not math.isclose(sp.load.mass, 60 * LBM, rel_tol=1e-3):
        page.text(f"This scenario's mass is not the thesis's 60 lb: the figures above are for {mass}.", cls="note")
