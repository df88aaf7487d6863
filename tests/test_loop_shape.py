"""Loop shaping on the bender plant of Oei (1996) (eq 2.24), ch. 3: proportional gain
(section 3.0.1), lead (eqs 3.2-3.3), lag / PI (eqs 3.4-3.5), lead-lag (eq 3.6) and the doublet of Fig 3.8.

Reference values are measured here with control.margin / control.dcgain on loops built in the test from
the returned compensator (or from the thesis's printed one), not read back from the design's own fields.

Tolerances. A design placed by construction (a gain solved for |C P(jωc)| = 1, a lead peaking at ωc, a
phase equation solved by brentq to 1e-15) is checked to rel 1e-9: control.margin finds the crossover as a
root of |L|² - 1 and lands within ~1e-15 of it here, the rest is room for other machines' polishing. A
value the thesis prints is checked to the digits it prints (half a unit of the last: abs 0.05 for 67.6°);
a value read off one of its plots is checked to the reading (a few percent).
"""

import json
import math

import control
import numpy as np
import pytest
from matplotlib.figure import Figure

from axislab.design.loop_shape import (LoopDesign, evaluate, lag, lead, lead_lag, pi,
                                       proportional_for_phase_margin)
from axislab.exceptions import InputError

# eq 2.24
P = control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3, -55 + 260j, -55 - 260j], 7)
s = control.tf("s")
EQ_3_3 = 9.8 * (0.1402 * s + 1) / (0.0421 * s + 1)
EQ_3_6 = 8.722 * (0.1402 * s + 1) * (3 * s + 1) / ((0.0421 * s + 1) * s)


def margins(C, plant=P):
    """(gain margin, phase margin, phase crossover, gain crossover) of C·P from control.margin."""
    return tuple(float(x) for x in control.margin(C * plant))


def fig_3_8():
    """Fig 3.8's lead-lag: α = 9, τd = 0.08094 and the PI zero of eq 3.6 (τi = 3).

    With the printed Kd = 0.3333 the loop crosses over at 0.41 rad/s, not the 10 rad/s the thesis states, so
    the gain is set here for crossover at 10 rad/s (see test_fig_3_8_printed_gain_does_not_give_10_rad_s)."""
    shape = (9 * 0.08094 * s + 1) / (0.08094 * s + 1) * (3 * s + 1) / s
    return shape / abs((shape * P)(10j))


def test_lead_meets_crossover_3_and_60_degrees():
    # eq 3.2 form on eq 2.24, crossover near 3 rad/s with at least 60° (section 3.0.2's requirements).
    d = lead(P, 3.0, 60.0)
    gm, pm, wpc, wc = margins(d.compensator)
    assert d.feasible and d.kind == "lead"
    assert wc == pytest.approx(3.0, rel=1e-9)                  # K solved for |C P(j3)| = 1
    assert pm >= 60.0 and pm == pytest.approx(60.5, abs=1e-9)   # the lead adds PM + safety_deg exactly at ωc
    a, tau = d.parameters["alpha"], d.parameters["tau"]
    # τ = 1/(ωc √α) by construction (lead peak at ωc): a few ulps.
    assert a > 1 and 1 / (tau * math.sqrt(a)) == pytest.approx(3.0, rel=1e-14)


def test_eq_3_3_margins_erratum():
    # eq 3.3 on eq 2.24: the thesis claims 67° at about 4 rad/s (Fig 3.5); control.margin gives 67.6° at
    # 2.76 rad/s (seeds/README.md erratum).
    gm, pm, wpc, wc = margins(EQ_3_3)
    assert pm == pytest.approx(67.6, abs=0.05)       # 67.642, to the digits docs/loop-design.md prints
    assert wc == pytest.approx(2.76, abs=0.005)      # 2.7556
    assert abs(wc - 4.0) > 1.0
    d = evaluate(P, EQ_3_3, kind="lead")
    # The same control.margin call on the same loop.
    assert d.phase_margin_deg == pytest.approx(pm, abs=1e-9) and d.crossover == pytest.approx(wc, rel=1e-12)
    # Section 3.0.2: "the 6% steady state error" of the lead alone: 1 - T(0) = 1 - 9.8·P(0)/(1 + 9.8·P(0))
    # = 0.064915, to the 4 decimals written here.
    assert d.step.steady_state_error == pytest.approx(0.0649, abs=5e-5)
    assert d.step.steady_state_error == pytest.approx(1 / (1 + 9.8 * 76300 / (0.245 * 211875)), rel=1e-12)


