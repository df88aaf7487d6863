"""The design side on the result protocol: every result class's to_dict/table/figures/timeseries, the
reports' statuses and exit codes, a zpk plant without zeros, and the bad-input campaign (issue 11)."""

import ast
import json
import math
import pathlib

import control
import numpy as np
import pytest
from matplotlib.figure import Figure

from axislab.design import card_report, discretize_report, loop_report, sampled, third_order_report
from axislab.design import third_order as t3
from axislab.design.discretisation import discretize
from axislab.design.loop_shape import evaluate, lag, lead, lead_lag, pi
from axislab.design.sample_rate import SampleRateRule, sample_rate_error
from axislab.design.scenario import half_sine
from axislab.design.servo_card import ServoCardFilter, card_run, search_pd
from axislab.design.third_order_steps import ThirdOrderLoop, no_reversal_family, sample_period_family
from axislab.exceptions import InputError
from axislab.identify import fit_frequency_response, identify_report
from axislab.plot import unmanaged
from axislab.results import Result, has_unit_suffix, names_a_quantity

P = control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3, -55 + 260j, -55 - 260j], 7)   # eq 2.24
PACKAGE = pathlib.Path(__file__).resolve().parent.parent / "python" / "axislab"

SMALL = """title = "small"
[plant]
kind = "zpk"
gain = 10
zeros = []
poles = [-1, -5]

[[loop]]
kind = "lead-lag"
crossover = "3 rad/s"
phase_margin = "60 deg"

[discretize]
period = "10 ms"
methods = ["zoh", "tustin", "forward", "backward", "matched"]
systems = ["plant", "lead-lag"]

[card]
period = "1 ms"
counts_per_unit = "1000 BLU/rad"
output_scale = "0.001 V/BLU"
gains = [[20, 200]]

[card.move]
kind = "step"
distance = "1 rad"
duration = "2 s"
"""


@pytest.fixture
def small(tmp_path):
    """A zpk plant with an empty zero list (the crash of issue 11), every method, a short card run."""
    p = tmp_path / "small.toml"
    p.write_text(SMALL)
    return p


def check_keys(value, where="to_dict()"):
    """Every key that names a quantity carries a unit suffix (results.UNIT_SUFFIXES), all the way down."""
    if isinstance(value, dict):
        for k, v in value.items():
            assert isinstance(k, str), where
            assert not names_a_quantity(k) or has_unit_suffix(k), f"{where}.{k}: a quantity without a unit"
            check_keys(v, f"{where}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            check_keys(v, f"{where}[{i}]")


def one_of_each():
    w = np.geomspace(1, 1000, 40)
    h = 50 / (1j * w + 10)
    fit = fit_frequency_response(w, abs(h), np.angle(h, deg=True), real_poles=1, complex_poles=0, real_zeros=0,
                                 complex_zeros=0)
    card = card_run(ServoCardFilter(kp=20, kd=200), control.tf([1.0], [1.0, 1.0, 0.0]), np.full(500, 1.0), 1e-3,
                    counts_per_unit=1000, output_scale=1e-3)
    search = search_pd(control.tf([1.0], [1.0, 1.0, 0.0]), np.full(500, 1.0), 1e-3, counts_per_unit=1000,
                       output_scale=1e-3, kp_values=[10, 20], kd_values=[0, 200], refine=False)
    curves = [r for r in t3.criteria_table() if isinstance(r, t3.CriterionCurve)]
    return [fit, lead_lag(P, 3.0, 60.0), evaluate(P, 1e-3, kind="proportional"), discretize(P, 1e-3, "zoh"),
            discretize(control.ss([[-1.0, 0.0], [0.0, -2.0]], np.eye(2), np.eye(2), np.zeros((2, 2))), 0.1, "zoh"),
            card, search, no_reversal_family(n=2, duration=0.02), sample_period_family(periods=[1e-3, 2e-3],
                                                                                        duration=0.02),
            t3.constrained_itae(), curves[0],
            t3.BorderTable("b", "Fig 33", tuple(t3.border_table_no_reversal(3))), SampleRateRule.compute()]


def test_every_result_follows_the_protocol():
    points = [r for r in t3.criteria_table() if isinstance(r, t3.CriterionPoint)]
    with unmanaged():            # bare figures even if another test has imported pyplot: none is kept
        check_protocol(one_of_each() + points[:1])


def check_protocol(results):
    for r in results:
        kind = type(r).__name__
        assert isinstance(r, Result), kind
        assert isinstance(r.name, str) and r.name and isinstance(r.status, str) and r.ok == (r.status == "ok")
        d = r.to_dict()
        json.dumps(d, allow_nan=False)                      # strict JSON on its own, before the envelope
        check_keys(d, kind)
        assert isinstance(r.table(), str) and r.table()
        figs = r.figures()
        assert isinstance(figs, dict) and all(isinstance(f, Figure) for f in figs.values()), kind
        ts = r.timeseries()
        if ts is not None:
            assert list(ts)[0] == "time_s", kind
            assert len({len(v) for v in ts.values()}) == 1, kind
            check_keys(ts, f"{kind}.timeseries()")


def test_no_class_name_of_the_design_side_is_used_twice_in_the_package():
    where = {}
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef):
                where.setdefault(node.name, []).append(path.relative_to(PACKAGE).as_posix())
    mine = [p for p in PACKAGE.rglob("*.py")
            if p.relative_to(PACKAGE).parts[0] == "design" or p.relative_to(PACKAGE).as_posix() == "identify.py"]
    for path in mine:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                assert len(where[node.name]) == 1, (node.name, where[node.name])


