"""Oei (1996) chapter 3's readings: which slow pole each one was read from (issue 13).

Eq 2.24 puts the bender's slow pole at s = -0.245 rad/s (section 2.5.2, from eq 2.23 with K = 4 and
ε = 0.1453). The chapter 3 readings (Fig 3.2: crossover 0.37 rad/s, 83°; section 3.0.1: K = 2.5 crosses
at 0.85 rad/s and rises in 3 s; section 3.0.2: K = 20 leaves 37°; Fig 3.5 and 3.7: about 4 rad/s and 67°;
Fig 3.1: rise 6 s) are set beside three plants: eq 2.24 as printed (α = 0.245), the pole a decade lower
(α = 0.0245, the issue's hypothesis) and no pole at all (α = 0: eq 2.18 / s, a free integrator), and each
reading is inverted for the α it implies. The reference values are computed here with python-control
(``control.margin``, ``control.step_response``) and scipy (``brentq``), from the thesis's numbers only;
axislab's ``evaluate`` and ``examples/bender-slow-pole.toml`` are then checked against them.
The table is docs/loop-design.md, "Chapter 3's readings".
"""

import functools
import math
import pathlib

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from axislab.design.loop_shape import evaluate
from axislab.design.reports import loop_report

SCENARIO = pathlib.Path(__file__).resolve().parent.parent / "examples" / "bender-slow-pole.toml"
S = control.tf("s")
EQ_2_24, SLOW, INTEGRATOR = 0.245, 0.0245, 0.0
#: Section 3.0.2's lead as the text gives it: α = 3, Kp Kd = 11.54, and eq 4.2's time constants.
LEAD = 11.54 * (0.4206 * S + 1) / (0.1402 * S + 1)
#: Eq 3.3 as printed.
EQ_3_3 = 9.8 * (0.1402 * S + 1) / (0.0421 * S + 1)
#: Eq 4.2's compensator (tests/test_oei_eq42.py), the lead-lag of Figs 3.6-3.7.
EQ_4_2 = 8.722 * (0.4206 * S + 1) * (S + 0.3) / ((0.1402 * S + 1) * S)


def plant(alpha):
    """Eq 2.24 with its slow pole at s = -alpha (alpha = 0: eq 2.18 over s)."""
    return control.zpk([-30 + 100j, -30 - 100j], [-alpha, -3, -55 + 260j, -55 - 260j], 7)


@functools.lru_cache(maxsize=None)
def margins(alpha, compensator="1"):
    """(crossover rad/s, phase margin deg) of C P by control.margin; C named by a key of COMPENSATORS."""
    _, pm, _, wc = control.margin(COMPENSATORS[compensator] * plant(alpha))
    return float(wc), float(pm)


COMPENSATORS = {"1": control.tf(1, 1), "2.5": control.tf(2.5, 1), "20": control.tf(20, 1),
                "lead": LEAD, "eq 3.3": EQ_3_3, "eq 4.2": EQ_4_2}


@functools.lru_cache(maxsize=None)
def step(alpha, compensator):
    """(10-90 % rise of the final value [s], overshoot over the final value [%], final value) of the
    unit-feedback loop (eq 3.1), the rise by linear interpolation of a 1 ms step response."""
    closed = control.feedback(COMPENSATORS[compensator] * plant(alpha), 1)
    t = np.linspace(0.0, 80.0, 80001)
    _, y = control.step_response(closed, t)
    final = float(np.real(control.dcgain(closed)))

    def crossing(level):
        i = int(np.argmax(y >= level * final))
        return t[i - 1] + (level * final - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1])

    return crossing(0.9) - crossing(0.1), 100 * (y.max() / final - 1), final


def implied_alpha(f, value, lo=1e-4, hi=1.0):
    """The α in [lo, hi] for which f(α) = value, or None if f - value keeps its sign there."""
    g = lambda a: f(a) - value  # noqa: E731
    if g(lo) * g(hi) > 0:
        return None
    return brentq(g, lo, hi, xtol=1e-6)


