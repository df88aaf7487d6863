"""Part programs that would hang, crash or mislead (issue 12, item 6; found by a bad-input campaign and a
new user's walk): budgets refused at their block, errors as LinuxCNC gives them, and results that say
what the path did. Each expected value is worked out in the comment beside it.
"""

import copy
import re
import math
import shutil
import subprocess

import pytest

from axislab.contour import scenario
from axislab.contour.controllers import preset
from axislab.contour.feed_check import feed_warnings
from axislab.contour.gcode import GcodeError, parse, read
from axislab.contour.gcode_sample import GcodePath
from axislab.exceptions import InputError, ScenarioError

pytestmark = pytest.mark.filterwarnings("ignore::axislab.contour.gcode_sample.GcodeWarning")
RS274 = shutil.which("rs274")

AXIS = {
    "torque_constant": "0.2967 N*m/A", "inertia": "0.9636e-3 kg*m^2", "amplifier_gain": "13.6136 A/V",
    "tach_gain": "0.047 V*s/rad", "current_limit": "10 A", "dac_gain": "0.0049 V", "max_speed": "2000 rpm",
    "encoder_counts": 4000, "screw_lead": "4 mm", "filter": {"zeta": 1.0, "phase_lag": "3 ms"},
}


def machine_doc(path):
    return {"machine": {"master_period": "16 ms", "slave_period": "0.5 ms"}, "axis_defaults": dict(AXIS),
            "axis": [{"name": "x"}, {"name": "y"}], "path": [dict(path)], "controller": [{"kind": "velocity_spline"}]}


def read_doc(d, base):
    return scenario.parse(copy.deepcopy(d), base=str(base))


# ---------------------------------------------------------------------------------------- budgets

@pytest.mark.parametrize("text, line, word", [
    ("G0 Z5\nG91 G81 X5 Y5 Z-1 R-2 L1000000000 F100", 2, "L1000000000"),     # 5e9 moves of drilling
    ("G83 X5 Y5 Z-100 R2 Q0.0000001 F100000", 1, "G83"),                      # 1e9 pecks of 0.1 nm
])
def test_a_cycle_that_would_command_millions_of_moves_is_refused_at_once(text, line, word):
    # Refused by the cycle's own count, before any of its moves is made (it hung before): the message
    # gives the block's count, billions, not the 2,000,001st move.
    with pytest.raises(GcodeError, match=rf"<program>:{line}:\d+: {word} = [\d,]+ moves \(this block would "
                                         rf"command \d{{1,3}}(,\d{{3}}){{3,}}\): .*at most 2,000,000"):
        parse(text)


def test_brackets_nested_too_deep_are_refused_not_a_recursion_error():
    deep = "G1 X" + "[" * 500 + "1" + "]" * 500 + " F900"
    with pytest.raises(GcodeError, match=r"1:\d+: \[ = brackets nested more than 100 deep"):
        parse(deep)
    assert parse("G1 X" + "[" * 90 + "2" + "]" * 90 + " F900").moves[0].end[0] == 2.0


def test_a_run_beyond_the_cores_budget_is_refused_before_interpolation_naming_the_block(tmp_path):
    # 100 m at F100 is 60 000 s: 3.75e6 master samples, 1.2e8 slave periods of 13 values > 2e8.
    (tmp_path / "far.ngc").write_text("G21 G1 X10 F600\nG1 X100000 F100\nM2\n")
    sc = read_doc(machine_doc({"kind": "gcode", "file": "far.ngc"}), tmp_path)
    with pytest.raises(InputError, match=r"recorded values: .* its longest block is line 2, [\d,]+ master samples"):
        sc.machine.run(sc.paths[0], sc.controllers[0])


# ------------------------------------------------------------------------------ O-words as LinuxCNC