def test_zpk_plant_without_zeros_discretizes_by_every_method(small):
    r = discretize_report(small)
    assert [d.name for d in r.results][:5] == [f"plant: {m}" for m in ("zoh", "tustin", "forward", "backward",
                                                                        "matched")]
    assert r.exit_code == 0                        # T = 10 ms keeps the forward images of -1, -5 inside
    by = {d.name: d.to_dict() for d in r.results}
    T = 0.01
    # forward: 10/((z - 1 + T)(z - 1 + 5T)): the numerator is 10 T², no zeros (a few ulps).
    assert by["plant: forward"]["zeros"] == [] and by["plant: forward"]["numerator"] == pytest.approx([10 * T**2],
                                                                                                     rel=1e-14)
    # ZOH: one zero (relative degree 2 → 1 sample of delay), from the pencil; against scipy's state space.
    zoh = by["plant: zoh"]
    assert len(zoh["zeros"]) == 1 and len(zoh["numerator"]) == 2
    import scipy.signal
    A, B, C, D = control.ssdata(control.ss(control.zpk([], [-1, -5], 10)))
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete((A, B, C, D), T, method="zoh")
    z0 = np.exp(0.7j)
    h_ref = (Cd @ np.linalg.solve(z0 * np.eye(2) - Ad, Bd) + Dd)[0, 0]
    h = np.polyval(zoh["numerator"], z0) / np.polyval(zoh["denominator"], z0)
    assert h == pytest.approx(h_ref, rel=1e-12)      # both well conditioned at |z - pole| ~ 0.7
    json.dumps(r.to_dict(), allow_nan=False)


def test_forward_rule_at_a_long_period_is_unstable_and_the_report_exits_3(small):
    text = small.read_text().replace('period = "10 ms"', 'period = "0.5 s"')
    small.write_text(text)
    r = discretize_report(small)
    bad = [d.name for d in r.results if not d.ok]
    # 1 + pT = -1.5 for p = -5: outside the unit circle; every other rule maps the open left half plane inside.
    assert bad == ["plant: forward"] and r.results[2].status == "unstable" and r.exit_code == 3


def test_a_diverged_card_run_exits_3(tmp_path):
    text = SMALL.replace('zeros = []\npoles = [-1, -5]', 'zeros = []\npoles = [0, 50]').replace(
        "gains = [[20, 200]]", "gains = [[25000, 0], [0, 0]]")
    p = tmp_path / "unstable.toml"
    p.write_text(text)
    r = card_report(p)
    assert [x.status for x in r.results] == ["diverged", "ok"] and r.exit_code == 3
    assert r.results[0].to_dict()["samples"] < 2000     # the arrays stop where the state left its bound


def test_loop_report_statuses(small):
    r = loop_report(small)
    assert [d.status for d in r.results] == ["ok"] and r.exit_code == 0
    text = small.read_text().replace('phase_margin = "60 deg"', 'phase_margin = "170 deg"')
    small.write_text(text)
    r = loop_report(small)
    assert r.results[0].status == "infeasible" and r.exit_code == 3 and "infeasible" in r.table()