def test_eq_3_6_margins_as_computed():
    # eq 3.6: the thesis claims 67° at about 4 rad/s (Fig 3.7); control.margin gives 53.5° at 5.53 rad/s,
    # because Ki·τi = 0.89·3 = 2.67 raises the loop gain at crossover instead of keeping it.
    gm, pm, wpc, wc = margins(EQ_3_6)
    assert pm == pytest.approx(53.5, abs=0.05)       # 53.502
    assert wc == pytest.approx(5.53, abs=0.005)      # 5.5309


def test_pi_on_eq_3_3_keeps_its_crossover():
    # eq 3.5 with τi = 3 (eq 3.6) added to eq 3.3, ki re-solved: crossover stays 2.76 rad/s, ~6.9° lost.
    wc0 = margins(EQ_3_3)[3]
    d = pi(P, EQ_3_3, zero_fraction=1 / (3 * wc0))
    gm, pm, wpc, wc = margins(d.compensator)
    assert wc == pytest.approx(wc0, rel=1e-9)                       # ki re-solved for |C P(jωc0)| = 1
    assert d.parameters["tau_i"] == pytest.approx(3.0, rel=1e-14)   # 1/(zero_fraction ωc0): a few ulps
    # The loss is reported as exactly this difference of two control.margin results.
    assert pm == pytest.approx(margins(EQ_3_3)[1] - d.parameters["phase_margin_loss_deg"], abs=1e-9)
    # The integrator: T(0) = N(0)/D(0) with equal constant terms, 1 to rounding.
    assert float(control.dcgain(control.feedback(d.compensator * P, 1))) == pytest.approx(1.0, abs=1e-12)


def test_proportional_for_60_degrees():
    # Section 3.0.1: "the gain that ... keeps the phase margin above 60° is 2.5", crossover 0.85 rad/s.
    d = proportional_for_phase_margin(P, 60.0)
    k = d.parameters["gain"]
    gm, pm, wpc, wc = margins(k)
    assert pm == pytest.approx(60.0, abs=1e-9)      # brentq solves ∠P = -120° to 1e-15 in ω
    assert margins(1.01 * k)[1] < 60.0  # the largest such gain
    # 2.5 does not reproduce as the 60° gain: control.margin gives 91.1° at 0.83 rad/s for it (the
    # crossover matches the thesis's 0.85, read off Fig 3.3, to 2 %); the largest gain for 60° is about
    # 7.81, crossing at 2.24 rad/s (to the digits written).
    gm25, pm25, _, wc25 = margins(2.5)
    assert wc25 == pytest.approx(0.85, rel=0.05)
    assert pm25 == pytest.approx(91.1, abs=0.05)
    assert k == pytest.approx(7.81, abs=0.005) and wc == pytest.approx(2.24, abs=0.005)


def test_plant_alone_fig_3_2():
    # Fig 3.2 / section 3: "the crossover frequency is at 0.37 radians/second and the phase margin is 83°";
    # control.margin on eq 2.24 gives 0.262 rad/s and 128.1° (documented in docs/loop-design.md).
    gm, pm, wpc, wc = margins(1.0)
    assert wc == pytest.approx(0.262, abs=5e-4) and pm == pytest.approx(128.1, abs=0.05)   # 0.26206, 128.14
    assert evaluate(P, 1.0, kind="proportional").phase_margin_deg == pytest.approx(pm, abs=1e-9)


def test_proportional_gain_20_for_4_rad_s():
    # Section 3.0.2: "to increase the crossover frequency to 4 rad/s, a proportional gain of 20 is required.
    # The phase margin ... drops to 37°": control.margin gives 39.9° at 4.18 rad/s for 20.
    gm, pm, wpc, wc = margins(20.0)
    assert wc == pytest.approx(4.18, abs=0.005) and pm == pytest.approx(39.9, abs=0.05)    # 4.1846, 39.936


def test_lead_lag_zero_error_margin_and_crossover():
    # eq 3.6 form designed for crossover 3 rad/s and 60°.
    d = lead_lag(P, 3.0, 60.0)
    gm, pm, wpc, wc = margins(d.compensator)
    assert d.feasible and d.kind == "lead-lag"
    assert float(control.dcgain(control.feedback(d.compensator * P, 1))) == pytest.approx(1.0, abs=1e-12)
    assert pm >= 60.0
    assert wc == pytest.approx(3.0, rel=1e-9)                       # kd, ki solved for |C P(j3)| = 1
    assert d.parameters["tau_i"] == pytest.approx(1 / 0.3, rel=1e-14)
    assert d.warnings == ()


