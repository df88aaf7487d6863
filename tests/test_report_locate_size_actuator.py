"""``axislab report`` for locate, size and actuator scenarios (docs/report.md): each example's page is
written, self-contained, with its sections, and what it draws is the report's own numbers (located holes at
the located positions, operating points at the checks' figures, step traces whose extremes are the runs'),
beside the seeds' numbers where the docs give them; a bad file of each kind exits 2 and writes nothing."""

import html
import math
import re

import numpy as np
import pytest
import report_json as rj

from axislab import examples
from axislab.cli import main

_figures, _array = rj.figures, rj.array
from axislab.units import INCH, RPM

G = 9.80665
LOCATE = examples.path("locate-casing.toml")
HYBRID = examples.path("size-pasch-hybrid.toml")
ROBOT = examples.path("mit-robot-axis.toml")
ACTUATOR = examples.path("hybrid-actuator.toml")


def _write(tmp_path_factory, scenario, name):
    out = tmp_path_factory.mktemp("report") / f"{name}.html"
    assert main(["report", str(scenario), "-o", str(out)]) == 0
    return out.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def locate(tmp_path_factory):
    from axislab.locate.report import locate_report

    return _write(tmp_path_factory, LOCATE, "locate"), locate_report(LOCATE)


@pytest.fixture(scope="module")
def hybrid(tmp_path_factory):
    from axislab.sizing.report import size_report

    return _write(tmp_path_factory, HYBRID, "hybrid"), size_report(HYBRID)


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    from axislab.sizing.report import size_report

    return _write(tmp_path_factory, ROBOT, "robot"), size_report(ROBOT)


@pytest.fixture(scope="module")
def actuator(tmp_path_factory):
    from axislab.actuators.report import actuator_report

    return _write(tmp_path_factory, ACTUATOR, "actuator"), actuator_report(ACTUATOR)




def _titled(figs, start):
    found = [f for f in figs if f["layout"]["title"]["text"].startswith(start)]
    assert found, start
    return found



def _tables(text):
    """Every sortable table: ``(headers, rows)``, a cell its ``data-v`` number or its text."""
    out = []
    for head, body in re.findall(r'<table class="axislab"><thead><tr>(.*?)</tr></thead><tbody>(.*?)</tbody></table>', text):
        heads = [html.unescape(h) for h in re.findall(r"<th[^>]*>(.*?)</th>", head)]
        rows = []
        for tr in re.findall(r"<tr>(.*?)</tr>", body):
            cells = []
            for attrs, inner in re.findall(r"<td([^>]*)>(.*?)</td>", tr):
                m = re.search(r'data-v="([^"]+)"', attrs)
                cells.append(float(m.group(1)) if m else (html.unescape(inner) if inner else None))
            rows.append(dict(zip(heads, cells)))
        out.append((heads, rows))
    return out


def _table(text, header):
    found = [rows for heads, rows in _tables(text) if header in heads]
    assert found, header
    return found[0]


@pytest.mark.parametrize("fixture", ["locate", "hybrid", "robot", "actuator"])
def test_each_page_is_self_contained(fixture, request):
    text, _ = request.getfixturevalue(fixture)
    assert "<script src=" not in text and not re.search(r'<(script|link|img)[^>]+(src|href)=', text)
    assert len(re.findall(r"plotly\.js v\d", text)) == 1
    assert text.count("Plotly.newPlot(") == text.count("data-axislab-figure") > 0


# ---- locate -------------------------------------------------------------------------------------------

def test_locate_page_has_its_sections(locate):
    text, report = locate
    st = report.study
    for h in ("Setup", "The casing: true and located holes", "Location errors per method",
              "Hole 0 beside Table 7.1 (Oei 1996)", "The scans"):
        assert f"<h2>{html.escape(h)}</h2>" in text, h
    # The casing, an error figure per line, and a scan figure per line and intensity.
    assert len(_figures(text)) == 1 + len(st.lines) * (1 + len(st.intensities)) == 13


