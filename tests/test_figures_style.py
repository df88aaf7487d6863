"""The PNG figures of contour and compare runs (``--out``): a style per series however many, an
enlargement a stated multiple of the largest path error centred on the corner or the largest error,
titles true to the path, chatter drawn as a band that holds every sample, file names as slugs, and a
progress bar while the figures are drawn. Reference values are the runs' own arrays, the corner path's
definition (Seethaler 1993, ``sample.m``) and distances computed here."""

import io
import pathlib
import re
import types

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.patches import Rectangle

from axislab.contour import plots
from axislab.plot import BAND_COLUMNS, MEAN_SAMPLES, line_style, style

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "compare-thesis.toml"


@pytest.fixture(scope="module")
def report():
    from axislab.contour.compare import compare_report

    return compare_report(EXAMPLE)


@pytest.fixture(scope="module")
def by_path(report):
    out = {}
    for r in report.results:
        if hasattr(r, "position"):
            out.setdefault(r.path.name, []).append(r)
    return out


def _drawn_lines(ax):
    """The axes' lines that are lines (not a marker alone)."""
    return [ln for ln in ax.lines if ln.get_linestyle() not in ("None", "", " ")]


def _titles(fig):
    return [a.get_title() for a in fig.axes]


def test_72_series_have_72_styles_and_matplotlib_gets_the_same():
    assert len({style(i) for i in range(72)}) == 72
    assert all(style(i)[1] == "solid" for i in range(12))          # up to 12 series: colours alone
    mpl = {"solid": "-", "dash": "--", "dot": ":", "dashdot": "-.", "longdash": (0, (8, 3)),
           "longdashdot": (0, (8, 3, 1, 3))}
    for i in range(72):
        colour, dash = style(i)
        assert line_style(i) == {"color": colour, "linestyle": mpl[dash]}