def test_fig_3_8_doublet_warns():
    # Fig 3.8: lead-lag α = 9, τd = 0.08094, τi = 3, crossover 10 rad/s: the closed-loop pole near the lead
    # zero (-1/(9·0.08094) = -1.37) makes the slow creep.
    C = fig_3_8()
    assert margins(C)[3] == pytest.approx(10.0, rel=1e-9)          # the gain set for |L(j10)| = 1
    d = evaluate(P, C)
    creep = [w for w in d.warnings if "doublet" in w]
    assert len(creep) == 1 and "s≈-1.211" in creep[0] and "s≈-1.373" in creep[0]
    poles = control.feedback(C * P, 1).poles()
    slow = poles[np.argmin(np.abs(poles + 1.2))]
    # A real eigenvalue of a real matrix is returned exactly real; within 20 % of the zero is the doublet's
    # definition (find_doublets' closeness).
    assert slow.imag == 0 and abs(slow.real + 1 / 0.7285) / (1 / 0.7285) < 0.2


def test_fig_3_8_printed_gain_does_not_give_10_rad_s():
    # Fig 3.8 text: Kd = 0.3333 with crossover 10 rad/s and 90° margin; control.margin gives 0.41 rad/s, 88.8°.
    shape = (9 * 0.08094 * s + 1) / (0.08094 * s + 1) * (3 * s + 1) / s
    gm, pm, wpc, wc = margins(0.3333 * shape)
    assert wc == pytest.approx(0.412, abs=5e-4) and pm == pytest.approx(88.8, abs=0.05)    # 0.41158, 88.823


def test_doublet_from_a_pi_zero_moved_next_to_the_slow_pole():
    # The same effect through the PI zero: at 0.2 ωc the slow closed-loop pole sits 20 % from it.
    d = lead_lag(P, 3.0, 60.0, zero_fraction=0.2)
    assert any("doublet" in w for w in d.warnings)
    assert not any("doublet" in w for w in lead_lag(P, 3.0, 60.0).warnings)


def test_lag_keeps_crossover_and_cuts_error():
    # eq 3.4 on eq 3.3: β = 10 cuts the 6.5 % error about tenfold, crossover kept.
    base = evaluate(P, EQ_3_3, kind="lead")
    d = lag(P, base, ratio=10)
    gm, pm, wpc, wc = margins(d.compensator)
    assert wc == pytest.approx(margins(EQ_3_3)[3], rel=1e-9)       # ki re-solved at the base's crossover
    e0 = 1 - float(control.dcgain(control.feedback(EQ_3_3 * P, 1)))
    e1 = 1 - float(control.dcgain(control.feedback(d.compensator * P, 1)))
    assert e1 < e0 / 8                                              # β = 10 raises the DC loop gain ~10x
    assert d.parameters["phase_margin_loss_deg"] == pytest.approx(margins(EQ_3_3)[1] - pm, abs=1e-9)


@pytest.mark.parametrize("make, reason", [
    (lambda: proportional_for_phase_margin(control.tf([1], [1, 1, 0]), 120), "no proportional gain"),
    (lambda: proportional_for_phase_margin(control.tf([1], [1, 1]), 60), "no largest gain"),
    (lambda: lead(P, 20.0, 80.0), "max_alpha"),          # needs α ≈ 23 > 20
    (lambda: lead(P, 3.0, 170.0), "α = infinite"),        # needs > 90° from one stage
    (lambda: lead(P, 100.0, 60.0), "crosses 1 at 3"),     # the resonance of eq 2.24 crosses too
    (lambda: lead_lag(P, 30.0, 80.0), "max_alpha"),
    (lambda: pi(P, lead(P, 3.0, 60.0)), "below the asked"),  # the PI's lag eats the lead's margin
])
def test_infeasible_specs_return_a_design_and_say_why(make, reason):
    d = make()
    assert isinstance(d, LoopDesign) and not d.feasible
    assert isinstance(d.compensator, control.TransferFunction)
    assert any(reason in w for w in d.warnings), d.warnings
    assert d.status == "infeasible" and not d.ok
    json.dumps(d.to_dict(), allow_nan=False)