def test_located_hole_markers_sit_at_the_located_positions(locate):
    from axislab.report.locate_page import SYMBOLS

    text, report = locate
    st = report.study
    casing = _figures(text)[0]
    assert casing["layout"]["title"]["text"].startswith("The casing")
    traces = {t["name"]: t for t in casing["data"]}
    # The true holes: each hole's outline at its extents.
    hx, hz = _array(traces["true holes"]["x"]), _array(traces["true holes"]["y"])
    for k, h in enumerate(st.casing.holes):
        (x0, x1), (z0, z1) = h.extent("x"), h.extent("z")
        assert np.allclose(hx[6 * k:6 * k + 5], np.array([x0, x1, x1, x0, x0]) / INCH)
        assert np.allclose(hz[6 * k:6 * k + 5], np.array([z0, z0, z1, z1, z0]) / INCH)
    lost = 0
    for m in st.methods:
        for intensity in st.intensities:
            # A series that lost every hole has no trace (the scans' titles list what was lost).
            t = traces.get(f"{m}, I = {intensity:g}", {"x": [], "y": [], "marker": {"symbol": []}})
            x, z, sym = _array(t["x"]), _array(t["y"]), t["marker"]["symbol"]
            centres = sorted((float(a), float(b)) for a, b, s in zip(x, z, sym) if s == SYMBOLS[m])
            want = []
            for li, line in enumerate(st.lines):
                meas = st.measurements[(li, intensity, m)]
                for h in meas.holes:
                    if h.status != "ok":
                        lost += 1
                        continue
                    c, at = h.centre / INCH, meas.at / INCH
                    want.append((c, at) if line.axis == "x" else (at, c))
                    # Its edges beside it, on its line.
                    j = int(np.flatnonzero(np.isclose(x, want[-1][0], rtol=0, atol=1e-12)
                                           & np.isclose(z, want[-1][1], rtol=0, atol=1e-12))[0])
                    along = x if line.axis == "x" else z
                    assert np.isclose(along[j - 1], h.rising / INCH) and np.isclose(along[j + 1], h.falling / INCH)
            assert np.allclose(centres, sorted(want), rtol=0, atol=1e-12), (m, intensity)
    # docs/locate.md: half_range merges the x holes at I = 2 (the webs stay above 7.5 V): not drawn.
    assert lost == sum(r.status != "ok" for r in st.rows) == 3


def test_the_scan_draws_the_signal_and_each_methods_edges(locate):
    text, report = locate
    st = report.study
    fig = _titled(_figures(text), "Line 0: x scan at z = 0.0000 in, I = 1")[0]
    traces = {t["name"]: t for t in fig["data"]}
    s = st.scans[(0, 1.0, False)]
    assert np.allclose(_array(traces["signal"]["x"]), s.position / INCH)
    assert np.allclose(_array(traces["signal"]["y"]), s.signal)
    for m in ("half_range", "local_swing"):
        meas = st.measurements[(0, 1.0, m)]
        ex, ey = _array(traces[f"{m} edges"]["x"]), _array(traces[f"{m} edges"]["y"])
        want = [v for h in meas.holes for v in (h.rising / INCH, h.falling / INCH, np.nan)]
        assert np.allclose(ex, want, equal_nan=True)
        assert np.allclose(ey[~np.isnan(ey)], [h.threshold for h in meas.holes for _ in (0, 1)])
    # The thesis's fixed threshold is half the 0-15 V range (section 7.2).
    assert np.allclose(_array(traces["half_range edges"]["y"])[::3], 7.5)
    r = st.scans[(0, 1.0, True)]
    assert np.allclose(_array(traces["autoranged signal"]["y"]), r.signal)
    lost = _titled(_figures(text), "Line 0: x scan at z = 0.0000 in, I = 2")[0]
    assert "lost: half_range: hole 0 merged" in lost["layout"]["title"]["text"]