def test_fig_3_2_the_plant_alone_was_read_from_a_slow_pole():
    # Thesis: 0.37 rad/s and 83°. Eq 2.24 as printed gives 0.262 rad/s and 128.1°.
    assert margins(EQ_2_24) == pytest.approx((0.2621, 128.1), abs=0.05)
    wc, pm = margins(SLOW)
    assert (wc, pm) == pytest.approx((0.3568, 87.23), abs=5e-3)
    wc0, pm0 = margins(INTEGRATOR)
    assert (wc0, pm0) == pytest.approx((0.3576, 83.28), abs=5e-3)
    # The crossover grows as the pole slows and is largest with no pole: 0.37 is out of reach (3 % off).
    grid = [0.3, EQ_2_24, 0.1, SLOW, 0.01, INTEGRATOR]   # above 0.36, |P| < 1 everywhere
    crossovers = [margins(a)[0] for a in grid]
    assert crossovers == sorted(crossovers) and max(crossovers) < 0.37
    # 83° needs the pole at the origin (83.3°); 0.0245 leaves 87.2°, eq 2.24 128.1°.
    assert abs(pm0 - 83) < 0.3 < abs(pm - 83) and abs(pm - 83) < 4.3 < abs(margins(EQ_2_24)[1] - 83)
    assert implied_alpha(lambda a: margins(a)[1], 83.0) is None     # every α > 0 gives more than 83°


def test_section_3_0_2_gain_20_leaves_37_degrees_only_with_a_slow_pole():
    # Both cross over at 4.19 rad/s (the thesis's "4 rad/s"); the margin is what tells them apart.
    assert margins(EQ_2_24, "20") == pytest.approx((4.185, 39.94), abs=5e-3)
    assert margins(SLOW, "20") == pytest.approx((4.189, 36.89), abs=5e-3)
    assert margins(INTEGRATOR, "20")[1] == pytest.approx(36.56, abs=5e-3)
    alpha = implied_alpha(lambda a: margins(a, "20")[1], 37.0)
    assert alpha == pytest.approx(0.0323, abs=5e-4)


def test_the_leads_67_degrees():
    # The text's lead (α = 3, Kp Kd = 11.54): 4.21 rad/s with 69.7° on eq 2.24, 66.7° at 0.0245.
    assert margins(EQ_2_24, "lead") == pytest.approx((4.211, 69.74), abs=5e-3)
    assert margins(SLOW, "lead") == pytest.approx((4.217, 66.71), abs=5e-3)
    assert margins(INTEGRATOR, "lead") == pytest.approx((4.218, 66.37), abs=5e-3)
    assert implied_alpha(lambda a: margins(a, "lead")[1], 67.0) == pytest.approx(0.0460, abs=5e-4)
    # Eq 3.3 as printed gives 67° on eq 2.24 itself (67.6°), but at 2.76 rad/s, not "around 4".
    assert margins(EQ_2_24, "eq 3.3") == pytest.approx((2.756, 67.64), abs=5e-3)
    assert margins(SLOW, "eq 3.3") == pytest.approx((2.764, 63.03), abs=5e-3)
    assert margins(INTEGRATOR, "eq 3.3") == pytest.approx((2.764, 62.52), abs=5e-3)
    # Fig 3.7, the lead-lag (eq 4.2's compensator): 71.6° on eq 2.24, 67.7° at 0.0245; 3.3 rad/s on both.
    assert margins(EQ_2_24, "eq 4.2") == pytest.approx((3.284, 71.58), abs=5e-3)
    assert margins(SLOW, "eq 4.2") == pytest.approx((3.292, 67.69), abs=5e-3)
    # No α > 0 gives 67° here: the margin falls towards 67.27° as the pole goes to the origin.
    assert margins(INTEGRATOR, "eq 4.2")[1] == pytest.approx(67.27, abs=5e-3)
    assert implied_alpha(lambda a: margins(a, "eq 4.2")[1], 67.0) is None


