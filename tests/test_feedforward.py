"""ZPETC and IKF reference prefilters (Seethaler 1993, eqs 2.3-2.4) on the thesis's machine."""

import warnings

import control
import numpy as np
import pytest

from axislab.contour.feedforward import (IkfPrefilter, ZpetcPrefilter, closed_loop, following_error,
                                         ikf_filter, ikf_taps, zpetc_filter)
from axislab.contour.paths import CornerPath, ExplicitPath
from axislab.contour.controllers import Controller, preset
from axislab.exceptions import InputError

T = 0.5e-3


def s_curve(amplitude=20000.0, duration=0.5, dt=0.016):
    """A rest-to-rest cycloidal move of both axes (x forward, y back at half the amplitude): smooth,
    well inside the current and speed limits, so the linear model holds."""
    t = np.minimum(np.arange(0, duration + 2 * dt, dt), duration)
    x = amplitude * (t / duration - np.sin(2 * np.pi * t / duration) / (2 * np.pi))
    return ExplicitPath(np.column_stack([x, -0.5 * x]), name="s-curve")


def freq_grid():
    return np.linspace(1e-3, np.pi / T * 0.999, 400)


@pytest.fixture(scope="module")
def gcl(machine):
    return closed_loop(machine.axes[0], T)


def test_closed_loop_is_the_filter_and_zoh_plant(machine, thesis_axis, thesis_filter, gcl):
    ref = control.feedback(thesis_filter.loop_transfer_function(thesis_axis), 1)
    w = freq_grid()
    z = np.exp(1j * w * T)
    assert np.allclose(gcl(z), ref(z), rtol=1e-9, atol=1e-12)
    assert np.real(gcl.dcgain()) == pytest.approx(1.0, abs=1e-9)      # type 1: BLU in, BLU out
    assert sorted(np.round(np.real(gcl.zeros()), 4)) == [-0.9677, 0.9015]
    assert len(gcl.poles()) == 3 and np.all(np.abs(gcl.poles()) < 1)
    # A heavier model only moves the velocity-loop pole: the loop is a different one.
    heavy = closed_loop(machine.axes[0], T, inertia_scale=1.2)
    assert not np.allclose(np.sort(np.abs(heavy.poles())), np.sort(np.abs(gcl.poles())))


def test_zpetc_has_zero_phase_and_unit_dc_gain(gcl):
    f = zpetc_filter(gcl)
    assert f.status == "ok"
    assert np.allclose(np.real(f.cancelled), [0.9015], atol=1e-4)
    assert np.allclose(np.real(f.kept), [-0.9677], atol=1e-4)
    assert f.relative_degree == 1 and f.preview == 2
    w = freq_grid()
    h = (f.transfer_function() * gcl)(np.exp(1j * w * T))
    assert np.max(np.abs(np.angle(h))) < 1e-6
    low = w < 2 * np.pi * 20
    assert np.max(np.abs(np.abs(h[low]) - 1)) < 1e-3
    # The overall gain is B⁻(z)B⁻(1/z)/B⁻(1)² = 1 at DC, falling towards Nyquist.
    assert np.all(np.diff(np.abs(h)) <= 1e-12)


def test_cancelling_the_sampling_zero_inverts_exactly(gcl):
    f = zpetc_filter(gcl, cancel_negative=True)
    assert f.preview == 1 and f.kept.size == 0
    h = (f.transfer_function() * gcl)(np.exp(1j * freq_grid() * T))
    assert np.allclose(h, 1.0, atol=1e-9)


def test_unstable_inverse_is_reported():
    g = control.tf([1.0, -1.2], [1.0, -0.5, 0.0], 1.0)      # a zero at 1.2, outside the unit circle
    assert zpetc_filter(g).status == "ok"
    forced = zpetc_filter(g, radius=1.5)                      # forced into B⁺: reported, not raised
    assert forced.status == "unstable inverse"


def test_bad_inputs():
    with pytest.raises(InputError):
        zpetc_filter(control.tf([1.0], [1.0, 1.0]))           # continuous
    with pytest.raises(InputError):
        IkfPrefilter(order=0)
    with pytest.raises(InputError):
        ZpetcPrefilter(inertia_scale=0.0)


