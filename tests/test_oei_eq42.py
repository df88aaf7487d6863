"""Oei (1996) eq 4.2 and the compensator it was made from (examples/bender-eq42.toml).

Eq 4.2's gain 25.6 and α = 0.97650403, β = 0.93112947, γ = 0.99700449 are the Tustin image at T = 10 ms
of 8.722 (0.4206 s + 1)(s + 0.3) / ((0.1402 s + 1) s): a lead with α = 3 (zero time constant 0.4206 =
3 × 0.1402, pole 0.1402) and a PI 0.89 (s + 0.3)/s. Eqs 3.3 and 3.6 as printed put 0.1402 in the zero.
The footnote of section 4.3 gives the lead's pair at T = 0.1 ms: 0.999286987 (pole) and 0.999762275
(zero). Reference values are the thesis's printed numbers and an independent python-control computation.
"""

import pathlib

import control
import numpy as np
import pytest

from axislab.design.discretisation import discretize
from axislab.design.reports import discretize_report, loop_report

SCENARIO = pathlib.Path(__file__).resolve().parent.parent / "examples" / "bender-eq42.toml"
S = control.tf("s")
COMPENSATOR = 8.722 * (0.4206 * S + 1) * (S + 0.3) / ((0.1402 * S + 1) * S)


def test_eq_4_2_is_the_tustin_image_of_the_corrected_compensator():
    d = discretize_report(SCENARIO).results[0]
    zeros, poles = sorted(np.real(d.zeros)), sorted(np.real(d.poles))
    assert zeros[1] == pytest.approx(0.99700449, abs=1e-8)          # γ: the PI zero s = -0.3
    assert zeros[0] == pytest.approx(0.97650403, abs=3e-7)          # α: the lead zero s = -1/0.4206
    assert poles[0] == pytest.approx(0.93112947, abs=1e-8)          # β: the lead pole s = -1/0.1402
    assert poles[1] == pytest.approx(1.0, abs=1e-12)                # the PI's integrator, (1 - z⁻¹)
    # H(z) = g (1 - α z⁻¹)(1 - γ z⁻¹)/((1 - β z⁻¹)(1 - z⁻¹)): g is the leading coefficient ratio, 25.6.
    num, den = (np.asarray(d.to_dict()[k], float) for k in ("numerator", "denominator"))
    assert num[0] / den[0] == pytest.approx(25.6, abs=0.005)


def test_the_footnotes_pair_at_the_cards_period_is_the_same_lead():
    lead = control.tf([0.4206, 1.0], [0.1402, 1.0])
    d = discretize(lead, 1e-4, "tustin")
    assert float(np.real(d.poles[0])) == pytest.approx(0.999286987, abs=1e-9)
    assert float(np.real(d.zeros[0])) == pytest.approx(0.999762275, abs=3e-9)


def test_its_margins_and_step_against_python_control():
    num = 7 * np.real(np.poly([-30 + 100j, -30 - 100j]))
    den = np.real(np.poly([-0.245, -3, -55 + 260j, -55 - 260j]))
    loop = COMPENSATOR * control.tf(num, den)                  # eq 2.24 with the compensator
    _, pm, _, wc = control.margin(loop)
    t = np.linspace(0, 30, 30001)
    _, y = control.step_response(control.feedback(loop, 1), t)
    d = loop_report(SCENARIO).results[0].to_dict()
    assert d["crossover_rad_s"] == pytest.approx(wc, rel=1e-6) == pytest.approx(3.28, abs=0.01)
    assert d["phase_margin_deg"] == pytest.approx(pm, rel=1e-6) == pytest.approx(71.6, abs=0.05)
    assert d["overshoot_percent"] == pytest.approx(100 * (y.max() - 1), abs=0.01)
    assert d["steady_state_error_percent"] == pytest.approx(0.0, abs=1e-9)
    assert d["status"] == "ok"


def test_the_printed_eq_3_6_does_not_give_eq_4_2():
    # As printed, 8.722 (0.1402 s + 1)(3 s + 1)/((0.0421 s + 1) s): its Tustin image has no zero at α.
    printed = 8.722 * (0.1402 * S + 1) * (3 * S + 1) / ((0.0421 * S + 1) * S)
    zeros = np.real(discretize(printed, 1e-2, "tustin").zeros)
    assert min(abs(zeros - 0.97650403)) > 0.005