def test_the_locate_tables_give_the_errors_and_table_7_1(locate):
    text, report = locate
    st = report.study
    rows = _table(text, "located centre [in]")
    assert len(rows) == len(st.rows)
    for got, r in zip(rows, st.rows):
        if r.status == "ok":
            assert got["located centre [in]"] == r.centre / INCH
            assert got["centre error [0.001 in]"] == pytest.approx(1e3 * r.centre_error / INCH, rel=1e-12)
        else:
            assert got["located centre [in]"] is None and got["status"] == r.status
    summary = {r["method"]: r for r in _table(text, "largest |centre error| [0.001 in]")}
    for m in st.methods:
        ok = [r for r in st.rows if r.method == m and r.status == "ok"]
        assert summary[m]["holes located"] == len(ok)
        assert summary[m]["largest |width error| [0.001 in]"] == pytest.approx(
            max(abs(r.width_error) for r in ok) / INCH * 1e3, rel=1e-12)
    # docs/locate.md: autoranged widths within about ±0.0001 in at every intensity; the fixed threshold's
    # reach +0.006 in to +0.012 in.
    assert summary["local_swing_autorange"]["largest |width error| [0.001 in]"] < 0.15
    assert summary["half_range"]["largest |width error| [0.001 in]"] > 6
    t71 = {(r["source"], r["lamp or I"]): r for r in _table(text, "x separation [in]")}
    # Table 7.1's means as printed (Oei 1996), beside the model's hole 0 (fitted to the x-hole column).
    for mv, (xh, xs) in {"500 mV": (0.042, 0.008), "560 mV": (0.044, 0.006), "580 mV": (0.046, 0.004)}.items():
        assert t71[("Table 7.1", mv)]["x hole [in]"] == pytest.approx(xh, abs=1e-12)
        assert t71[("Table 7.1", mv)]["x separation [in]"] == pytest.approx(xs, abs=1e-12)
    for i, xh in ((1, 0.042), (1.2, 0.044), (1.4, 0.046)):
        assert t71[("half_range", f"I = {i:g}")]["x hole [in]"] == pytest.approx(xh, abs=2e-4)
    assert t71[("nominal (this casing)", None)]["x hole [in]"] == pytest.approx(0.036)
    assert html.escape("the thesis's z rows carry an intensity-dependent error") in text


# ---- size ---------------------------------------------------------------------------------------------

def test_size_pages_have_their_sections(robot, hybrid):
    for text, report in (robot, hybrid):
        for h in ("The axis", "Candidates, ranked", "Operating points against the limits", "The transmission ratio",
                  "The thesis's own actuator beside axislab (Pasch 1984, sections 3.1-3.2)"):
            assert f"<h2>{html.escape(h)}</h2>" in text, h
        assert len(_figures(text)) == 4
        rows = _table(text, "why not")
        assert [r["motor"] for r in rows] == [r.motor.name for r in report.results]
        for got, r in zip(rows, report.results):
            assert got["a [g]"] == r.acceleration / G and got["status"] == r.status
            assert got["why not"] == ("; ".join(r.reasons) or None)
    # docs/sizing.md: the SGM7A-70A on the 40 mm lead first, at 14.4 g; 22 motors, 9 feasible.
    text, report = robot
    first = _table(text, "why not")[0]
    assert first["motor"] == "Yaskawa SGM7A-70A" and first["ratio"] == "lead 40 mm" and round(first["a [g]"], 1) == 14.4
    assert sum(r["status"] == "ok" for r in _table(text, "why not")) == 9


def test_operating_points_are_the_checks_figures(robot):
    text, report = robot
    figs = _figures(text)
    st = _titled(figs, "Each candidate's limits")[0]
    for r in report.results:
        name = f"{r.rank}. {r.motor.name}"
        limit, points = [t for t in st["data"] if t["name"] == name]
        x, y = _array(points["x"]), _array(points["y"])
        assert np.allclose(x, r.check("speed").required / RPM, rtol=1e-12)
        assert np.allclose(y, [r.check("peak_torque").required, r.check("rms_torque").required], rtol=1e-12)
        lx, ly = _array(limit["x"]), _array(limit["y"])
        # Its peak torque up to its speed limit, then its continuous torque (where known).
        assert ly.max() == pytest.approx(r.motor.peak_torque) and lx.max() == pytest.approx(r.motor.max_speed / RPM)
        if r.motor.continuous_torque is not None:
            assert ly[-1] == pytest.approx(r.motor.continuous_torque)
        # A passing torque check lies under its line.
        assert r.check("peak_torque").passed == (y[0] <= r.motor.peak_torque * (1 + 1e-12))
    use = _titled(figs, "Use of each limit")[0]
    peak = next(t for t in use["data"] if t["name"].startswith("largest torque"))
    assert np.allclose(_array(peak["y"]), [100 * r.check("peak_torque").use for r in report.results])
    assert np.allclose(_array(peak["x"]), [100 * r.check("speed").use for r in report.results])


