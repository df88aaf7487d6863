"""``axislab compare``: the rows scripts rely on, failed designs in their rows, CCC's defining property."""

import json
import pathlib
import re

import pytest

from axislab.cli import main
from axislab.contour import compare as cp
from axislab.contour.paths import CirclePath

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "compare-thesis.toml"


@pytest.fixture(scope="module")
def rows():
    scen = cp.read(EXAMPLE)
    return [r.to_dict() for r in cp.compare(scen.machine, scen.paths, scen.controllers)]


def test_rows_have_the_promised_keys(rows):
    assert len(rows) == 3 * 11
    for row in rows:
        for key in ("controller", "path", "status", "traverse_time_s", "max_path_error_blu", "rms_path_error_blu",
                    "eta_per_s", "peak_current_a", "saturated_time_s"):
            assert key in row


def test_state_line_rows_match_table_4_1(rows):
    # The state-line rows are the contour command's: 0.224 s / 510 BLU and 0.2855 s / 78.6 BLU (docs/contour.md).
    r = {(x["controller"], x["path"]): x for x in rows}
    assert r[("simple servo", "corner 500 rpm")]["max_path_error_blu"] == pytest.approx(510.0, abs=0.5)
    assert r[("velocity spline", "corner 500 rpm")]["traverse_time_s"] == pytest.approx(0.2855)


def test_cross_coupling_reduces_contour_error_on_a_circle(machine):
    # Section 2.6 (Koren): coupling the axes through the contour error reduces it against the same axis
    # laws run independently.
    circle = CirclePath([0, 0], 5000, 3.0, ramp=0.25)
    specs = (cp.ControllerSpec("independent", "pid_ff", {}), cp.ControllerSpec("coupled", "ccc", {}))
    independent, coupled = cp.compare(machine, (circle,), specs)
    assert coupled.status == "ok" and coupled.max_path_error < 0.75 * independent.max_path_error


def test_a_failed_design_is_reported_and_the_others_run(machine, monkeypatch):
    circle = CirclePath([0, 0], 5000, 3.0, ramp=0.25)

    def broken(*a, **k):
        raise ValueError("no model")

    monkeypatch.setattr(cp.rf, "controller", broken)
    specs = (cp.ControllerSpec("P", "p", {}), cp.ControllerSpec("simple", "simple_servo", {}))
    failed, ran = cp.compare(machine, (circle,), specs)
    assert failed.status == "design_failed" and "no model" in failed.message and not hasattr(failed, "path_error")
    assert ran.status == "ok"


def test_json_and_bad_input(tmp_path, capsys):
    assert main(["compare", str(EXAMPLE), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["command"] == "compare" and len(data["results"]) == 33
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace('kind = "pid_ff"', 'kind = "lqr"'))
    assert main(["compare", str(bad)]) == 2
    assert "controller[4].kind" in capsys.readouterr().err


def test_variable_gain_contour_error_is_second_order_on_a_circle():
    # Section 2.6 (Koren and Lo): with the curvature term the estimate n·e + κ (t·e)²/2 of the distance to a
    # circle is exact to third order in the error, where n·e alone is exact only to first order.
    import numpy as np

    from axislab.contour.machine import contour_frame

    R = 5000.0
    th = np.linspace(0, 2 * np.pi, 4001)
    ref = np.column_stack([R * np.cos(th), R * np.sin(th)])
    n, t, k = contour_frame(ref)
    i = 1234
    errors = []
    for size in (10.0, 20.0, 40.0):
        e = size * np.array([0.6, 0.8])
        p = ref[i] - e                                    # actual = reference - following error
        exact = np.hypot(*p) - R                          # + outside the circle
        first = n[i] @ e
        second = first + 0.5 * k[i] * (t[i] @ e) ** 2
        errors.append((abs(first - exact), abs(second - exact)))
    # Doubling the error: the first-order miss grows ~4x, the second-order one ~8x and stays far smaller.
    assert errors[2][0] / errors[1][0] == pytest.approx(4, rel=0.2)
    assert all(s < f / 50 for f, s in errors)


def test_out_overlays_every_corner(tmp_path, capsys):
    out = tmp_path / "plots"
    assert main(["compare", str(EXAMPLE), "--out", str(out)]) == 0
    names = {p.name for p in out.glob("*.png")}
    # Each corner path has two corners; the circle has none.
    assert {"corner-500-rpm-corner-1.png", "corner-500-rpm-corner-2.png", "corner-1000-rpm-corner-2.png"} <= names
    assert not any(n.startswith("circle-r-5000-corner") for n in names)
    # Per path an overlay and each run's xy, errors and currents, and one figure per corner (3 x 34 + 4),
    # each named by a slug: single dashes, none at either end ("cross-coupled-variable-gain", not "--").
    assert len(names) == 3 * (1 + 11 * 3) + 4
    assert all(re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*\.png", n) for n in names), sorted(names)
    assert "corner-500-rpm-cross-coupled-variable-gain-xy.png" in names
    assert not list(tmp_path.glob(".axislab-*"))
