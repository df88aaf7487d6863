"""``axislab report SCENARIO -o REPORT.html`` (docs/report.md): one self-contained page, offline, with
the contour and compare sections; bad input refused before any work."""

import json
import os
import re

import numpy as np
import pytest
import report_json as rj

from axislab import examples
from axislab.cli import main

GCODE = examples.path("ubc-gcode.toml")
COMPARE = examples.path("compare-thesis.toml")


@pytest.fixture(scope="module")
def gcode_page(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "gcode.html"
    assert main(["report", str(GCODE), "-o", str(out)]) == 0
    return out.read_text(encoding="utf-8")


_figures, _array = rj.figures, rj.array


def test_the_page_is_self_contained(gcode_page):
    # No resource fetched from anywhere: no src= or href= to a URL, and plotly.js inlined once.
    assert not re.search(r'<(script|link|img)[^>]+(src|href)=', gcode_page)
    assert gcode_page.count("Plotly.newPlot(") == len(re.findall(r'data-axislab-figure', gcode_page))
    assert len(re.findall(r"plotly\.js v\d", gcode_page)) == 1


def test_the_gcode_page_has_its_sections(gcode_page):
    from axislab.contour.report import contour_report

    report = contour_report(GCODE)
    runs = [r for r in report.results if hasattr(r, "position")]
    figs = _figures(gcode_page)
    # One X-Y figure and one time-series figure per path, one path-error figure per run.
    assert len(figs) == 2 * len({r.path.name for r in runs}) + len(runs)
    xy = figs[0]["data"]
    first = [r for r in runs if r.path.name == runs[0].path.name]
    assert [t["name"] for t in xy[1:]] == [r.controller.name for r in first]
    # Each run's own colour and style, in the X-Y and the time series alike.
    styles = [(t["line"]["color"], t["line"].get("dash", "solid")) for t in xy[1:]]
    assert len(set(styles)) == len(styles)
    # The results table: a row per run with its max error as axislab computes it.
    for r in runs:
        assert f'data-v="{r.max_path_error!r}"' in gcode_page
    # The largest errors listed with their G-code line.
    assert "G-code line" in gcode_page


def test_compare_thesis_fits_in_10_mb(tmp_path):
    out = tmp_path / "compare.html"
    assert main(["report", str(COMPARE), "-o", str(out)]) == 0
    size = os.path.getsize(out)
    assert size <= 10e6, f"{size / 1e6:.2f} MB"
    text = out.read_text(encoding="utf-8")
    # Eleven controllers on three paths, each in a style of its own.
    xy = [f for f in _figures(text) if f["layout"]["title"]["text"].endswith("(drag to zoom, click a legend entry to hide it)")]
    assert len(xy) == 3
    for f in xy:
        runs = f["data"][1:]
        assert len({(t["line"]["color"], t["line"].get("dash", "solid")) for t in runs}) == len(runs)


@pytest.mark.parametrize("argv, where", [
    (["report", "missing.toml", "-o", "x.html"], "missing.toml"),
    (["report", "{tmp}/none.toml", "-o", "{tmp}/x.html"], "scenario"),      # tables of no kind
    (["report", str(GCODE), "-o", "{tmp}/no/such/folder/x.html"], "-o"),
    (["report", str(GCODE), "-o", "{tmp}"], "-o"),
    (["report", str(GCODE)], "-o"),
])
def test_bad_input_exits_2_and_writes_nothing(argv, where, tmp_path, capsys):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    # A scenario whose tables are of no kind (every kind has a page or will have one: none stays refused).
    (tmp_path / "none.toml").write_text('title = "no kind"\n[extra]\nx = 1\n', encoding="utf-8")
    try:
        code = main(argv)
    except SystemExit as e:            # argparse's own refusal (a missing -o)
        code = e.code
    assert code == 2
    err = capsys.readouterr().err
    assert where in err and "Traceback" not in err
    assert not list(tmp_path.glob("*.html")) and not list(tmp_path.glob("*.tmp-*"))



def test_json_says_what_was_written(tmp_path, capsys):
    out = tmp_path / "g.html"
    assert main(["report", str(GCODE), "-o", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["command"] == "report" and len(d["results"]) == 1
    r = d["results"][0]
    assert r["file"] == str(out) and r["kind"] == "contour" and r["size_bytes"] == os.path.getsize(out)
    assert r["figures"] == len(_figures(out.read_text(encoding="utf-8"))) and r["runs"] == 4


def test_the_sweep_page_has_its_front_presets_and_heat_maps(tmp_path):
    import html

    import numpy as np

    from axislab.contour.sweep import sweep_report
    from axislab.report.sweep_page import objective_title, parameter_title

    sweep = examples.path("sweep-corner.toml")
    out = tmp_path / "s.html"
    assert main(["report", str(sweep), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    figs = _figures(text)
    res = sweep_report(sweep).results[0]
    front, heat = figs[0]["data"], figs[1:]
    names = [t["name"] for t in front]
    assert names[:2] == [f"{c} (108 ok points)" for c in res.controllers]
    line = next(t for t in front if t["name"].startswith("Pareto front"))
    assert len(_array(line["x"])) == len(res.pareto())
    # The front is of the grid's points, not of every setting: the title says so.
    assert "the Pareto front of the grid's 108 points × 2 controllers only" in figs[0]["layout"]["title"]["text"]
    # Axes and hover in words with units, not field names: each point's settings, one per swept parameter.
    assert figs[0]["layout"]["xaxis"]["title"]["text"] == "traverse time [s]"
    assert figs[0]["layout"]["yaxis"]["title"]["text"] == "max path error [BLU]"
    assert [parameter_title(p) for p in res.spec.parameters] == \
        ["δ_static [BLU]", "allowance on the ramp lag", "velocity averaging [master periods]"]
    assert all(f"{parameter_title(p)} = " in front[0]["hovertemplate"] for p in res.spec.parameters)
    assert "_blu" not in front[0]["hovertemplate"] and "controller." not in front[0]["hovertemplate"]
    stars = next(t for t in front if t["name"].startswith("Table 4.1 presets"))
    assert sum(len(s.split(" = ")) for s in stars["text"]) == len(res.presets)
    # A heat map per objective but peak current, which is the current limit, 10 A, in every cell
    # (docs/sweep.md): a note says so instead of a map with an invented colour scale.
    kx, ky = res.spec.heatmap
    vx, vy = np.asarray(res.values[kx]), np.asarray(res.values[ky])
    ok = {c: res.status_by[c] == "ok" for c in res.controllers}
    peak = np.concatenate([res.figures_by[c]["peak_current"][ok[c]] for c in res.controllers])
    assert np.all(peak == 10.0)
    drawn = [o for o in res.spec.objectives if o != "peak_current"]
    assert [f["layout"]["title"]["text"].split(": ")[1].split(",")[0] for f in heat] == \
        [objective_title(o) for o in drawn]
    assert html.escape("peak current is 10 A in every cell of every controller (108 cells") in text
    # Each cell the best value of the objective over the other parameter, as computed here from the
    # sweep's rows: the true values, whatever the colour scale.
    for f, o in zip(heat, drawn):
        for k, c in enumerate(res.controllers):
            z = _array(f["data"][k]["z"])
            t = np.where(ok[c], res.figures_by[c][o], np.nan)
            for j, y in enumerate(np.unique(vy)):
                for i, x in enumerate(np.unique(vx)):
                    assert np.isclose(z[j][i], np.nanmin(t[(vx == x) & (vy == y)]))
        assert f["layout"]["xaxis"]["title"]["text"] == "δ_static [BLU]"
    # Traverse time at δ = 0 and allowance 0.25 (1.40 s, against 0.26-0.30 s over most cells) would take
    # the whole colour scale: the scale stops at Tukey's far-out fence, Q3 + 3 IQR of the cells, and the
    # title says how many cells lie beyond it.
    tt = heat[0]
    cells = np.concatenate([_array(t["z"]).ravel() for t in tt["data"]])
    q1, q3 = np.percentile(cells, [25, 75])
    assert np.isclose(tt["data"][0]["zmax"], q3 + 3 * (q3 - q1)) and tt["data"][0]["zmin"] == cells.min()
    beyond = int(np.sum(cells > q3 + 3 * (q3 - q1)))
    assert cells.max() > 1.4 and beyond >= 1
    assert f"{beyond} cells beyond them" in tt["layout"]["title"]["text"]
    # The path errors have no far outlier: their scale is their whole range.
    err = heat[1]
    cells = np.concatenate([_array(t["z"]).ravel() for t in err["data"]])
    assert (err["data"][0]["zmin"], err["data"][0]["zmax"]) == (cells.min(), cells.max())
    assert "clipped" not in err["layout"]["title"]["text"]


def test_the_design_page_marks_its_margins_fits_its_step_and_zooms_its_roots(tmp_path):
    import numpy as np

    from axislab.design.reports import loop_report
    from axislab.report.design_page import near_crossover

    design = examples.path("bender-design.toml")
    out = tmp_path / "d.html"
    assert main(["report", str(design), "-o", str(out)]) == 0
    figs = _figures(out.read_text(encoding="utf-8"))
    designs = loop_report(design).results
    titles = [f["layout"]["title"]["text"] for f in figs]
    for d in designs:
        bode = next(f for f, t in zip(figs, titles) if t.startswith(f"{d.name}: Bode"))
        if np.isfinite(d.phase_margin_deg) and np.isfinite(d.crossover):
            pm = next(t for t in bode["data"] if t["name"].startswith("PM = "))
            assert pm["name"] == f"PM = {d.phase_margin_deg:.1f}°"
            # The mark spans the phase margin, at the crossover.
            x, y = _array(pm["x"]), _array(pm["y"])
            assert np.allclose(x, d.crossover) and np.isclose(y[1] - y[0], d.phase_margin_deg)
        step = [f for f, t in zip(figs, titles) if t.startswith(f"{d.name}: unit step")]
        if step and np.isfinite(d.step.settling_time):
            # The horizon is 2.5 settling times (Oei's 1.9 s settling is shown over 4.8 s, not 26 s).
            assert np.isclose(_array(step[0]["data"][0]["x"])[-1], 2.5 * d.step.settling_time)
        roots = np.concatenate([d.closed_loop.poles(), d.closed_loop.zeros()])
        views = [f for f, t in zip(figs, titles) if t.startswith(f"{d.name}: ") and "closed-loop roots" in t]
        assert len(views) == (2 if near_crossover(roots, d.crossover) is not None else 1)
        (x0, x1), (y0, y1) = views[0]["layout"]["xaxis"]["range"], views[0]["layout"]["yaxis"]["range"]
        assert np.all((roots.real > x0) & (roots.real < x1) & (roots.imag > y0) & (roots.imag < y1))


def test_root_views_hold_their_roots():
    import numpy as np

    from axislab.report.design_page import near_crossover, root_view

    r = np.array([-0.245, -3, -55 + 260j, -55 - 260j, -1.6 + 2.5j, -1.6 - 2.5j])
    (x0, x1), (y0, y1) = root_view(r)
    assert x0 < -55 and x1 > 0 and y0 < -260 and y1 > 260
    near = near_crossover(r, 2.24)
    assert sorted(np.abs(near)) == sorted(np.abs(r[np.abs(r) <= 11.2]))
    assert near_crossover(r[:2], 2.24) is None          # all near: one view
    assert near_crossover(r, float("nan")) is None


def test_out_writes_the_scenarios_own_pngs_beside_the_page(tmp_path):
    # The static figures stay for papers: `axislab report ... --out DIR` writes what the scenario's own
    # command writes with --out.
    scenario = str(examples.path("bender-eq42.toml"))
    assert main(["report", scenario, "-o", str(tmp_path / "p.html"), "--out", str(tmp_path / "report")]) == 0
    assert main(["design", "loop", scenario, "--out", str(tmp_path / "loop")]) == 0
    assert main(["design", "discretize", scenario, "--out", str(tmp_path / "disc")]) == 0
    pngs = sorted(p.name for p in (tmp_path / "report").iterdir())
    own = sorted(p.name for d in ("loop", "disc") for p in (tmp_path / d).iterdir())
    assert pngs == own and pngs and all(n.endswith(".png") for n in pngs)


def _run_figures(scenario, tmp_path, name):
    out = tmp_path / f"{name}.html"
    assert main(["report", str(examples.path(scenario)), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    return text, rj.by_title(text)


def test_the_results_show_each_runs_status(tmp_path):
    from axislab.contour.report import contour_report

    text, _ = _run_figures("ubc-disturbance.toml", tmp_path, "d")
    # Both runs fail (docs/contour.md): the page must say how, as `axislab contour` does.
    for r in contour_report(examples.path("ubc-disturbance.toml")).results:
        assert r.status != "ok" and f"<td>{r.status_text()}</td>" in text


def test_the_error_along_the_part_leaves_out_the_stop_and_spreads_its_marks(tmp_path):
    from axislab.contour.report import contour_report

    _, figs = _run_figures("ubc-corner-500rpm.toml", tmp_path, "c")
    for r in contour_report(examples.path("ubc-corner-500rpm.toml")).results:
        fig = next(f for t, f in figs.items() if t.startswith(f"{r.controller.name} on "))
        colour = rj.array(fig["data"][0]["marker"]["color"])
        # The colours are path errors, the stop's overshoot (the stop error, e.g. the simple servo's
        # 737.7 BLU against its 510 BLU path error, docs/contour.md) left out, the largest drawn kept.
        assert colour.max() == pytest.approx(r.max_path_error, rel=1e-6)
        if r.stop_error > r.max_path_error:
            assert "stop error, not drawn" in fig["layout"]["title"]["text"]
        marks = np.c_[rj.array(fig["data"][1]["x"]), rj.array(fig["data"][1]["y"])]
        size = np.hypot(*(r.position.max(axis=0)[:2] - r.position.min(axis=0)[:2]))
        gaps = [np.hypot(*(a - b)) for i, a in enumerate(marks) for b in marks[i + 1:]]
        assert min(gaps, default=np.inf) > 0.02 * size


def test_a_controller_keeps_its_style_on_every_path(tmp_path):
    _, figs = _run_figures("compare-thesis.toml", tmp_path, "ct")
    seen = {}
    xy = [f for t, f in figs.items() if "the path of every run" in t]
    assert len(xy) == 3
    for f in xy:
        for t in f["data"][1:]:
            seen.setdefault(t["name"], set()).add((t["line"]["color"], t["line"].get("dash", "solid")))
    assert all(len(s) == 1 for s in seen.values()) and len({next(iter(s)) for s in seen.values()}) == len(seen)


def test_a_machine_in_mm_is_drawn_in_mm_true_to_shape(tmp_path):
    _, figs = _run_figures("mm-machine.toml", tmp_path, "mm")
    fig = next(f for t, f in figs.items() if t.startswith("circle r 10 mm: the path"))
    assert fig["layout"]["xaxis"]["title"]["text"].endswith("[mm]")
    prog = fig["data"][0]
    x, y = rj.array(prog["x"]), rj.array(prog["y"])
    # x has 800 BLU/mm and y 1000 (examples/mm-machine.toml): in BLU the circle is an ellipse; in mm it is
    # the programmed 10 mm circle.
    assert np.ptp(x) == pytest.approx(20.0, rel=0.01) and np.ptp(y) == pytest.approx(20.0, rel=0.01)


def test_the_tune_page_marks_the_optima_of_the_search(tmp_path):
    from axislab.contour.tune import tune_report

    _, figs = _run_figures("tune-corner.toml", tmp_path, "t")
    for r in tune_report(examples.path("tune-corner.toml")).results:
        fig = next(f for t, f in figs.items() if t.startswith(f"{r.path.name}, {r.controller}: every run"))
        assert sum(len(rj.array(t["x"])) for t in fig["data"] if "runs)" in t["name"]) == r.record.runs
        if r.best is not None:
            star = next(t for t in fig["data"] if t["name"].startswith("optimum within 20 BLU"))
            best = r.point(r.best)
            assert rj.array(star["x"])[0] == pytest.approx(best["max_path_error_blu"])
            assert rj.array(star["y"])[0] == pytest.approx(best["traverse_time_s"])
            assert best["max_path_error_blu"] <= 20.0
        lines = sorted(s["x0"] for s in fig["layout"]["shapes"])
        assert lines == [10.0, 20.0]


def test_the_error_scale_is_in_blu_and_um_where_the_machine_says_what_a_blu_is(tmp_path):
    from axislab.contour.report import contour_report

    # One BLU per µm on both axes (examples/gcode-g64.toml: 1000 BLU/mm): the bar's ticks name both.
    _, figs = _run_figures("gcode-g64.toml", tmp_path, "g")
    r = contour_report(examples.path("gcode-g64.toml")).results[0]
    bar = next(f for t, f in figs.items() if "along the part" in t)["data"][0]["marker"]["colorbar"]
    per = 1000.0 / r.blu_per_mm[0]
    assert bar["ticktext"] == [f"{b:g} BLU = {b * per:.3g} µm" for b in bar["tickvals"]]
    # 800 and 1000 BLU/mm (examples/mm-machine.toml): a BLU distance is no distance on the part, so the
    # colours are the µm distance.
    _, figs = _run_figures("mm-machine.toml", tmp_path, "mm")
    for r in contour_report(examples.path("mm-machine.toml")).results:
        f = next(f for t, f in figs.items() if t.startswith(f"{r.controller.name} on {r.path.name}: path error"))
        marker = f["data"][0]["marker"]
        assert marker["colorbar"]["title"]["text"] == "µm"
        assert rj.array(marker["color"]).max() == pytest.approx(np.max(r.path_error_um[r.path_rows]), rel=1e-5)