def test_the_ratio_choice_marks_each_candidates_ratio(robot):
    text, report = robot
    figs = _figures(text)
    ratios = {t["name"]: t for t in _titled(figs, "The ratio chosen")[0]["data"]}
    res = report.results
    assert np.allclose(_array(ratios["chosen"]["x"]), [1e3 * r.ratio for r in res])
    assert np.allclose(_array(ratios["r' = sqrt(J/M) (eq 2, with the chosen transmission's inertia)"]["x"]),
                       [1e3 * r.r_prime for r in res])
    # The leads offered, 5 to 50 mm, as r = lead / 2π, for every candidate.
    offered = _array(ratios["transmissions offered"]["x"])
    assert np.allclose(np.unique(offered.round(9)), np.array([5, 10, 16, 20, 25, 32, 40, 50]) / (2 * math.pi))
    fig2 = next(t for t in _titled(figs, "Fig 2")[0]["data"] if t["name"] == "chosen r* per candidate")
    rs, a = _array(fig2["x"]), _array(fig2["y"])
    assert np.allclose(rs, [r.r_star for r in res])
    assert np.allclose(a, 2 / (rs + 1 / rs))            # eqs 3-5, Fig 2's curve


def test_the_use_of_the_limits_shows_both_sides_of_100_percent(robot, hybrid):
    for text, report in (robot, hybrid):
        use = _titled(_figures(text), "Use of each limit")[0]
        (x0, x1), (y0, y1) = use["layout"]["xaxis"]["range"], use["layout"]["yaxis"]["range"]
        x = np.concatenate([_array(t["x"]) for t in use["data"]])
        y = np.log10(np.concatenate([_array(t["y"]) for t in use["data"]]))
        assert x0 < x.min() and x.max() < x1 and y0 < y.min() and y.max() < y1
        # The 100 % lines well inside the frame, so that the pass region is in view even where every
        # candidate fails (size-pasch-hybrid: every one at 120 % of its speed limit, the lines on the frame).
        assert min(100 - x0, x1 - 100) >= 0.2 * (x1 - x0) and min(2 - y0, y1 - 2) >= 0.2 * (y1 - y0)
    # size-pasch-hybrid: all 4 candidates over their speed limit (120 %) and their peak torque.
    _, report = hybrid
    assert all(r.check("speed").use > 1 and r.check("peak_torque").use > 1 for r in report.results)


def _label_boxes(fig, every=False):
    """The static labels of a figure: (text, x, y) in fractions of the axes' ranges (``every``: also the
    points without one, text "")."""
    (x0, x1), (y0, y1) = fig["layout"]["xaxis"]["range"], fig["layout"]["yaxis"]["range"]
    logx, logy = fig["layout"]["xaxis"].get("type") == "log", fig["layout"]["yaxis"].get("type") == "log"
    out = []
    for t in fig["data"]:
        if "text" not in (t.get("mode") or ""):
            continue
        x, y = _array(t["x"]), _array(t["y"])
        x, y = (np.log10(x) if logx else x), (np.log10(y) if logy else y)
        out += [(s, (a - x0) / (x1 - x0), (b - y0) / (y1 - y0)) for s, a, b in zip(t["text"], x, y) if s or every]
    return out


