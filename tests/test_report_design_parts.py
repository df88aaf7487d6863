"""The design page's ``[discretize]`` and ``[card]`` sections and the page of a frequency-response fit
(docs/report.md): roots crowded at z = 1 drawn in the w-plane, where they land on the continuous roots of
eq 2.24 (Oei 1996); the card's move and its chattering output drawn whole in range; the fit's measured
points, residuals and roots as the CSV and the fit give them."""

import csv
import math

import numpy as np
import pytest
import report_json as rj

from axislab import examples
from axislab.cli import main


_array, _figures = rj.array, rj.figures

DESIGN = examples.path("bender-design.toml")
TACH = examples.path("bender-tach-response.csv")
#: eq 2.24's poles and zeros [rad/s] (Oei 1996, section 2.5), as examples/bender-design.toml gives them.
EQ_2_24_POLES = np.array([-0.245, -3, -55 + 260j, -55 - 260j])
EQ_2_24_ZEROS = np.array([-30 + 100j, -30 - 100j])


@pytest.fixture(scope="module")
def design_figs(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "design.html"
    assert main(["report", str(DESIGN), "-o", str(out)]) == 0
    figs = _figures(out.read_text(encoding="utf-8"))
    return {f["layout"]["title"]["text"]: f for f in figs}


def _trace(fig, name):
    return next(t for t in fig["data"] if t.get("name") == name)


def _complex(t):
    return _array(t["x"]) + 1j * _array(t["y"])


def _close_sets(a, b, rtol):
    """Every root of ``a`` within ``rtol`` (relative to its size) of one of ``b``, and as many of each."""
    assert len(a) == len(b), (a, b)
    for r in a:
        assert np.min(np.abs(b - r)) <= rtol * max(abs(r), 1.0), (r, b)


def test_plant_roots_at_a_fast_rate_are_drawn_in_the_w_plane_on_the_continuous_roots(design_figs):
    fig = next(f for t, f in design_figs.items() if t.startswith("plant: roots in the w-plane"))
    # ZOH: w = (2/T) tanh(pT/2) = p (1 - (pT)^2/12 ...): at T = 0.1 ms and |p| = 266 rad/s, within 1e-4.
    _close_sets(_complex(_trace(fig, "zoh poles")), EQ_2_24_POLES, 1e-4)
    _close_sets(_complex(_trace(fig, "zoh zeros")), EQ_2_24_ZEROS, 1e-4)
    # Tustin is the bilinear map that w inverts: its images are the continuous roots to rounding.
    _close_sets(_complex(_trace(fig, "tustin poles")), EQ_2_24_POLES, 1e-9)
    _close_sets(_complex(_trace(fig, "tustin zeros")), EQ_2_24_ZEROS, 1e-9)
    # Forward Euler puts z = 1 + pT; its w = p / (1 + pT/2) is off by |pT|/2 ~ 1.3 % for the resonance.
    fwd = _complex(_trace(fig, "forward poles"))
    _close_sets(fwd, EQ_2_24_POLES / (1 + EQ_2_24_POLES * 1e-4 / 2), 1e-9)
    assert fig["layout"]["xaxis"]["title"]["text"] == "Re w [1/s]"


def test_eq_4_2s_compensator_at_10_ms_is_drawn_in_the_w_plane(tmp_path):
    from axislab.design.reports import discretize_report

    eq42 = examples.path("bender-eq42.toml")
    out = tmp_path / "eq42.html"
    assert main(["report", str(eq42), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    figs = {f["layout"]["title"]["text"]: f for f in _figures(text)}
    # Eq 4.2's lead and PI: poles at s = 0 and -1/0.1402 = -7.133 rad/s; by Tustin at 10 ms z = 1 and
    # (1 - 0.0357)/(1 + 0.0357) = 0.931, all within 0.07 of 1: on a unit-circle view, one dot.
    poles = np.array([0.0, -1 / 0.1402])
    fig = next(f for t, f in figs.items() if t.startswith("eq 4.2's compensator: roots in the w-plane"))
    # w inverts Tustin: the images are the continuous poles and zeros (-0.3, -1/0.4206) to rounding.
    _close_sets(_complex(_trace(fig, "tustin poles")), poles, 1e-9)
    _close_sets(_complex(_trace(fig, "tustin zeros")), np.array([-0.3, -1 / 0.4206]), 1e-9)
    # The PNG (axislab design discretize --out) follows the same rule.
    d = discretize_report(eq42).results[0]
    assert np.max(np.abs(d.poles - 1)) > 0.05
    ax = d.figures()["eq 4.2's compensator: tustin"].axes[2]
    assert ax.get_title().startswith("w-plane") and ax.get_xlabel() == "Re w [1/s]"
    assert "<h3>eq 4.2&#x27;s compensator: 1 method at T = 0.01 s</h3>" in text


def test_a_slow_rate_keeps_the_z_plane_and_its_unit_circle(tmp_path):
    p = tmp_path / "d.toml"
    p.write_text('[plant]\nkind = "zpk"\ngain = 10\nzeros = []\npoles = [-1, -5]\n'
                 '[discretize]\nperiod = "0.5 s"\nmethods = ["zoh", "backward"]\n', encoding="utf-8")
    out = tmp_path / "d.html"
    assert main(["report", str(p), "-o", str(out)]) == 0
    figs = {f["layout"]["title"]["text"]: f for f in _figures(out.read_text(encoding="utf-8"))}
    fig = next(f for t, f in figs.items() if t.startswith("plant: roots in the z-plane"))
    circle = _complex(_trace(fig, "unit circle"))
    assert np.allclose(np.abs(circle), 1.0, atol=1e-6)
    _close_sets(_complex(_trace(fig, "zoh poles")), np.exp(np.array([-1.0, -5.0]) * 0.5), 1e-6)
    _close_sets(_complex(_trace(fig, "backward poles")), 1 / (1 - np.array([-1.0, -5.0]) * 0.5), 1e-6)


def test_the_card_page_draws_the_move_and_every_run_in_range(design_figs):
    from axislab.design.reports import card_report
    from axislab.design.servo_card import CardRun, OUTPUT_LIMIT

    fig = next(f for t, f in design_figs.items() if t.startswith("The card's runs"))
    move = _array(_trace(fig, "move (reference)")["y"])
    # [card]: 90° at 8000 counts a revolution is 2000 counts, reached and held.
    assert math.isclose(move.max(), 2000.0, rel_tol=1e-6) and math.isclose(move[0], 0.0, abs_tol=1e-9)
    runs = [r for r in card_report(DESIGN).results if isinstance(r, CardRun)]
    for r in runs:
        name = f"{r.name} ({r.status})"
        out = r.timeseries()["command_counts"]
        drawn = np.concatenate([_array(t["y"]) for t in fig["data"] if t.get("name") == name and t["yaxis"] == "y2"])
        # The output chatters (eq 4.3's difference term on single counts): drawn as a band whose edges are
        # the series' extremes, never beyond the 16-bit output's range.
        assert math.isclose(drawn.max(), out.max(), rel_tol=1e-6)
        assert math.isclose(drawn.min(), out.min(), rel_tol=1e-6)
        assert drawn.max() <= OUTPUT_LIMIT and drawn.min() >= -OUTPUT_LIMIT - 1      # a 16-bit word
    search = next(f for t, f in design_figs.items() if t.startswith("Gain search"))
    shown = sum(len(_array(t["x"])) for t in search["data"] if t["name"] in ("met the spec", "missed the spec"))
    n = int(next(t for t in design_figs if t.startswith("Gain search")).split(": ")[1].split(" ")[0])
    assert shown == n > 0


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return (np.array([float(r["frequency_rad_s"]) for r in rows]), np.array([float(r["magnitude"]) for r in rows]),
            np.array([float(r["phase_deg"]) for r in rows]))


def test_the_fit_page_draws_the_data_its_residuals_and_roots(tmp_path):
    out = tmp_path / "fit.html"
    args = ["report", str(TACH), "-o", str(out), "--real-poles", "1", "--complex-poles", "1", "--complex-zeros", "1"]
    assert main(args) == 0
    figs = {f["layout"]["title"]["text"]: f for f in _figures(out.read_text(encoding="utf-8"))}
    w, mag, ph = _read_csv(TACH)
    bode = next(f for t, f in figs.items() if t.startswith("60 measured points"))
    measured = [t for t in bode["data"] if t["name"] == "measured"]
    assert np.allclose(_array(measured[0]["x"]), w)
    assert np.allclose(_array(measured[0]["y"]), 20 * np.log10(mag))
    # The phase drawn is the data's, moved by whole turns only.
    turns = (_array(measured[1]["y"]) - ph) / 360
    assert np.allclose(turns, np.round(turns), atol=1e-9)
    res = next(f for t, f in figs.items() if t.startswith("Residuals"))
    tm, tp = _trace(res, "magnitude residual [dB]"), _trace(res, "phase residual [deg]")
    rm, rp = _array(tm["y"]), _array(tp["y"])
    # Two series, two looks: their legend entries (line and marker) must not be alike.
    look = [(t["line"]["color"], t["line"].get("dash", "solid"), t["marker"]["color"]) for t in (tm, tp)]
    assert look[0][0] != look[1][0] and look[0][1] != look[1][1] and look[0][2] != look[1][2], look
    # The fit is eq 2.18 to within the CSV's noise (docs/identify.md): residuals of a few tenths of a dB
    # and about a degree, their rms as the title says.
    assert np.sqrt(np.mean(rm ** 2)) < 0.3 and np.sqrt(np.mean(rp ** 2)) < 1.5
    assert f"rms {np.sqrt(np.mean(rm ** 2)):.3g})" in res["layout"]["annotations"][0]["text"]
    roots = next(f for t, f in figs.items() if t.startswith("The fitted roots"))
    # Eq 2.18's poles and zeros, to the few per cent that 60 noisy points place them.
    _close_sets(_complex(_trace(roots, "fitted poles")), np.array([-3, -55 + 260j, -55 - 260j]), 0.05)
    _close_sets(_complex(_trace(roots, "fitted zeros")), EQ_2_24_ZEROS, 0.05)


@pytest.mark.parametrize("argv", [
    ["report", str(TACH)],                                                     # no structure to fit
    ["report", str(DESIGN), "--real-poles", "2"],                              # a structure for a scenario
])
def test_a_fit_without_its_structure_or_a_structure_without_data_exits_2(argv, tmp_path, capsys):
    out = tmp_path / "r.html"
    assert main(argv + ["-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and ("real-poles" in err or "real_poles" in err)
    assert not out.exists() and not list(tmp_path.iterdir())
