"""``axislab report`` of bend and magnet scenarios (docs/report.md): each example's page is written,
self-contained, with its sections; what is drawn is the report's own numbers, and the thesis's numbers
(Oei 1996 Tables 5.3-5.5 typed here again from the thesis, Tables 6.1-6.3 from
``axislab.magnet.thesis_tables``) sit beside them; a bad file writes nothing."""

import html
import re

import numpy as np
import pytest
import report_json as rj

from axislab import examples
from axislab.cli import main

_figures, _array = rj.figures, rj.array

BEND = ("bend-45", "bend-learning", "bend-compare")
MAGNET = ("clamp-magnet", "clamp-magnet-thesis-curve")

# Oei 1996, Tables 5.3 and 5.5 as printed (overbend, actual angle) [deg]; the bends of each table's one part.
TABLE_5_3 = [(45.00, 14.02), (52.50, 23.54), (60.00, 33.19), (67.50, 41.11), (70.45, 41.94), (73.82, 45.05)]
TABLE_5_5 = [(45.00, 13.91), (69.84, 40.71), (73.26, 44.35), (73.89, 44.93)]
# Oei 1996 Table 5.4: desired angle -> (bender mean, bender std, protractor mean, protractor std).
TABLE_5_4 = {30: (29.69, 0.0484, 30.10, 0.2104), 60: (59.60, 0.1289, 59.98, 0.1784)}
# Oei 1996 Table 6.4 (measured force [lbf] against current [A]), section 6.5.
TABLE_6_4 = {0.5: 37.34, 0.75: 52.7, 1.0: 87.9, 1.25: 101.0, 1.5: 157.4, 1.75: 228.4, 2.0: 243.8, 3.0: 507.4}


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """Each example's page written by the command, with the report it was drawn from (captured from the
    page module's ``sections``, so that each scenario runs once), the exit code and the ``--json`` envelope."""
    from axislab.report import bend_page, magnet_page

    out, captured = {}, {}
    with pytest.MonkeyPatch.context() as mp:
        for mod in (bend_page, magnet_page):
            def sections(page, report, progress=None, _sections=mod.sections):
                captured["report"] = report
                return _sections(page, report, progress=progress)
            mp.setattr(mod, "sections", sections)
        d = tmp_path_factory.mktemp("report")
        for name in BEND + MAGNET:
            f = d / f"{name}.html"
            code = main(["report", str(examples.path(f"{name}.toml")), "-o", str(f), "--json"])
            out[name] = (code, f, captured.pop("report"))
    return out





def _tables(text):
    """Every sortable table of the page: ``(headers, rows)``, a cell its ``data-v`` number or its text."""
    out = []
    for head, body in re.findall(r'<table class="axislab"><thead><tr>(.*?)</tr></thead><tbody>(.*?)</tbody>', text):
        heads = re.findall(r"<th[^>]*>(.*?)</th>", head)
        rows = [[float(v) if v else (t or None) for v, t in re.findall(r'<td(?: data-v="([^"]*)")?>(.*?)</td>', row)]
                for row in re.findall(r"<tr>(.*?)</tr>", body)]
        out.append((heads, rows))
    return out


def _column(table, head):
    heads, rows = table
    j = heads.index(head)
    return [r[j] for r in rows]


def _trace(fig, name):
    return next(t for t in fig["data"] if t.get("name") == name)


@pytest.mark.parametrize("name", BEND + MAGNET)
def test_each_example_page_is_written_and_self_contained(name, pages):
    code, f, report = pages[name]
    assert code == 0
    text = f.read_text(encoding="utf-8")
    assert "<script src=" not in text and not re.search(r'<(script|link|img)[^>]+(src|href)=', text)
    assert text.count("Plotly.newPlot(") == len(re.findall(r"data-axislab-figure", text)) > 0
    assert html.escape(report.title) in text