def test_rank_labels_do_not_print_over_each_other(robot, hybrid):
    for text, report in (robot, hybrid):
        figs = _figures(text)
        for fig in (_titled(figs, "Use of each limit")[0], _titled(figs, "Fig 2")[0]):
            labels = _label_boxes(fig)
            # Rank numbers, the first rank among them; no two within a label's size (3 % of the width by
            # 6 % of the height: two digits at the page's font) of each other.
            assert labels and "1" in [s for s, _, _ in labels]
            assert all(s.isdigit() and 1 <= int(s) <= len(report.results) for s, _, _ in labels)
            for i, (_, u, v) in enumerate(labels):
                for _, a, b in labels[:i]:
                    assert abs(u - a) >= 0.025 or abs(v - b) >= 0.06, (fig["layout"]["title"]["text"], u, v, a, b)
            # A point goes without its number only where a numbered one is that close to it, and keeps its
            # candidate in the hover.
            for s, u, v in _label_boxes(fig, every=True):
                assert s or any(abs(u - a) < 0.03 and abs(v - b) < 0.07 for _, a, b in labels), (u, v)
            for t in fig["data"]:
                if "customdata" in t:
                    assert all(re.match(r"\d+\. ", c) for c in t["customdata"])
    # The ratio figure's legend at the foot of the figure, under the x axis's title (at y = -0.12 of the
    # plot it printed over the title of a 4-candidate figure; tests/test_report_browser.py checks the boxes).
    for text, _ in (robot, hybrid):
        legend = _titled(_figures(text), "The ratio chosen")[0]["layout"]["legend"]
        assert (legend["yref"], legend["y"], legend["yanchor"], legend["orientation"]) == \
            ("container", 0, "bottom", "h")


def test_the_thesis_claim_beside_axislab(hybrid):
    text, report = hybrid
    rows = {r["row"]: r for r in _table(text, "the thesis")}
    # docs/sizing.md, "The thesis's own actuator" (tests/test_sizing_hybrid.py): Fig 3's reading at 60 lb
    # (eq 5) and at the chart's 50 lbm, and axislab's acceleration on the design case.
    docs = {"Pasch 1984 hybrid (model constants)": (0.942, 1.03, 0.877),
            "Pasch 1984 air motor alone (model constants)": (1.333, 1.46, 1.21),
            "Pasch 1984 hybrid (K_b reading)": (1.520, 1.67, 1.42),
            "Pasch 1984 air motor alone (K_b reading)": (2.150, 2.35, 1.96)}
    assert sorted(rows) == sorted(docs)
    mass = report.parsed_scenario.spec.load.mass
    for name, (g60, g50, axislab) in docs.items():
        r = rows[name]
        assert r[f"Fig 3 at {mass:.4g} kg (eq 5) [g]"] == pytest.approx(g60, abs=5e-4)
        assert r["Fig 3 at 50 lbm (the thesis's chart) [g]"] == pytest.approx(g50, abs=5e-3)
        assert r["axislab size: a [g]"] == pytest.approx(axislab, abs=5e-3)
        assert r["axislab size: a [g]"] < 2 and r["status"] == "infeasible"
        assert r["the thesis"] == "sufficient: 60 lb at 2-3 g and 2 m/s"
    # Eq 7 with the whole shaft's inertia: 1.98 m/s at 2000 rpm, the specification's 2 m/s.
    assert rows["Pasch 1984 hybrid (model constants)"]["top speed at r' (eq 7) [m/s]"] == pytest.approx(1.98, abs=5e-3)
    assert html.escape("caps the acceleration at 2.10 g with a massless rotor and 1.05 g at r'") in text


# ---- actuator -----------------------------------------------------------------------------------------

def test_actuator_page_has_its_sections(actuator):
    text, report = actuator
    figs = _figures(text)
    assert len(figs) == len(report.steps) + 1 + len(report.studies) == 15
    assert "<h2>Steps</h2>" in text and "<h2>The operating region (Figs 24-25)</h2>" in text
    for s in report.studies:
        assert f"<h2>{html.escape('Study: ' + s.title)}</h2>" in text
    rows = _table(text, "overshoot [%]")
    assert [r["step"] for r in rows] == [r.name for r in report.steps]
    for got, r in zip(rows, report.steps):
        d = r.to_dict()
        assert got["status"] == r.status and got["settle [s]"] == d["settling_time_s"]
        assert got["brake heat [J]"] == d["brake_energy_j"]