@pytest.mark.parametrize("text, problem", [
    ("o100 sub\no200 sub\nG1 X5 F900\no200 endsub\no100 endsub\no200 call\nM2", "inside o100 sub (a nested definition)"),
    ("o100 sub\nG1 X1 F100\no100 endsub\no100 sub\nG1 X2 F100\no100 endsub\no100 call\nM2",
     "o100 sub defined again (first on line 1)"),
])
def test_nested_and_repeated_definitions_are_refused(text, problem, tmp_path):
    with pytest.raises(GcodeError, match=re.escape(problem)):
        parse(text)
    if RS274:                                     # LinuxCNC refuses both too
        (tmp_path / "p.ngc").write_text(text + "\n")
        r = subprocess.run([RS274, "-g", str(tmp_path / "p.ngc"), str(tmp_path / "p.out")],
                           stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
        assert r.returncode != 0


# ------------------------------------------------------------------------------- words and values

def test_g64_p0_is_no_tolerance():
    assert parse("G64 P0\nG1 X1 F100").path_tolerance is None
    assert parse("G64 P0.01\nG1 X1 F100\nG64 P0\nG1 X2").path_tolerance == pytest.approx(0.01)


def test_invisible_characters_are_shown_escaped():
    with pytest.raises(GcodeError) as e:
        parse("G1 X1 F100\n\x1b")
    assert "\x1b" not in str(e.value) and "\\x1b" in str(e.value)


def test_the_api_refuses_what_is_not_a_file_or_a_flag():
    with pytest.raises(InputError, match="program file"):
        read(None)
    with pytest.raises(InputError, match="block_delete"):
        parse("G1 X1 F100", block_delete="yes")
    with pytest.raises(GcodeError, match=r"^None:1:"):
        parse("G41", source=None)


def test_an_e_after_a_number_is_explained():
    with pytest.raises(GcodeError, match="no exponent"):
        parse("G1 X1e5 F100")


# ------------------------------------------------------------------------------- scenario messages

def test_scenario_keys_of_a_gcode_path_are_named_in_full(tmp_path):
    (tmp_path / "p.ngc").write_text("G1 X1 F100\nM2\n")
    base = {"kind": "gcode", "file": "p.ngc"}
    for extra, match in [({"feed_override": 0}, r"path\[0\]\.feed_override = 0"),
                         ({"axes": ["x", "q"]}, r"path\[0\]\.axes = \['x', 'q'\]"),
                         ({"file": "missing.ngc"}, r"path\[0\]\.file = "),
                         ({"tolerance": "programme"}, r"path\[0\]\.tolerance = 'programme': .*or \"program\"")]:
        with pytest.raises(ScenarioError, match=match):
            read_doc(machine_doc(dict(base, **extra)), tmp_path)


# ----------------------------------------------------------------------------- what the result says

def test_a_path_followed_exactly_has_no_finite_eta():
    from types import SimpleNamespace

    from axislab.contour.run import Run

    # η = path speed / max error (eq 4.9): an error of 7e-15 BLU is rounding, not a finite η of 1e19.
    assert math.isinf(Run.eta.fget(SimpleNamespace(max_path_error=7e-15, path_speed=1e5)))
    assert Run.eta.fget(SimpleNamespace(max_path_error=2.0, path_speed=1e5)) == 5e4


def test_moves_shorter_than_a_feed_step_ask_no_acceleration(tmp_path):
    # 25 nm moves at F5000: one master period each, at 25 nm per 16 ms, not at F5000's velocity.
    text = "G21 G1 X10 F5000\nG1 X10.000025\nG1 X10.00005\nM2\n"
    sc = read_doc(machine_doc({"kind": "line", "start": ["0 mm", "0 mm"], "end": ["1 mm", "0 mm"],
                               "feed": "60 mm/min"}), tmp_path)
    warned = {}
    for w in feed_warnings(GcodePath(text, blu_per_mm=1000), sc.machine):
        warned.setdefault(w.line, []).append(w)
    assert 3 not in warned                       # 25 nm after 25 nm: the same velocity, no change
    # Line 2 stops F5000 within one period (83.333 mm/s to 0.025 µm / 16 ms): (83.3333 - 0.0015625) / 0.016.
    (stop,) = [w for w in warned[2] if w.axis == "x"]
    assert stop.asked / 1000 == pytest.approx((5000 / 60 - 0.025e-3 / 0.016) / 0.016, rel=1e-9)
    assert 1 in warned                           # line 1 starts at F5000 from rest


def test_clamped_feeds_are_shown_as_programmed_and_rapids_run_at_max_feed(tmp_path):
    sc = read_doc(machine_doc({"kind": "line", "start": ["0 mm", "0 mm"], "end": ["1 mm", "0 mm"],
                               "feed": "60 mm/min"}), tmp_path)
    p = GcodePath("G0 X5\nG1 Y10 F1000000\nG0 X0", blu_per_mm=1000, max_feed=8000.0, leading_rapids="sample")
    text = [str(w) for w in feed_warnings(p, sc.machine)]
    assert any("G1 F1e+06 (run at 8000)" in t for t in text), text
    s = p.samples(0.016).positions[:, 0] / 1000
    assert s[1] - s[0] == pytest.approx(8000 / 60 * 0.016)          # the opening G0 at max_feed


def test_slowed_arcs_and_the_time_they_cost_reach_the_result(tmp_path):
    # r = 2 mm at F3000 with a 0.001 mm chord at 16 ms: F_max = 60 r Δθmax / Δt, Δθmax = 2 acos(1 - tol/r).
    (tmp_path / "arc.ngc").write_text("G21 G1 X2 F3000\nG3 X-2 Y0 I-2 J0\nM2\n")
    sc = read_doc(machine_doc({"kind": "gcode", "file": "arc.ngc"}), tmp_path)
    d = sc.machine.run(sc.paths[0], sc.controllers[0]).to_dict()
    fmax = 60 * 2 * 2 * math.acos(1 - 0.001 / 2) / 0.016
    length = math.pi * 2
    assert d["slowed_arcs"] == 1
    assert d["slowed_time_s"] == pytest.approx(length * 60 * (1 / fmax - 1 / 3000), rel=1e-9)


def test_an_error_beyond_the_programs_g64_p_is_pointed_out(tmp_path):
    from axislab.contour.report import contour_report

    (tmp_path / "p.ngc").write_text("G21 G64 P0.0001\nG1 X5 F2400\nY5\nM2\n")
    rep = contour_report(read_doc(machine_doc({"kind": "gcode", "file": "p.ngc"}), tmp_path))
    assert "is beyond the program's G64 P 0.1 µm (tolerance = \"program\" holds the run to it)" in rep.table()