def test_the_bend_45_page_draws_its_bends_beside_table_5_3(pages):
    from axislab.report.bend_page import springback

    _, f, report = pages["bend-45"]
    text = f.read_text(encoding="utf-8")
    (r,) = report.runs
    its = r.iterations
    figs = _figures(text)
    assert len(figs) == 2                      # the bends, the arm
    bends = figs[0]
    assert [_array(_trace(bends, "commanded (overbend)")[k]).tolist() for k in "xy"] == \
        [[it.step for it in its], [it.commanded_deg for it in its]]
    for label, key in (("measured (bender, eq 5.2)", "measured_deg"), ("true (protractor)", "true_deg"),
                       ("held (the arm's farthest)", "held_deg"), ("error", "error_deg")):
        assert np.allclose(_array(_trace(bends, label)["y"]), [getattr(it, key) for it in its]), label
    assert np.allclose(_array(_trace(bends, "springback (held − true)")["y"]), [it.held_deg - it.true_deg for it in its])
    # The tolerance band: the target ± the run's tolerance, across every bend.
    band = _array(_trace(bends, "target 45° ± 0.5°")["y"])
    assert (band.min(), band.max()) == (44.5, 45.5)
    assert _array(_trace(bends, "target 45° ± 0.5°")["x"]).max() == len(its) + 0.5
    # The thesis's bends, drawn and tabled beside axislab's.
    assert np.allclose(_array(_trace(bends, "Table 5.3: overbend")["y"]), [b[0] for b in TABLE_5_3])
    assert np.allclose(_array(_trace(bends, "Table 5.3: actual")["y"]), [b[1] for b in TABLE_5_3])
    assert "Beside Oei 1996 Table 5.3" in text
    beside = next(t for t in _tables(text) if "overbend [deg] (Table 5.3)" in t[0])
    assert _column(beside, "overbend [deg] (Table 5.3)") == [b[0] for b in TABLE_5_3]
    assert _column(beside, "actual [deg] (Table 5.3)") == [b[1] for b in TABLE_5_3]
    assert np.allclose(_column(beside, "commanded [deg] (axislab)"), [it.commanded_deg for it in its])
    # The reason for the difference, and the cell's own time per bend.
    per = np.diff([0] + [it.elapsed_s for it in its])
    assert "scatters by ±2° about any fit" in text and f"{per.min():.2f}-{per.max():.2f} s a bend" in text
    # The results table: the run's final reading and the last bend's springback.
    results = _tables(text)[0]
    assert _column(results, "measured [deg]") == [r.final_measured]
    assert np.isclose(_column(results, "springback [deg]")[0], springback(its[-1]))
    # The arm: every move's extremes drawn (the envelope keeps them), in the sequence's time.
    arm = [t for t in figs[1]["data"] if t["legendgroup"] == "arm angle"]
    assert len(arm) == len(r.moves)
    for t, t0, m in zip(arm, r.move_starts, r.moves):
        y, x = _array(t["y"]), _array(t["x"])
        assert np.isclose(y.max(), m.angle.max(), atol=1e-4) and np.isclose(y.min(), m.angle.min(), atol=1e-4)
        assert np.isclose(x[0], t0 + m.time[0], atol=1e-5) and np.isclose(x[-1], t0 + m.time[-1], atol=1e-4)


def test_the_learning_page_has_each_angle_and_no_thesis_table(pages):
    _, f, report = pages["bend-learning"]
    text = f.read_text(encoding="utf-8")
    figs = _figures(text)
    assert len(figs) == 2 * len(report.runs) == 6
    for r, fig in zip(report.runs, figs[::2]):
        assert f"{r.target:g}°: {r.status} after {r.bends} bends" in text
        assert np.allclose(_array(_trace(fig, "measured (bender, eq 5.2)")["y"]),
                           [it.measured_deg for it in r.iterations])
    # The learning algorithm is beyond the thesis: no table of the thesis is set beside it.
    assert "Beside Oei 1996" not in text