def test_step_traces_keep_the_runs_extremes(actuator):
    from axislab.report.actuator_page import PANELS

    text, report = actuator
    figs = _figures(text)
    for r in report.steps:
        fig = _titled(figs, r.name)[0]
        traces = {t["name"]: t for t in fig["data"]}
        for _, panel in PANELS:
            for name, attr, sampled in panel:
                x, y = _array(traces[name]["x"]), _array(traces[name]["y"])
                series = np.asarray(getattr(r, attr), float)
                t = r.sample_time if sampled else r.time
                assert len(y) <= 2002
                # The envelope keeps every column's extremes, so the run's: exactly, to float32.
                assert y.max() == np.float32(series.max()) and y.min() == np.float32(series.min()), (r.name, name)
                assert x[0] == 0 and x[-1] == np.float32(t[-1])
        # The linked time axes: every panel's x axis follows the bottom one's.
        axes = ["xaxis"] + [f"xaxis{k}" for k in range(2, len(PANELS))]
        assert all(fig["layout"][a]["matches"] == f"x{len(PANELS)}" for a in axes)
    # The 0.5 s step from hold has 5000 plant steps: drawn thinned, its extremes kept.
    hold = next(r for r in report.steps if r.name == "50 counts, from hold")
    assert len(hold.time) == 5000
    pos = next(t for t in _titled(figs, hold.name)[0]["data"] if t["name"] == "position")
    assert len(_array(pos["y"])) < len(hold.time)


def test_each_study_draws_its_family(actuator):
    from axislab.report.actuator_page import grows, member_scale

    text, report = actuator
    figs = _figures(text)
    for s in report.studies:
        fig = _titled(figs, f"{s.title}: every member's response")[0]
        shown = [t for t in fig["data"] if t.get("showlegend", True) and t["name"] != "set point"]
        unstable = [bool(s.references) and grows(ref) for ref in (s.references or s.runs)]
        assert [t["name"] for t in shown] == [str(r["member"]) + (" (linear loop unstable)" if u else "")
                                              for r, u in zip(s.rows, unstable)]
        assert len({(t["line"]["color"], t["line"].get("dash", "solid")) for t in shown}) == len(shown)
        for t, row, run in zip(shown, s.rows, s.runs):
            y = _array(t["y"])
            p = np.asarray(run.position, float) / member_scale(row)
            assert y.max() == np.float32(p.max()) and y.min() == np.float32(p.min()), (s.name, row["member"])
        # The set point drawn: one line where every member's normalised step is the same, else each
        # member's own, each equal to its run's reference over its step.
        setp = [t for t in fig["data"]
                if t["name"] == "set point" or t.get("hovertemplate", "").startswith("set point")]
        refs = [np.asarray(r.reference, float) / member_scale(row) for row, r in zip(s.rows, s.runs)]
        if len({float(v) for r in refs for v in r}) == 1:
            assert [t["name"] for t in setp] == ["set point"] and np.all(_array(setp[0]["y"]) == refs[0][0])
        else:
            assert len(setp) == len(s.runs)
            assert all(np.allclose(_array(t["y"]), r) for t, r in zip(setp, refs))
        assert len(fig["data"]) == len(s.runs) + len(s.references) + len(setp)
        # A dotted line is a linear loop, nothing else (20 members: past the 12th the dashes change).
        dotted = [t for t in fig["data"] if t["line"].get("dash") == "dot"]
        assert all(not t.get("showlegend", True) for t in dotted) and len(dotted) == len(s.references)
    # Fig 40's steps run 0.5 s at 10 µs: 50 000 plant steps per member, drawn in at most 2002 points.
    sizes = next(s for s in report.studies if s.name == "step_sizes")
    assert len(sizes.runs[-1].time) == 50_000
    fig = _titled(figs, f"{sizes.title}: every member's response")[0]
    assert all(len(_array(t["y"])) <= 2002 for t in fig["data"])