def _lab(colour):
    """CIELAB (D65) of an sRGB ``#RRGGBB``, by the standard closed form."""
    rgb = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)]) / 255
    lin = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ lin
    f = xyz / np.array([0.95047, 1.0, 1.08883])
    f = np.where(f > 0.008856, np.cbrt(f), 7.787 * f + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def test_the_twelve_colours_can_be_told_apart_and_from_the_background():
    from itertools import combinations

    from axislab.plot import COLOURS

    assert len(COLOURS) == 12
    lab = [_lab(c) for c in COLOURS]
    assert min(np.linalg.norm(a - b) for a, b in combinations(lab, 2)) >= 45      # ΔE76: clearly different
    for back in ("#FFFFFF", "#E5ECF6"):                                             # a PNG's, a page's
        assert min(np.linalg.norm(a - _lab(back)) for a in lab) >= 40


def test_every_line_of_the_eleven_run_overlay_has_its_own_colour_and_dash(by_path):
    runs = by_path["corner 500 rpm"]
    assert len(runs) == 11                     # more than matplotlib's ten colours
    fig = plots.xy_figure(runs)
    for ax in fig.axes:
        lines = _drawn_lines(ax)
        assert len(lines) == 2 + len(runs)     # master, slave reference and every run
        styles = {(to_rgba(ln.get_color()), ln.get_linestyle()) for ln in lines}
        assert len(styles) == len(lines)
    # The runs drawn are the runs' positions (short series: every sample), in the legend by name.
    whole = fig.axes[0]
    for r, ln in zip(runs, _drawn_lines(whole)[2:]):
        assert ln.get_label() == r.controller.name
        assert np.array_equal(ln.get_xdata(), r.position[:, 0]) and np.array_equal(ln.get_ydata(), r.position[:, 1])
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert all(r.controller.name in labels for r in runs)


def test_no_figure_of_the_comparison_repeats_a_style(report):
    figs = report.figures()
    assert len(figs) == 106
    for name, fig in figs.items():
        for ax in fig.axes:
            lines = [ln for ln in _drawn_lines(ax) if not ln.get_label().startswith("_")]
            styles = [(to_rgba(ln.get_color()), ln.get_linestyle()) for ln in lines]
            assert len(set(styles)) == len(styles), name


def test_a_run_keeps_its_style_from_the_overlay_to_its_own_figure(report, by_path):
    figs = report.figures()
    runs = by_path["circle r=5000"]
    overlay = {ln.get_label(): ln.get_color() for ln in _drawn_lines(figs["circle r=5000-xy-all"].axes[0])}
    for r in runs:
        own = _drawn_lines(figs[f"circle r=5000-{r.controller.name}-xy"].axes[0])[2]
        assert own.get_label() == r.controller.name and own.get_color() == overlay[r.controller.name]


_WINDOW = re.compile(r"window (\d+(?:\.\d+)?) BLU = (\d+(?:\.\d+)?) × the largest error \((\d+(?:\.\d+)?) BLU, (.+?)\)")


def _window(fig):
    """``(x limits, y limits, stated side, stated multiple, stated error, run, title)`` of the enlargement."""
    zoom = fig.axes[1]
    title = zoom.get_title()
    m = _WINDOW.search(title)
    assert m, title
    return zoom.get_xlim(), zoom.get_ylim(), float(m[1]), float(m[2]), float(m[3]), m[4], title


def _distance_to_polyline(p, poly):
    """The distance of ``p`` from the polyline ``poly``, by brute force over its segments."""
    best = np.inf
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        t = 0.0 if not ab.any() else min(1.0, max(0.0, float((p - a) @ ab / (ab @ ab))))
        best = min(best, float(np.hypot(*(a + t * ab - p))))
    return best


def _holds(xlim, ylim, p):
    return xlim[0] <= p[0] <= xlim[1] and ylim[0] <= p[1] <= ylim[1]


def test_the_circle_is_enlarged_around_its_largest_error_five_times_that_error(by_path):
    runs = by_path["circle r=5000"]
    fig = plots.xy_figure(runs)
    xlim, ylim, side, multiple, error, run, title = _window(fig)
    worst = max(runs, key=lambda r: r.max_path_error)
    point = worst.position[worst.worst_index, :2]
    # The stated error is the largest of the runs, and it is the distance measured here from the worst
    # point to the slave reference path.
    assert run == worst.controller.name
    assert error == pytest.approx(_distance_to_polyline(point, worst.slave_reference[:, :2]), rel=5e-3)
    assert error == pytest.approx(max(r.max_path_error for r in runs), rel=5e-3)    # 4 digits printed
    assert multiple == 5 and side == pytest.approx(multiple * error, rel=5e-3)
    # The axes are the stated window (square), and hold the point of the largest error.
    assert xlim[1] - xlim[0] == pytest.approx(side, rel=5e-3) and ylim[1] - ylim[0] == pytest.approx(side, rel=5e-3)
    assert _holds(xlim, ylim, point)
    assert "around the largest error" in title
    # The whole view marks the window: a rectangle with the enlargement's bounds.
    rect = [p for p in fig.axes[0].patches if isinstance(p, Rectangle)]
    assert len(rect) == 1
    assert rect[0].get_x() == pytest.approx(xlim[0]) and rect[0].get_width() == pytest.approx(xlim[1] - xlim[0])
    assert rect[0].get_y() == pytest.approx(ylim[0]) and rect[0].get_height() == pytest.approx(ylim[1] - ylim[0])
    for a in fig.axes:
        assert a.get_xlabel() == "x [BLU]" and a.get_ylabel() == "y [BLU]"


def test_no_title_on_the_circle_says_corner(report):
    figs = {k: f for k, f in report.figures().items() if k.startswith("circle")}
    assert len(figs) == 1 + 3 * 11 and not any("corner-" in k for k in figs)
    for name, fig in figs.items():
        for title in _titles(fig):
            assert "corner" not in title, (name, title)
    for name in [k for k in figs if k.endswith("xy") or k.endswith("xy-all")]:
        assert "around the largest error" in figs[name].axes[1].get_title()


def _corner_points(increment, legs, start):
    """The corners of the thesis's zig-zag (``sample.m``): x advances ``increment`` each master period,
    y by ``+increment`` over the first leg, ``-increment`` over the second, ...; a corner ends a leg."""
    steps = [(1.0, 1.0 if k % 2 == 0 else -1.0) for k, n in enumerate(legs) for _ in range(n)]
    samples = np.asarray(start, float) + np.cumsum(np.vstack([[0.0, 0.0], steps]) * increment, axis=0)
    return samples[np.cumsum(legs)[:-1]]


def test_the_corner_path_is_enlarged_at_the_corner_nearest_its_largest_error(by_path):
    runs = by_path["corner 500 rpm"]
    cs = _corner_points(533, [4, 6, 4], [1066, 1066])
    assert cs.tolist() == [[3198, 3198], [6396, 0]]
    fig = plots.xy_figure(runs)
    xlim, ylim, side, multiple, error, run, title = _window(fig)
    worst = max(runs, key=lambda r: r.max_path_error)
    point = worst.position[worst.worst_index, :2]
    nearest = cs[np.argmin(np.hypot(*(cs - point).T))]
    assert ((xlim[0] + xlim[1]) / 2, (ylim[0] + ylim[1]) / 2) == pytest.approx(tuple(nearest))
    assert "at the corner" in title and run == worst.controller.name
    assert multiple == 5 and side == pytest.approx(5 * max(r.max_path_error for r in runs), rel=5e-3)
    assert xlim[1] - xlim[0] == pytest.approx(side, rel=5e-3)


def test_a_window_five_times_the_error_too_large_for_the_view_is_capped_and_says_so(by_path):
    runs = by_path["corner 1000 rpm"]
    largest = max(r.max_path_error for r in runs)          # ~4800 BLU on a part ~28000 BLU wide
    span = np.ptp(np.vstack([runs[0].master] + [r.position[:, :2] for r in runs]), axis=0).max()
    assert 5 * largest > plots.ZOOM_MAX_SHARE * span
    for fig in [plots.xy_figure(runs)] + plots.corner_figures(runs):
        xlim, ylim, side, multiple, error, run, title = _window(fig)
        assert plots.ZOOM_MIN_MULTIPLE <= multiple < 5 and "would be more than 50% of the whole view" in title
        # the multiple to two digits: half the view within its rounding
        assert side == pytest.approx(plots.ZOOM_MAX_SHARE * span, rel=0.02)
        assert side == pytest.approx(multiple * largest, rel=5e-3) and xlim[1] - xlim[0] == pytest.approx(side, rel=5e-3)


def test_each_corner_figure_holds_its_corner(by_path):
    runs = by_path["corner 500 rpm"]
    figs = plots.corner_figures(runs)
    cs = _corner_points(533, [4, 6, 4], [1066, 1066])
    assert len(figs) == len(cs)
    for n, (fig, c) in enumerate(zip(figs, cs), start=1):
        xlim, ylim, side, multiple, error, run, title = _window(fig)
        assert ((xlim[0] + xlim[1]) / 2, (ylim[0] + ylim[1]) / 2) == pytest.approx(tuple(c))
        assert f"at corner {n} of 2" in title and fig.axes[0].get_title() == f"corner 500 rpm: corner {n} of 2"


def test_a_tiny_error_gets_the_smallest_window_and_says_so(by_path):
    r = min(by_path["circle r=5000"], key=lambda r: r.max_path_error)
    assert 5 * r.max_path_error < plots.ZOOM_MIN_SIDE                 # ZPETC: under 2 BLU
    fig = plots.xy_figure([r])
    zoom = fig.axes[1]
    assert zoom.get_xlim()[1] - zoom.get_xlim()[0] == pytest.approx(plots.ZOOM_MIN_SIDE)
    assert "the smallest drawn" in zoom.get_title()
    assert _holds(zoom.get_xlim(), zoom.get_ylim(), r.position[r.worst_index, :2])


def _band_at(collection, t):
    """The vertical extent at each ``t`` of a band's polygon: the lowest and highest of its horizontal
    edges over ``t`` (both neighbours' at a column's boundary)."""
    v = collection.get_paths()[0].vertices
    a, b = v[:-1], v[1:]
    flat = (a[:, 1] == b[:, 1]) & (a[:, 0] != b[:, 0])
    x0, x1, y = np.minimum(a[flat, 0], b[flat, 0]), np.maximum(a[flat, 0], b[flat, 0]), a[flat, 1]
    over = (x0[None, :] <= t[:, None]) & (t[:, None] <= x1[None, :])
    return np.where(over, y, np.inf).min(axis=1), np.where(over, y, -np.inf).max(axis=1)


def _columns_mean(y, columns):
    """Means of ``columns`` equal runs of consecutive samples, computed here."""
    edges = np.linspace(0, len(y), columns + 1).astype(int)
    return np.array([y[a:b].mean() for a, b in zip(edges[:-1], edges[1:])])


def test_chattering_currents_are_a_band_holding_every_sample_and_their_mean(by_path):
    r = [r for r in by_path["corner 1000 rpm"] if r.controller.name == "velocity spline"][0]
    fig = plots.current_figure(r)
    ax = fig.axes[0]
    bands = ax.collections
    assert len(bands) == 2                                        # x and y both chatter
    for k, band in enumerate(bands):
        i = r.current[:, k]
        lo, hi = _band_at(band, r.time)
        assert np.all(lo <= i) and np.all(i <= hi)               # every sample inside its column's band
        assert hi.max() == i.max() and lo.min() == i.min()
        mean = [ln for ln in ax.lines if ln.get_label() == f"{r.axis_names[k]}: mean"][0]
        columns = min(BAND_COLUMNS, len(i) // MEAN_SAMPLES)
        assert np.allclose(mean.get_ydata(), _columns_mean(i, columns), rtol=0, atol=1e-12)
        assert band.get_label() == f"{r.axis_names[k]}: range"


def test_the_chattering_state_line_is_a_band_and_a_quiet_one_a_step_line(by_path):
    chatter = [r for r in by_path["corner 1000 rpm"] if r.controller.name == "velocity spline"][0]
    a3 = plots.error_figure(chatter).axes[2]
    s = chatter.state_line.astype(float)
    assert len(a3.collections) == 1
    lo, hi = _band_at(a3.collections[0], chatter.time)
    assert np.all(lo <= s) and np.all(s <= hi) and lo.min() == 0 and hi.max() == 1
    share = [ln for ln in a3.lines if ln.get_label() == "share of the time high"][0]
    # the share of each run of samples the line is high, and some runs are partly held
    assert np.allclose(share.get_ydata(), _columns_mean(s, min(BAND_COLUMNS, len(s) // MEAN_SAMPLES)), rtol=0, atol=1e-12)
    assert np.any((share.get_ydata() > 0) & (share.get_ydata() < 1))
    quiet = [r for r in by_path["corner 1000 rpm"] if r.controller.name == "P"][0]
    a3 = plots.error_figure(quiet).axes[2]
    assert not a3.collections
    (line,) = a3.lines
    assert np.array_equal(line.get_ydata(), quiet.state_line.astype(float))   # every sample, as steps
    assert line.get_drawstyle() == "steps-post"


def test_a_smooth_series_is_drawn_whole(by_path):
    r = [r for r in by_path["corner 500 rpm"] if r.controller.name == "P"][0]
    a1, a2, _ = plots.error_figure(r).axes
    assert not a1.collections and not a2.collections
    assert np.array_equal(a1.lines[0].get_ydata(), r.path_error)
    assert np.array_equal(a2.lines[1].get_ydata(), r.error[:, 1])


def test_a_long_smooth_series_keeps_every_column_extreme():
    from axislab.plot import draw_series, figure

    t = np.linspace(0, 10, 100_001)
    y = np.sin(t) + (np.arange(len(t)) == 54_321) * 3.0           # one spike among 10^5 samples
    ax = figure().subplots()
    assert draw_series(ax, t, y, label="y") == "thinned"
    line = ax.lines[0]
    assert len(line.get_ydata()) < 3000 and line.get_ydata().max() == y.max() and line.get_ydata().min() == y.min()


@pytest.mark.parametrize("text, expected", [
    ("P  -- PID", "p-pid"),
    ("--corner 500 rpm--", "corner-500-rpm"),
    ("corner 500 rpm-cross-coupled, variable gain-xy", "corner-500-rpm-cross-coupled-variable-gain-xy"),
    ("circle r=5000-PID + feedforward-errors", "circle-r-5000-pid-feedforward-errors"),
    (" - , - ", "result"),
])
def test_slugs_have_single_dashes_and_none_at_the_ends(text, expected):
    from axislab.results import slug

    assert slug(text) == expected


def test_figure_file_names_are_slugs_made_unique():
    from axislab.cli.output import figure_names

    names = figure_names(["P  -- PID", "p pid", "P, PID", "-a-"])
    assert names == ["p-pid.png", "p-pid-2.png", "p-pid-3.png", "a.png"]


class _Tty(io.StringIO):
    def isatty(self):
        return True


def _two_figures():
    from axislab.plot import figure

    figs = {}
    for name in ("first -- one", "second"):
        fig = figure(2, 2)
        fig.subplots().plot([0, 1], [0, 1])
        figs[name] = fig
    return types.SimpleNamespace(figures=lambda: figs, table=lambda: "t", to_dict=lambda: {})


def _no_tqdm(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_tqdm(name, *a, **kw):           # the fallback bar, whose text is the project's own
        if name == "tqdm":
            raise ImportError(name)
        return real_import(name, *a, **kw)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)


@pytest.mark.parametrize("tty, quiet, shown", [(True, False, True), (True, True, False), (False, False, False)])
def test_drawing_the_figures_shows_a_bar_on_a_terminal_unless_quiet(tmp_path, monkeypatch, tty, quiet, shown):
    from axislab.cli.output import emit

    _no_tqdm(monkeypatch)
    err = _Tty() if tty else io.StringIO()
    monkeypatch.setattr("sys.stderr", err)
    out = tmp_path / "plots"
    emit(_two_figures(), types.SimpleNamespace(out=str(out), json=False, quiet=quiet), stdout=io.StringIO())
    assert sorted(p.name for p in out.iterdir()) == ["first-one.png", "second.png"]
    assert ("2/2 figures" in err.getvalue()) is shown
    if not shown:
        assert err.getvalue() == ""


def test_the_bar_is_told_of_every_figure(tmp_path):
    from axislab.cli.output import render_figures

    calls = []
    files = render_figures(_two_figures().figures(), bar=lambda i, n, label="": calls.append((i, n, label)))
    assert list(files) == ["first-one.png", "second.png"] and all(b[:8] == b"\x89PNG\r\n\x1a\n" for b in files.values())
    assert calls == [(0, 2, "first -- one"), (1, 2, "second"), (2, 2, "drawn")]