def test_the_comparison_page_sets_the_algorithms_side_by_side(pages):
    _, f, report = pages["bend-compare"]
    text = f.read_text(encoding="utf-8")
    (c,) = report.comparisons
    (fig,) = _figures(text)
    for name in ("proportional", "curvature", "learning"):
        rows = [r for r in c.rows if r.algorithm == name]
        bends, times, excess = [t for t in fig["data"] if t["name"] == name]
        assert np.allclose(_array(bends["x"]), [r.target for r in rows])
        assert np.allclose(_array(bends["y"]), [np.mean(r.bends) for r in rows])
        # The bars reach the part of most bends.
        assert np.allclose(_array(bends["y"]) + _array(bends["error_y"]["array"]), [max(r.bends) for r in rows])
        assert np.allclose(_array(times["y"]), [np.mean(r.times) for r in rows])
        assert np.allclose(_array(excess["y"]), [r.largest_excess for r in rows])
    # The thesis's single 45° parts: 6 bends (Table 5.3), 4 (Table 5.5).
    stars = [t for t in fig["data"] if t["name"] == "Oei 1996, one part at 45°"]
    assert _array(stars[0]["y"]).tolist() == [len(TABLE_5_3), len(TABLE_5_5)]
    assert _array(stars[1]["y"]).tolist() == [14.28, 9.23]
    table = _tables(text)[0]
    assert len(table[1]) == len(c.rows) and _column(table, "bends (mean)") == [float(np.mean(r.bends)) for r in c.rows]