def test_section_3_0_1_gain_2_5_crossover_does_not_discriminate():
    # Thesis 0.85 rad/s: eq 2.24 0.832, the slow pole 0.865; both within 2.1 %.
    assert margins(EQ_2_24, "2.5")[0] == pytest.approx(0.8322, abs=5e-4)
    assert margins(SLOW, "2.5")[0] == pytest.approx(0.8647, abs=5e-4)
    assert implied_alpha(lambda a: margins(a, "2.5")[0], 0.85, hi=0.3) == pytest.approx(0.1665, abs=5e-4)
    # "The gain that [...] keeps the phase margin above 60° is 2.5": the largest such gain is 7.81 on
    # eq 2.24, 5.90 at 0.0245 and 5.67 at α = 0 (python-control on a bisection of K); none is 2.5.
    for alpha, largest in ((EQ_2_24, 7.81), (SLOW, 5.90), (INTEGRATOR, 5.67)):
        k = brentq(lambda k: control.margin(k * plant(alpha))[1] - 60.0, 1.0, 20.0, xtol=1e-6)
        assert k == pytest.approx(largest, abs=0.01)


def test_rise_times_fit_no_alpha():
    # Fig 3.1 (K = 1): 6 s. Fig 3.3 (K = 2.5): 3 s. 10-90 % of the final value, the thesis's own measure.
    assert step(EQ_2_24, "1")[0] == pytest.approx(3.266, abs=2e-3)
    assert step(SLOW, "1")[0] == pytest.approx(5.044, abs=2e-3)
    assert step(INTEGRATOR, "1")[0] == pytest.approx(5.381, abs=2e-3)
    assert step(EQ_2_24, "2.5")[0] == pytest.approx(1.504, abs=2e-3)
    assert step(SLOW, "2.5")[0] == pytest.approx(1.761, abs=2e-3)
    assert step(INTEGRATOR, "2.5")[0] == pytest.approx(1.800, abs=2e-3)
    # The rise grows as the pole slows and is longest with none: no α ≥ 0 reaches 6 s or 3 s.
    for k, thesis in (("1", 6.0), ("2.5", 3.0)):
        rises = [step(a, k)[0] for a in (1.0, EQ_2_24, 0.1, SLOW, 0.01, INTEGRATOR)]
        assert rises == sorted(rises) and max(rises) < 0.91 * thesis


def test_the_leads_6_percent_error_fits_eq_2_24():
    # Section 3.0.2: "the 6 % steady state error", "for a 90° bend, the actual bend angle would be 84.6°".
    assert 90 * (1 - 0.06) == pytest.approx(84.6)
    for compensator, on_eq_2_24, on_slow, alpha in (("eq 3.3", 6.492, 0.6894, 0.2252),
                                                     ("lead", 5.567, 0.5861, 0.2652)):
        assert 100 * (1 - step(EQ_2_24, compensator)[2]) == pytest.approx(on_eq_2_24, abs=1e-3)
        assert 100 * (1 - step(SLOW, compensator)[2]) == pytest.approx(on_slow, abs=1e-3)
        # ε = 1/(1 + C(0) P(0)) = 0.06 solved for α, in closed form: P(0) = 76300/(211875 α).
        closed_form = 0.06 / 0.94 * float(control.dcgain(COMPENSATORS[compensator])) * 76300 / 211875
        assert closed_form == pytest.approx(alpha, abs=1e-4)
        assert implied_alpha(lambda a: 1 - float(np.real(control.dcgain(
            control.feedback(COMPENSATORS[compensator] * plant(a), 1)))), 0.06) == pytest.approx(alpha, abs=1e-4)


def test_the_lead_lag_has_no_overshoot_only_on_eq_2_24():
    # Fig 3.6: "there is no overshoot". Eq 4.2's compensator overshoots 0.84 % on eq 2.24, 6.05 % at
    # 0.0245 (where its PI zero at -0.3 and a closed-loop pole at -0.332 form a slow doublet).
    assert step(EQ_2_24, "eq 4.2")[1] == pytest.approx(0.837, abs=0.01)
    assert step(SLOW, "eq 4.2")[1] == pytest.approx(6.05, abs=0.01)
    assert step(INTEGRATOR, "eq 4.2")[1] == pytest.approx(6.75, abs=0.01)


def test_the_large_errors_of_figs_3_1_and_3_3():
    # "a very large steady-state error" (K = 1), "quite large" (K = 2.5): 40.5 % and 21.4 % on eq 2.24,
    # 6.37 % and 2.65 % at 0.0245, none with a free integrator.
    for alpha, k1, k25 in ((EQ_2_24, 40.49, 21.39), (SLOW, 6.37, 2.65), (INTEGRATOR, 0.0, 0.0)):
        assert 100 * (1 - step(alpha, "1")[2]) == pytest.approx(k1, abs=0.01)
        assert 100 * (1 - step(alpha, "2.5")[2]) == pytest.approx(k25, abs=0.01)