def test_card_report_timeseries_and_table(small):
    r = card_report(small)
    ts = r.timeseries()
    assert list(ts) == ["Kp=20 Kd=200"]
    cols = ts["Kp=20 Kd=200"]
    assert list(cols) == ["time_s", "reference_counts", "output_counts", "command_counts", "saturated"]
    assert cols["reference_counts"][-1] == 1000.0                  # 1 rad at 1000 counts/rad
    assert "Kp=20 Kd=200" in r.table() and sorted(r.figures()) == ["Kp=20 Kd=200-response", "card-response"]


def test_fit_warns_of_a_root_at_its_bound():
    # Two real poles fitted as one complex pair: its damping ratio runs to its bound 1 (a double real pole).
    w = np.geomspace(0.1, 100, 60)
    h = 10 / ((1j * w + 1) * (1j * w + 10))
    fit = fit_frequency_response(w, abs(h), np.angle(h, deg=True), real_poles=0, complex_poles=1, real_zeros=0,
                                 complex_zeros=0)
    assert any("damping ratio 1, its bound" in x for x in fit.warnings)
    assert fit.warnings == tuple(fit.to_dict()["warnings"]) and "warning: the complex pole pair" in fit.table()
    exact = fit_frequency_response(w, abs(h), np.angle(h, deg=True), real_poles=2, complex_poles=0, real_zeros=0,
                                   complex_zeros=0)
    assert exact.warnings == ()


def test_identify_report_from_arrays_and_its_orders():
    w = np.geomspace(1, 1000, 40)
    h = 50 / (1j * w + 10)
    r = identify_report((w, abs(h), np.angle(h, deg=True)), real_poles=1)
    fit = r.results[0]
    assert r.scenario is None and r.command == "design identify" and fit.orders["complex_poles"] == 0
    # Noise-free data of the model's own structure: the pole to the least squares' tolerance (~1e-8).
    assert fit.to_dict()["poles_rad_s"] == pytest.approx([-10.0], rel=1e-6)
    with pytest.raises(InputError) as e:
        identify_report((w, abs(h), np.angle(h, deg=True)))
    assert e.value.key == "orders" and "--real-poles" in str(e.value)


# -- the bad-input campaign: each call must raise InputError (or TypeError) naming the argument

W, M, PH = np.array([1.0, 2.0, 3.0]), np.ones(3), np.zeros(3)
ONE = dict(real_poles=1, complex_poles=0, real_zeros=0, complex_zeros=0)
PLANT2 = control.tf([1.0], [1.0, 1.0, 0.0])