def test_apply_holds_the_ends(gcl):
    f = zpetc_filter(gcl)
    x = np.concatenate([np.zeros(50), np.linspace(0, 100, 200), np.full(200, 100.0)])
    y = f.apply(x)
    assert y.shape == x.shape
    assert y[0] == pytest.approx(0.0, abs=1e-9) and y[-1] == pytest.approx(100.0, abs=1e-6)
    assert np.allclose(f.apply(np.full(30, 7.0)), 7.0)
    # Filter then loop gives the input back, undelayed, up to the kept zero's smoothing
    # B⁻(z)B⁻(1/z)/B⁻(1)² = 1 + c/(1+c)² δ² (c = 0.9677): 0.25 x the kinks' second difference 0.5.
    out = control.forced_response(gcl, U=y).outputs
    err = np.abs(out - x)
    assert np.max(err) < 0.13 and err[-1] < 1e-6
    assert np.max(np.delete(err, [49, 50, 249, 250])) < 1e-3


def test_ikf_taps_are_a_linear_phase_low_pass(machine, gcl):
    h = ikf_taps(10, 197.0, T)
    assert len(h) == 21 and np.allclose(h, h[::-1]) and h.sum() == pytest.approx(1.0, abs=1e-12)
    w = freq_grid()
    n = np.arange(-10, 11)
    H = np.exp(-1j * np.outer(w * T, n)) @ h               # centred: real, i.e. zero (linear) phase
    assert np.max(np.abs(H.imag)) < 1e-12
    f = ikf_filter(gcl, 10, 197.0, T)
    assert f.preview == zpetc_filter(gcl).preview + 10
    # Weck's defaults: N = τ1/ΔT = 10 for the thesis's 5.08 ms drive.
    d = IkfPrefilter().design(machine)[0]
    assert d.preview == 12


def test_zpetc_cuts_the_following_error_in_the_machine(machine):
    path = s_curve()
    base = machine.run(path, preset("simple_servo"))
    runs = {k: machine.run(path, Controller(k, prefilter=p)) for k, p in (
        ("zpetc", ZpetcPrefilter()), ("zpetc 20% off", ZpetcPrefilter(inertia_scale=1.2)),
        ("ikf", IkfPrefilter()))}
    e0 = np.max(np.abs(following_error(base)))
    e = {k: np.max(np.abs(following_error(r))) for k, r in runs.items()}
    assert all(r.status == "ok" for r in runs.values())
    assert all(r.saturated_time == 0 for r in (base, *runs.values()))
    assert e0 > 200                                   # ~ φss v = 3 ms x 80 000 BLU/s
    assert e["zpetc"] < e0 / 100                      # measured 0.9 BLU (the encoder's 1 BLU)
    assert e["zpetc"] < e["zpetc 20% off"] < e0 / 10  # measured 2.2 BLU: the improvement shrinks
    assert e["ikf"] < e0 / 10
    # Ends where the path ends (the prefilter's tail lets the output settle on it).
    for r in runs.values():
        assert np.allclose(r.reference[-1], path.samples[-1], atol=1e-3)


def test_ikf_lowers_the_peak_command_on_the_corner(machine):
    corner = CornerPath(533, [4, 6, 4], [1066, 1066])
    z = machine.run(corner, Controller("zpetc", prefilter=ZpetcPrefilter()))
    i = machine.run(corner, Controller("ikf", prefilter=IkfPrefilter()))
    peak = {k: np.max(np.abs(r.filter_output)) for k, r in (("z", z), ("i", i))}
    assert peak["i"] < 0.95 * peak["z"]               # measured 4148 against 4707 counts


def test_unstable_inverse_warns_and_runs(machine):
    class Forced(ZpetcPrefilter):
        def design(self, m):
            return tuple(zpetc_filter(control.tf([1.0, -1.2], [1.0, -0.5, 0.0], T), radius=1.5)
                         for _ in m.axes)

    ref = np.zeros((20, 2))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out, vel = Forced(max_tail=0.0).apply(ref, ref, machine)
    assert any("unstable inverse" in str(w.message) for w in caught)
    assert out.shape == vel.shape == (21, 2)          # one sample of lead-in: the preview