def test_the_border_study_is_scaled_to_the_actuators_responses(actuator):
    from axislab.report.actuator_page import grows, member_scale

    text, report = actuator
    figs = _figures(text)
    s = next(s for s in report.studies if s.name == "no_reversal_border")
    fig = _titled(figs, f"{s.title}: every member's response")[0]
    # The linear loops at small A oscillate and grow (their D/A swings over all of 0..255: its largest error
    # over the last third of the run is larger than over the middle third); those at A >= 0.75 decay.
    growing = [row["member"] for row, ref in zip(s.rows, s.references) if grows(ref)]
    assert growing == ["A=0.15", "A=0.30", "A=0.45", "A=0.60"]
    for row, ref in zip(s.rows, s.references):
        e = np.abs(ref.set_point - np.asarray(ref.position))
        n = len(e)
        assert (e[2 * n // 3:].max() >= e[n // 3:2 * n // 3].max()) == (row["member"] in growing)
        if row["member"] in growing:
            assert np.min(ref.dac) == 0 and np.max(ref.dac) == 255
    # The y range: the non-linear responses and the set point (1) with a 10 % margin, so that the growing
    # linear loops (up to 2.9 steps) run off it instead of squashing the responses.
    own = np.concatenate([np.asarray(r.position, float) / member_scale(row) for row, r in zip(s.rows, s.runs)]
                         + [[1.0]])
    lo, hi = fig["layout"]["yaxis"]["range"]
    span = own.max() - own.min()
    assert lo == pytest.approx(own.min() - 0.1 * span, abs=1e-6)
    assert hi == pytest.approx(own.max() + 0.1 * span, abs=1e-6)
    linear = np.concatenate([np.asarray(r.position, float) / 50 for r in s.references])
    assert linear.max() > hi + 1 and linear.min() < lo - 1
    # The table's blank linear settling times in words.
    rows = _table(text, "lin settle [s]")[:len(s.rows)]
    assert [r["member"] for r in rows] == [row["member"] for row in s.rows]
    for got, row, ref in zip(rows, s.rows, s.references):
        want = row["linear_settling_time_s"]
        if want is None:
            want = "unstable" if row["member"] in growing else ref.status
        assert got["lin settle [s]"] == want, row["member"]
    assert {r["lin settle [s]"] for r in rows if isinstance(r["lin settle [s]"], str)} == {"unstable", "not_settled"}


def test_the_operating_region_is_fig_24(actuator):
    text, _ = actuator
    fig = _titled(_figures(text), "The hybrid actuator's torque range")[0]
    region = next(t for t in fig["data"] if t["name"] == "hybrid, air on (+) (Fig 24)")
    y = _array(region["y"])
    # docs/actuator.md: backdriven, the brake's full 3 x 4.763 tanh 2 = 13.78 N·m adds to the motor's
    # 3.950 N·m stall torque; forward, it takes up to 13.78 N·m from the motor's.
    assert y.max() == pytest.approx(3.950 + 13.78, abs=0.01)
    # The air motor's curve drawn through its own knee: its peak, 4.763 N·m at 30 rad/s (1.5 hp with
    # section 5.2's slopes), and its stall torque at standstill.
    trace = next(t for t in fig["data"] if t["name"] == "air motor")
    w, motor = _array(trace["x"]), _array(trace["y"])
    assert motor.max() == pytest.approx(4.763, abs=5e-4) and w[np.argmax(motor)] == pytest.approx(30.0)
    assert motor[np.flatnonzero(w == 0)[0]] == pytest.approx(3.950, abs=5e-4)
    # The jump at standstill is drawn as one: the region's last backdriven point is just below zero speed.
    rw = _array(region["x"])[:len(w)]
    assert np.all(np.diff(rw) > 0) and -1e-6 < rw[rw < 0].max() < 0


# ---- bad input ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("toml, key", [
    ('[sensor]\naperture = "-0.02 in"\n', "sensor.aperture"),
    ('[load]\nmass = "-60 lb"\n[move]\ndistance = "0.5 m"\ntime = "0.3 s"\n', "load.mass"),
    ('[actuator]\nvalve_delay = "-16 ms"\n', "actuator.valve_delay"),
], ids=["locate", "size", "actuator"])
def test_a_bad_file_exits_2_and_writes_nothing(toml, key, tmp_path, capsys):
    from axislab.report import detect
    from axislab.scenario import load

    bad = tmp_path / "bad.toml"
    bad.write_text(toml, encoding="utf-8")
    assert detect(load(bad)) in ("locate", "size", "actuator")
    assert main(["report", str(bad), "-o", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not list(tmp_path.glob("*.html")) and not list(tmp_path.glob("*.tmp-*"))