def test_the_model_equations_fit_eq_2_24():
    # Eq 2.23 with K = 4 and ε = 0.1453 gives α = 0.245; at 0.0245 the same K would leave 1.67 %.
    assert 76300 * 4 * 0.1453 / (211875 * (1 - 0.1453)) == pytest.approx(0.24488, abs=1e-5)
    for alpha, error in ((EQ_2_24, 0.1454), (SLOW, 0.01672)):
        closed = control.feedback(4 * plant(alpha), 1)
        assert 1 - float(np.real(control.dcgain(closed))) == pytest.approx(error, abs=1e-4)
    # Eq 3.9 at T = 1e-4 s: the pole printed 0.99997 is e^{-αT} (truncated); the last denominator
    # coefficient 0.98874 is the product of the poles, e^{-(α + 3 + 110) T}.
    T = 1e-4
    assert math.floor(math.exp(-EQ_2_24 * T) * 1e5) / 1e5 == pytest.approx(0.99997, abs=1e-12)
    assert math.floor(math.exp(-SLOW * T) * 1e5) / 1e5 == pytest.approx(0.99999, abs=1e-12)
    # 0.99997 <= e^{-αT} < 0.99998 holds for 0.2 < α <= 0.3; the 3 rad/s pole is the printed 0.9997.
    assert (-math.log(0.99998) / T, -math.log(0.99997) / T) == pytest.approx((0.2, 0.3), abs=1e-4)
    assert round(math.exp(-3 * T), 4) == pytest.approx(0.9997, abs=1e-12)
    assert round(math.exp(-(EQ_2_24 + 113) * T), 5) == pytest.approx(0.98874, abs=1e-12)
    assert round(math.exp(-(SLOW + 113) * T), 5) == pytest.approx(0.98876, abs=1e-12)
    assert round(math.exp(-113 * T), 5) == pytest.approx(0.98876, abs=1e-12)
    # The α that round to 0.98874 are those in [0.188, 0.289].
    lo, hi = (-math.log(c) / T - 113 for c in (0.988745, 0.988735))
    assert (lo, hi) == pytest.approx((0.188, 0.289), abs=1e-3)
    assert lo < EQ_2_24 < hi and not lo < SLOW < hi


def test_axislab_measures_the_same():
    # evaluate (docs/loop-design.md) against control.margin above, and the example scenario's designs.
    for alpha in (EQ_2_24, SLOW):
        for key in ("1", "20", "lead"):
            d = evaluate(plant(alpha), COMPENSATORS[key])
            assert (d.crossover, d.phase_margin_deg) == pytest.approx(margins(alpha, key), rel=1e-6)
    rows = {r.name: r.to_dict() for r in loop_report(SCENARIO).results}
    for name, key in (("K = 1", "1"), ("K = 2.5", "2.5"), ("K = 20", "20"), ("lead 11.54", "lead"),
                      ("eq 4.2's compensator", "eq 4.2")):
        assert (rows[name]["crossover_rad_s"], rows[name]["phase_margin_deg"]) == pytest.approx(
            margins(SLOW, key), rel=1e-6)
    assert rows["K = 1"]["rise_time_s"] == pytest.approx(step(SLOW, "1")[0], abs=5e-3)
    (warning,) = [w for w in rows["eq 4.2's compensator"]["warnings"] if "doublet" in w]
    assert "s≈-0.3321" in warning and "tail 12.1 %" in warning


def test_above_1_rad_s_the_slow_pole_hardly_changes_the_gain():
    # Why crossovers above 1 rad/s do not tell 0.245 from 0.0245: |jω + 0.245| / |jω + 0.0245| < 1.03.
    ratio = lambda w: abs(1j * w + EQ_2_24) / abs(1j * w + SLOW)  # noqa: E731
    assert ratio(1.0) == pytest.approx(1.0293, abs=1e-4) and ratio(4.0) < ratio(1.0) < 1.03