def test_a_batch_page_sets_table_5_4_beside_its_statistics(tmp_path):
    from axislab.bending.report import bend_report

    s = tmp_path / "batch.toml"
    s.write_text('angles = [30, 60]\nparts = 3\nseed = 2\n[material]\nname = "phosphor-bronze"\n'
                 '[algorithm]\nkind = "curvature"\n', encoding="utf-8")
    out = tmp_path / "b.html"
    assert main(["report", str(s), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    stats = bend_report(s).statistics
    figs = _figures(text)
    assert len(figs) == 2 * len(stats)
    for st, parts, readings in zip(stats, figs[::2], figs[1::2]):
        for r in st.runs:
            t = next(t for t in parts["data"] if t["name"].startswith(f"part {r.part} "))
            assert np.allclose(_array(t["y"]), [it.measured_deg for it in r.iterations])
        assert np.allclose(_array(_trace(readings, "bender (last reading)")["y"]), st.bender)
    beside = next(t for t in _tables(text) if "bender mean (Table 5.4)" in t[0])
    assert _column(beside, "bender mean (Table 5.4)") == [TABLE_5_4[a][0] for a in (30, 60)]
    assert _column(beside, "protractor std (Table 5.4)") == [TABLE_5_4[a][3] for a in (30, 60)]
    assert np.allclose(_column(beside, "protractor mean (axislab)"), [st.mean_protractor for st in stats])


def test_thesis_experiments_are_recognised_by_algorithm_target_and_bound():
    from axislab.bending.algorithms import BendRun, Iteration
    from axislab.report.bend_page import thesis_experiment

    it = (Iteration(1, 45.0, 44.8, 0.2, 2.2, 45.7, 45.0),)

    def bend(algorithm, target=45.0, gain=0.75, bound=10.0, material="phosphor-bronze"):
        return BendRun(algorithm, target, "ok", it, material, {"gain": gain, "tolerance_deg": 0.5, "bound_deg": bound,
                                                               "max_iterations": 10, "noise_deg": None})
    assert thesis_experiment(bend("proportional")) == "Table 5.3"
    assert thesis_experiment(bend("proportional", bound=None)) == "Table 5.2"
    assert thesis_experiment(bend("curvature", gain=None, bound=None)) == "Table 5.5"
    assert thesis_experiment(bend("proportional", bound=5.0)) is None
    assert thesis_experiment(bend("proportional", gain=0.5)) is None
    assert thesis_experiment(bend("proportional", target=30.0)) is None
    assert thesis_experiment(bend("learning", gain=None, bound=None)) is None
    assert thesis_experiment(bend("curvature", material="soft-copper")) is None


def test_the_magnet_page_draws_the_report_beside_tables_6_1_to_6_4(pages):
    from axislab.magnet.bh import MU0
    from axislab.magnet.circuit import INCH, LBF
    from axislab.magnet.thesis_tables import thesis_tables

    _, f, report = pages["clamp-magnet"]
    text = f.read_text(encoding="utf-8")
    rows, design, curve = report.rows, report.design, report.setup.curve
    figs = {fig["layout"]["title"]["text"].split(",")[0].split(":")[0]: fig for fig in _figures(text)}
    force = figs["Clamp force against current"]
    i = [r.current for r in rows]
    for label, key in (("ideal iron (eq 6.24)", lambda r: r.ideal), ("thesis's method (eqs 6.25-6.37)",
                       lambda r: r.thesis.force), ("non-linear circuit", lambda r: r.circuit.force)):
        t = _trace(force, label)
        assert np.allclose(_array(t["x"]), i) and np.allclose(_array(t["y"]), [key(r) / LBF for r in rows]), label
        assert np.allclose(_array(t["customdata"]), [key(r) for r in rows])       # the hover's newtons
    assert np.allclose(_array(_trace(force, "Oei 1996 Table 6.3 (theory)")["y"]), [t.force_lbf for t in thesis_tables()])
    measured = _trace(force, "Oei 1996 Table 6.4 (measured)")
    assert dict(zip(_array(measured["x"]), _array(measured["y"]))) == TABLE_6_4
    # The B-H curve, the core's operating point at each current on it.
    bh = figs["B-H curve (1018 steel) with the circuit's operating points (Fig 6.10)"]
    core = _trace(bh, "core (non-linear circuit) at each current")
    b = [r.circuit.core_flux_density for r in rows]
    assert np.allclose(_array(core["y"]), b) and np.allclose(_array(core["x"]), curve.field(np.array(b)))
    assert np.allclose(_array(_trace(bh, "tabulated (13 points)")["y"]), curve.B[1:])
    # The design search: the current each gap needs, every candidate in the table, the least power starred.
    gaps = figs["Current for 150 lbf (target × margin) against turns"]
    for t in gaps["data"]:
        x = next(g for g in {c.gap for c in design.candidates} if t["name"] == f"gap {g / INCH:.3f} in")
        cs = sorted({(c.turns, c.current) for c in design.candidates if c.gap == x})
        assert np.allclose(_array(t["x"]), [c[0] for c in cs]) and np.allclose(_array(t["y"]), [c[1] for c in cs])
    # The current axis holds the currents drawn and the limit, and not much more (a log axis's range is in
    # decades: the limit's label, placed at y = 3 by add_hline, once stretched it to 10^3 A).
    drawn = np.concatenate([_array(t["y"]) for t in gaps["data"]] + [[design.limits["max_current"]]])
    lo, hi = gaps["layout"]["yaxis"]["range"]
    assert lo < np.log10(drawn.min()) and hi > np.log10(drawn.max())
    assert 10 ** hi < 1.5 * drawn.max() and 10 ** lo > drawn.min() / 1.5
    # The limit's label beside its line.
    label = next(a for a in gaps["layout"]["annotations"] if a["text"].startswith("current limit"))
    assert label["text"] == "current limit 3 A" and label["yref"] == "y"
    assert np.isclose(10 ** label["y"], design.limits["max_current"])
    search = figs["Design search for 150 lbf"]
    star = next(t for t in search["data"] if t["name"].startswith("least power"))
    assert (_array(star["x"])[0], _array(star["y"])[0]) == (design.best.turns, design.best.power)
    table = next(t for t in _tables(text) if "reason" in t[0])
    assert len(table[1]) == len(design.candidates)
    assert min(p for p, ok in zip(_column(table, "power [W]"), _column(table, "feasible")) if ok == "yes") \
        == design.best.power
    # Every limit a reason quotes has its unit: "current density 6.15 A/mm² > 3 A/mm²".
    reasons = [r for c in _column(table, "reason") for r in html.unescape(c).split("; ")]
    density = [r for r in reasons if r.startswith("current density")]
    assert density and all(re.fullmatch(r"current density [0-9.]+ A/mm² > 3 A/mm²", r) for r in density), density
    # Beside the thesis: the seed's columns are thesis_tables's, axislab's the report's.
    beside = next(t for t in _tables(text) if "Table 6.3 [lbf]" in t[0])
    seed = thesis_tables()
    assert _column(beside, "Table 6.3 [lbf]") == [t.force_lbf for t in seed]
    assert np.allclose(_column(beside, "μ4/μ0 (Table 6.1)"), [t.mu4 / MU0 for t in seed])
    assert np.allclose(_column(beside, "μ2/μ0 (Table 6.2)"), [t.mu2 / MU0 for t in seed])
    assert np.allclose(_column(beside, "μ6/μ0 (axislab)"), [r.thesis.permeabilities["mu6"] / MU0 for r in rows])
    assert [TABLE_6_4.get(x) for x in i] == _column(beside, "Table 6.4 measured [lbf]")
    worst = max(abs(r.circuit.force / LBF / t.force_lbf - 1) for r, t in zip(rows, seed))
    assert f"the circuit within {100 * worst:.1f} %" in text and "a coincidence of two curves" in text


def test_the_thesis_curve_page_marks_table_6_1s_points(pages):
    from axislab.magnet.bh import MU0
    from axislab.magnet.thesis_tables import implied_points, thesis_tables

    _, f, report = pages["clamp-magnet-thesis-curve"]
    text = f.read_text(encoding="utf-8")
    figs = _figures(text)
    assert len(figs) == 3 and "Design search" not in text             # no [design] table: no search
    bh = figs[1]
    pts = _trace(bh, "Table 6.1's points (eqs 6.25-6.28)")
    assert np.allclose(_array(pts["y"]), [p[0] for p in implied_points()]) and len(_array(pts["y"])) == 22
    # On this curve the thesis's method gives back Table 6.1 (docs/magnet.md: within 0.05 %).
    beside = next(t for t in _tables(text) if "Table 6.3 [lbf]" in t[0])
    assert np.allclose(_column(beside, "μ4/μ0 (axislab)"), [t.mu4 / MU0 for t in thesis_tables()], rtol=5e-4)
    perm = figs[2]
    assert np.allclose(_array(_trace(perm, "μ6/μ0 (Table 6.1)")["y"]), [t.mu6 / MU0 for t in thesis_tables()])
    assert "Table 6.3 was not computed from Tables 6.1-6.2 as printed" in text


def test_a_magnet_of_another_geometry_gets_no_thesis_columns(tmp_path):
    s = tmp_path / "m.toml"
    s.write_text('gap = "0.020 in"\ncurrents = ["1 A", "2 A"]\n[coil]\nturns = 200\n', encoding="utf-8")
    out = tmp_path / "m.html"
    assert main(["report", str(s), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    # Tables 6.1-6.4 are of the 0.010 in gap: at 0.020 in they would stand beside another magnet.
    assert "Beside Oei 1996" not in text and "Table 6.3" not in text
    assert len(_figures(text)) == 2


@pytest.mark.parametrize("body, key", [
    ('angles = [200]\n[material]\nname = "phosphor-bronze"\n', "angles[0]"),
    ('gap = "0.010 in"\ncurrents = ["1 A"]\n[coil]\nturns = 0\n', "coil.turns"),
])
def test_a_bad_file_exits_2_and_writes_nothing(body, key, tmp_path, capsys):
    s = tmp_path / "bad.toml"
    s.write_text(body, encoding="utf-8")
    assert main(["report", str(s), "-o", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert key in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.glob("*.html")) and not list(tmp_path.glob("*.tmp-*"))