def test_shortfall_matches_control_margin():
    # lead(P, 20, 80) is α-limited: the reported margin is what control.margin measures on its compensator.
    d = lead(P, 20.0, 80.0)
    gm, pm, wpc, wc = margins(d.compensator)
    assert d.parameters["alpha"] == 20.0 and pm < 80.0 and wc == pytest.approx(20.0, rel=1e-9)


def test_no_lead_needed_gives_proportional():
    # At 0.5 rad/s eq 2.24 already has 106.8° of margin (control.margin on 1/|P(0.5j)|).
    d = lead(P, 0.5, 60.0)
    assert d.kind == "proportional" and d.feasible and any("no lead needed" in w for w in d.warnings)
    assert margins(d.compensator)[1] == pytest.approx(106.76, abs=0.005)   # 106.7556


@pytest.mark.parametrize("design", [
    lambda: lead_lag(P, 3.0, 60.0), lambda: evaluate(P, fig_3_8()), lambda: lead(P, 3.0, 170.0),
    lambda: evaluate(P, 1e-3, kind="proportional"),     # no crossover: margins inf, crossover NaN
    lambda: evaluate(control.tf([1], [1, -1]), 0.5, kind="proportional"),   # unstable closed loop
])
def test_to_dict_is_json_without_nan(design):
    text = json.dumps(design().to_dict(), allow_nan=False)
    assert "NaN" not in text and "Infinity" not in text


def test_unstable_closed_loop_is_infeasible_and_unstable_plant_warns():
    d = evaluate(control.tf([1], [1, -1]), 0.5, kind="proportional")
    assert not d.feasible and any("unstable" in w for w in d.warnings)
    assert any("right-half-plane" in w for w in d.warnings) and math.isnan(d.step.rise_time)


@pytest.mark.parametrize("call, key", [
    (lambda: lead(P, 0.0, 60), "crossover"),
    (lambda: lead(P, -3.0, 60), "crossover"),
    (lambda: lead_lag(P, math.nan, 60), "crossover"),
    (lambda: lead(P, 3.0, 0), "phase_margin_deg"),
    (lambda: proportional_for_phase_margin(P, 180), "phase_margin_deg"),
    (lambda: proportional_for_phase_margin(P, math.nan), "phase_margin_deg"),
    (lambda: lead(control.tf([1, 0, 0], [1, 1]), 3.0, 60), "plant"),              # improper
    (lambda: lead(control.tf([[[1], [1]]], [[[1, 1], [1, 2]]]), 3.0, 60), "plant"),  # MIMO
    (lambda: lead(control.tf([math.nan], [1, 1]), 3.0, 60), "plant"),
    (lambda: lead(control.tf([1], [1, 1], 0.1), 3.0, 60), "plant"),               # discrete
    (lambda: lead("P", 3.0, 60), "plant"),
    (lambda: lead(P, 3.0, 60, max_alpha=1), "max_alpha"),
    (lambda: lead_lag(P, 3.0, 60, zero_fraction=1.5), "zero_fraction"),
    (lambda: lag(P, EQ_3_3, ratio=0.5), "ratio"),
    (lambda: pi(P, 1e-3), "base_compensator"),                                   # no crossover to keep
    (lambda: evaluate(P, EQ_3_3, kind="pid"), "kind"),
])
def test_bad_input_names_the_key(call, key):
    with pytest.raises(InputError) as err:
        call()
    assert err.value.key == key and str(err.value).startswith(f"{key} = ")
    assert isinstance(err.value, ValueError)


def test_state_space_plant_accepted():
    d = lead(control.ss(P), 3.0, 60.0)
    # The plant through control.tf(ss): coefficients from ss2tf, ~1e-13 from the zpk's (measured 3e-14).
    assert d.feasible and margins(d.compensator)[3] == pytest.approx(3.0, rel=1e-9)


def test_figures_mark_the_margins():
    d = lead_lag(P, 3.0, 60.0)
    figs = d.figures()
    assert list(figs) == ["lead-lag-bode", "lead-lag-step"] and len(d.plot()) == 2
    fig = figs["lead-lag-bode"]
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert any(t.startswith("PM = 60.5") for t in texts) and any(t.startswith("ωc = 3") for t in texts)
    step = figs["lead-lag-step"]
    assert isinstance(step, Figure) and step.axes[0].lines