CAMPAIGN = [
    (lambda: discretize(P, 1e300, "zoh"), "period"),                        # e^{pT} overflows
    (lambda: discretize(P, 1e-3, "zoh").default_frequencies(10**9), "n"),
    (lambda: discretize(P, 1e-3, "zoh").bode(np.full(2_000_000, 1.0)), "frequencies"),
    (lambda: discretize(P, 1e-3, "zoh").bode([]), "frequencies"),
    (lambda: discretize(P, 1e-3, "zoh").max_errors(2.0), "band"),
    (lambda: lead(P, 1e300, 60), "crossover"),                               # |P(jωc)| underflows
    (lambda: lag(P, 2.0, ratio=1e300), "ratio"),
    (lambda: pi(P, 1e300), "base_compensator"),
    (lambda: evaluate(P, 1e300), "compensator"),
    (lambda: evaluate(P, -1e300), "compensator"),
    (lambda: ServoCardFilter(kp=10**400), "kp"),
    (lambda: ServoCardFilter(kp="5"), "kp"),
    (lambda: ServoCardFilter(kp=math.nan), "kp"),
    (lambda: ServoCardFilter(kp=1, lim=math.inf), "lim"),
    (lambda: ServoCardFilter(kp=1).tf(-1.0), "period"),
    (lambda: ServoCardFilter(kp=1).simulate(PLANT2, [1.0], 1e-3, counts_per_unit="x", output_scale=1),
     "counts_per_unit"),
    (lambda: ServoCardFilter(kp=1).simulate(PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1,
                                            substeps=math.inf), "substeps"),
    (lambda: ServoCardFilter(kp=1).simulate(PLANT2, [], 1e-3, counts_per_unit=1, output_scale=1), "reference"),
    (lambda: ServoCardFilter(kp=1).simulate(PLANT2, np.zeros(20_000_001), 1e-3, counts_per_unit=1,
                                            output_scale=1), "len(reference) * substeps"),
    (lambda: search_pd(PLANT2, [], 1e-3, counts_per_unit=1, output_scale=1), "reference"),
    (lambda: search_pd(PLANT2, [0.0, math.nan], 1e-3, counts_per_unit=1, output_scale=1), "reference[1]"),
    (lambda: search_pd(PLANT2, np.ones(100_000), 1e-3, counts_per_unit=1, output_scale=1,
                       kp_values=range(1, 2000), kd_values=[0]), "len(kp_values) * len(kd_values) * len(reference)"),
    (lambda: search_pd(PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1, kp_values=[]), "kp_values"),
    (lambda: search_pd(PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1, kd_values=[1.5]), "kd_values[0]"),
    (lambda: search_pd(PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1, max_overshoot_percent=-1),
     "max_overshoot_percent"),
    (lambda: sampled.feedback_controller("x", 0, 0, 1e-3), "gain"),
    (lambda: sampled.run_loop(PLANT2, sampled.feedback_controller(1, 0, 0, 1e-3), [1.0], 1e-3, substeps=0),
     "substeps"),
    (lambda: sampled.step_info([0, 1], [0, 1], []), "final"),
    (lambda: sampled.step_info([0, 1], [0, 1, 2], 1.0), "output"),
    (lambda: sample_rate_error(1e300), "omega_tau"),
    (lambda: ThirdOrderLoop(substeps=0), "substeps"),
    (lambda: ThirdOrderLoop(damping_ratio=math.nan), "damping_ratio"),
    (lambda: ThirdOrderLoop().step(3, 3, size="x"), "size"),
    (lambda: ThirdOrderLoop().step(3, 3, duration=1e9), "duration"),               # 2e12 plant steps
    (lambda: t3.border_table_no_reversal(10**9), "n"),
    (lambda: t3.border_table_no_reversal(2.5), "n"),
    (lambda: t3.border_table_three_real(1), "n"),
    (lambda: sample_period_family(periods=[]), "periods"),
    (lambda: sample_period_family(periods=[1e-3, -1.0]), "periods[1]"),
    (lambda: half_sine(1.0, 0.5, 1e9, 1e-3), "duration"),
    (lambda: fit_frequency_response(W, M, PH, **dict(ONE, real_poles=10**400)),
     "real_poles + 2 complex_poles + integrators"),
    (lambda: fit_frequency_response(np.geomspace(1, 10, 100), np.ones(100), np.zeros(100),
                                    **dict(ONE, complex_poles=11)), "real_poles + 2 complex_poles + integrators"),
    (lambda: fit_frequency_response(np.geomspace(1, 10, 100), np.ones(100), np.zeros(100),
                                    **dict(ONE, real_poles=0, integrators=-21)),
     "real_zeros + 2 complex_zeros - integrators"),
    (lambda: fit_frequency_response(np.geomspace(1, 10, 100_001), np.ones(100_001), np.zeros(100_001), **ONE),
     "len(frequency)"),
    (lambda: identify_report((W, M, PH)), "orders"),
    (lambda: card_report(PACKAGE.parent.parent / "examples" / "bender-design.toml", search="yes"), "search"),
]


@pytest.mark.parametrize("call,key", CAMPAIGN, ids=[k for _, k in CAMPAIGN])
def test_bad_input_raises_input_error_naming_the_argument(call, key):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.key == key, str(e.value)


@pytest.mark.parametrize("call", [
    lambda: identify_report(5, real_poles=1),
    lambda: identify_report((W, M, PH), real_poles=1, delay="yes"),
    lambda: loop_report(123),
    lambda: third_order_report(families="yes"),
    lambda: search_pd(PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1, refine=1),
    lambda: card_run("filter", PLANT2, [1.0], 1e-3, counts_per_unit=1, output_scale=1),
    lambda: no_reversal_family(loop="loop"),
    lambda: discretize(P, 1e-3, "zoh", label=3),
])
def test_wrong_types_raise_type_error(call):
    with pytest.raises(TypeError):
        call()


def test_refused_sizes_are_refused_before_any_work():
    # The budget says how much was asked: a search of 1999 runs of 100 000 samples, 2e8 in all.
    with pytest.raises(InputError, match="1999 runs of 100000 samples"):
        search_pd(PLANT2, np.ones(100_000), 1e-3, counts_per_unit=1, output_scale=1, kp_values=range(1, 2000),
                  kd_values=[0], refine=False)
