"""The fibre-optic probe, the phototransistor circuit and a scan of the casing past the probe.

Oei (1996), ``Oei (1996)`` ch. 7.1: a 0.020" plastic fibre in hypodermic tubing is the
probe's aperture; its tip sits 0.012" from the casing; a phototransistor (β ≈ 100, ``Rc`` = 470 kΩ on
15 V, so ``β Rc = 4.7e7`` V/A, which the thesis misprints as 4.7e8) turns the light into 0 to 15 V; the
casing moves on an x-z stage past the probe.

Model (``docs/locate.md``):

- the probe collects the light from a spot on the plate of diameter ``D = a + 2 h tan(θ)``: the aperture
  ``a`` grown by the cone of half-angle ``θ`` over the standoff ``h``. The default θ = 5° is a choice: a
  plastic fibre's full acceptance (NA ≈ 0.5, θ ≈ 30°) would give D ≈ 0.034", larger than the sum of a
  0.015" web and the edges' blur, and the 0.015" webs of Table 7.1 could not have been resolved. The light
  that leaves a hole deep in a thick moulded casing is itself nearly collimated;
- the collected light is the lamp's relative intensity ``I`` times the fraction of the spot (a uniform
  disc, or a Gaussian of the same RMS radius) that lies over the holes;
- the circuit's output is ``V = sat(gain · I · fraction + dark + noise)`` with a hard clip to
  [0, V_sat] (the transistor's active region is linear up to saturation: the default) or a smooth
  ``V_sat · tanh(u / V_sat)``. The output is taken to rise with light; the thesis's collector voltage
  falls with it (``inverted=True``), which changes no edge, since every threshold here is symmetric.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError
from axislab.locate.geometry import INCH, MAX_LENGTH, Casing, _axis_index, check_casing

__all__ = ["Sensor", "Phototransistor", "Scan", "scan", "autorange", "samples"]

#: Most samples one scan may take.
MAX_SAMPLES = 2_000_000
#: The range of relative lamp intensities taken (the thesis's settings are 1.0-1.4).
MIN_INTENSITY, MAX_INTENSITY = 1e-6, 1e6


def check_sensor(sensor):
    """``sensor`` if it is a :class:`Sensor`, else InputError naming ``sensor``."""
    if not isinstance(sensor, Sensor):
        raise InputError("sensor", sensor, "an axislab.locate Sensor")
    return sensor


def check_circuit(circuit):
    """``circuit`` if it is a :class:`Phototransistor`, else InputError naming ``circuit``."""
    if not isinstance(circuit, Phototransistor):
        raise InputError("circuit", circuit, "an axislab.locate Phototransistor")
    return circuit


def check_seed(seed):
    """``seed`` as an int >= 0, or None."""
    return None if seed is None else v.whole("seed", seed, 0)


def _intensity(intensity, key="intensity"):
    intensity = v.positive(key, intensity)
    if not MIN_INTENSITY <= intensity <= MAX_INTENSITY:
        raise InputError(key, intensity, f"a relative intensity in [{MIN_INTENSITY:g}, {MAX_INTENSITY:g}]")
    return intensity


@dataclass(frozen=True)
class Sensor:
    """The fibre-optic probe.

    Attributes
    ----------
    aperture : float
        Fibre diameter ``a`` [m] (0.020").
    standoff : float
        Tip-to-casing distance ``h`` [m] (0.012").
    half_angle : float
        Half-angle ``θ`` of the cone of light the fibre collects from each point of the plate [rad].
    profile : str
        ``"disc"`` (uniform spot) or ``"gaussian"`` (same RMS radius as the disc).

    Examples
    --------
    >>> s = Sensor()
    >>> round(s.spot_diameter / INCH, 5), s.profile
    (0.0221, 'disc')
    """

    aperture: float = 0.020 * INCH
    standoff: float = 0.012 * INCH
    half_angle: float = math.radians(5.0)
    profile: str = "disc"

    def __post_init__(self):
        aperture = v.positive("aperture", self.aperture)
        if not 1e-7 <= aperture <= 0.1:
            raise InputError("aperture", aperture, "a fibre diameter in [1e-7, 0.1] m")
        object.__setattr__(self, "aperture", aperture)
        standoff = v.non_negative("standoff", self.standoff)
        if standoff > 0.1:
            raise InputError("standoff", standoff, "a standoff of at most 0.1 m")
        object.__setattr__(self, "standoff", standoff)
        a = v.non_negative("half_angle", self.half_angle)
        if a > math.radians(80):
            raise InputError("half_angle", self.half_angle, "an angle of at most 80 deg (1.396 rad)")
        object.__setattr__(self, "half_angle", a)
        if not isinstance(self.profile, str) or self.profile not in ("disc", "gaussian"):
            raise InputError("profile", self.profile, '"disc" or "gaussian"')

    @property
    def spot_diameter(self):
        """``D = a + 2 h tan(θ)`` [m]."""
        return self.aperture + 2 * self.standoff * math.tan(self.half_angle)

    def fraction(self, casing, x, z):
        """Fraction of the spot centred at ``(x, z)`` that lies over ``casing``'s holes.

        Examples
        --------
        >>> round(float(Sensor().fraction(Casing.thesis(), 0.018 * INCH, 0.0)), 6)  # on hole 0's edge
        0.5
        """
        return check_casing(casing).fraction(x, z, self.spot_diameter / 2, self.profile)


@dataclass(frozen=True)
class Phototransistor:
    """The phototransistor circuit: light in, 0 to ``saturation`` volts out.

    Attributes
    ----------
    gain : float
        Output [V] at full exposure and ``I = 1`` before saturation. The default, 23 V, puts the
        fixed 7.5 V threshold where Table 7.1's 500 mV row measured the 0.036" hole: 0.042".
    saturation : float
        ``V_sat`` [V] (the 15 V supply).
    dark : float
        Output with no light [V].
    noise : float
        RMS noise [V], added before the saturation (a saturated transistor's output is quiet).
    response : str
        ``"hard"`` (clip) or ``"smooth"`` (``V_sat tanh(u / V_sat)``).
    inverted : bool
        Output falls with light, as the thesis's collector voltage.

    Examples
    --------
    >>> c = Phototransistor(noise=0.0)
    >>> c.output(np.array([0.0, 0.2, 1.0])).tolist()
    [0.0, 4.6, 15.0]
    >>> round(float(Phototransistor(response="smooth", noise=0.0).output(1.0)), 3)
    13.665
    """

    gain: float = 23.0
    saturation: float = 15.0
    dark: float = 0.0
    noise: float = 0.02
    response: str = "hard"
    inverted: bool = False

    def __post_init__(self):
        for key, check, top in (("gain", v.positive, 1e9), ("saturation", v.positive, 1e6),
                                ("dark", v.non_negative, 1e6), ("noise", v.non_negative, 1e6)):
            x = check(key, getattr(self, key))
            if x > top:
                raise InputError(key, x, f"at most {top:g} V")
            object.__setattr__(self, key, x)
        if self.dark >= self.saturation:
            raise InputError("dark", self.dark, f"an output below the saturation {self.saturation:g} V")
        if not isinstance(self.response, str) or self.response not in ("hard", "smooth"):
            raise InputError("response", self.response, '"hard" or "smooth"')
        if not isinstance(self.inverted, bool):
            raise InputError("inverted", self.inverted, "true or false")

    @property
    def half_range(self):
        """The thesis's threshold, the midpoint of the output's range: ``V_sat / 2`` [V]."""
        return self.saturation / 2

    def output(self, light, rng=None):
        """The output [V] for ``light`` = ``I × fraction`` (array), with noise drawn from ``rng``."""
        try:
            light = np.asarray(light, float)
        except (TypeError, ValueError, OverflowError):
            raise InputError("light", light, "numbers >= 0") from None
        if not np.all(np.isfinite(light)) or np.any(light < 0) or np.any(light > MAX_INTENSITY):
            raise InputError("light", light, f"finite light in [0, {MAX_INTENSITY:g}]")
        u = self.gain * light + self.dark
        if rng is not None and self.noise > 0:
            u = u + rng.normal(0.0, self.noise, np.shape(u))
        if self.response == "hard":
            out = np.clip(u, 0.0, self.saturation)
        else:
            out = self.saturation * np.tanh(np.maximum(u, 0.0) / self.saturation)
        return self.saturation - out if self.inverted else out

    def brightness(self, signal):
        """The output turned so that it rises with light (``V_sat - V`` for an inverted circuit)."""
        signal = np.asarray(signal, float)
        return self.saturation - signal if self.inverted else signal

    def with_gain(self, gain):
        """The same circuit with another gain (a switched collector resistor)."""
        return dataclasses.replace(self, gain=gain)


@dataclass(frozen=True, eq=False)
class Scan:
    """One sweep of the casing past the probe: the output sampled along ``axis``.

    Attributes
    ----------
    position : numpy.ndarray
        Position of the spot's centre along ``axis`` [m].
    signal : numpy.ndarray
        Circuit output [V].
    axis : str
        ``"x"`` or ``"z"``.
    at : float
        The other coordinate of the scan line [m].
    intensity : float
        The lamp's relative intensity.
    circuit, sensor, casing
        What produced it (``casing`` may be None for a hand-made signal).

    Examples
    --------
    >>> s = scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.04 * INCH, 0.04 * INCH,
    ...          0.001 * INCH, seed=0)
    >>> len(s.position), round(float(s.signal.max()), 1)
    (81, 15.0)
    """

    position: np.ndarray
    signal: np.ndarray
    axis: str = "x"
    at: float = 0.0
    intensity: float = 1.0
    circuit: Phototransistor = Phototransistor()
    sensor: Sensor = Sensor()
    casing: Casing | None = None

    def __post_init__(self):
        try:
            p, s = np.asarray(self.position, float), np.asarray(self.signal, float)
        except (TypeError, ValueError, OverflowError):
            raise InputError("signal", "not numbers", "1-D arrays of positions [m] and signals [V]") from None
        if p.ndim != 1 or p.shape != s.shape or len(p) < 3:
            raise InputError("signal", s.shape, f"as many samples as positions {p.shape}, at least 3")
        if len(p) > MAX_SAMPLES:
            raise InputError("position", f"{len(p)} samples", f"at most {MAX_SAMPLES} samples")
        if not np.all(np.isfinite(p)) or np.any(np.diff(p) <= 0):
            raise InputError("position", "not increasing", "finite positions that increase")
        if not np.all(np.isfinite(s)):
            raise InputError("signal", "not finite", "finite signals [V]")
        _axis_index(self.axis)
        check_circuit(self.circuit)
        check_sensor(self.sensor)
        object.__setattr__(self, "at", v.finite("at", self.at))
        object.__setattr__(self, "intensity", _intensity(self.intensity))
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "signal", s)

    @property
    def brightness(self):
        """The signal turned so that it rises with light."""
        return self.circuit.brightness(self.signal)

    def draw(self, ax, measurements=(), title=None):
        """Draw the signal against position (inches), the true holes shaded and each measurement's
        threshold between its edges, on the axes ``ax``."""
        x = self.position / INCH
        ax.plot(x, self.signal, color="k", lw=1.2, label=f"signal, I = {self.intensity:g}")
        if self.casing is not None:
            for k, i in enumerate(self.casing.on_line(self.axis, self.at)):
                lo, hi = self.casing.holes[i].extent(self.axis)
                ax.axvspan(lo / INCH, hi / INCH, color="tab:blue", alpha=0.12, lw=0,
                           label="true holes" if k == 0 else None)
        colours = {"half_range": "tab:red", "local_swing": "tab:green"}
        for m in measurements:
            c = colours.get(m.method.split("_autorange")[0], "tab:purple")
            for k, h in enumerate(m.holes):
                if h.status != "ok":
                    continue
                t = self.circuit.saturation - h.threshold if self.circuit.inverted else h.threshold
                # The thesis's line drawn wide underneath: where both thresholds agree both stay visible.
                wide = m.method == "half_range"
                ax.plot([h.rising / INCH, h.falling / INCH], [t, t], "o-", color=c, ms=6 if wide else 3,
                        lw=3.5 if wide else 1, alpha=0.5 if wide else 1, zorder=2 if wide else 3,
                        label=f"{m.method} threshold" if k == 0 else None)
        ax.set_xlim(x[0], x[-1])
        ax.set_ylim(-0.5, self.circuit.saturation + 0.5)
        ax.set_xlabel(f"{self.axis} [in]")
        ax.set_ylabel("output [V]")
        ax.set_title(title or f"scan along {self.axis} at {self.axis == 'x' and 'z' or 'x'} = "
                              f"{self.at / INCH:.4f} in, gain {self.circuit.gain:.3g} V")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)

    def figures(self, measurements=()):
        """``{"signal": Figure}``: the signal against position, the true holes shaded and each of
        ``measurements``' thresholds.

        Examples
        --------
        >>> s = scan(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.04 * INCH, 0.04 * INCH,
        ...          0.001 * INCH, seed=0)
        >>> len(s.figures()["signal"].axes)
        1
        """
        from axislab import plot

        fig = plot.figure(7.0, 4.0)
        self.draw(fig.add_subplot(), measurements)
        return {"signal": fig}

    def plot(self, measurements=()):
        """The figures of :meth:`figures` as a list."""
        return list(self.figures(measurements).values())


def samples(start, stop, step):
    """Sample positions ``start, start + step, ...`` up to ``stop`` (within a billionth of a step).

    Examples
    --------
    >>> samples(0.0, 1.0, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    start, stop, step = v.finite("start", start), v.finite("stop", stop), v.positive("step", step)
    if stop <= start:
        raise InputError("stop", stop, f"a position beyond start = {start!r}")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    if n > MAX_SAMPLES:
        raise InputError("step", step, f"a step giving at most {MAX_SAMPLES} samples over the range")
    if n < 3:
        raise InputError("step", step, "a step giving at least 3 samples over the range")
    return start + step * np.arange(n)


def _check_line(casing, sensor, axis, start, stop, at):
    """The holes a scan measures: those on the line whose blurred extent lies inside the range."""
    on = casing.on_line(axis, at)
    if not on:
        raise InputError("at", f"{at:.6g} m ({at / INCH:.4f} in)",
                         f"a line that passes through at least one hole (along {axis})")
    r = sensor.spot_diameter / 2
    inside = [i for i in on if casing.holes[i].extent(axis)[0] - r >= start
              and casing.holes[i].extent(axis)[1] + r <= stop]
    if not inside:
        spans = ", ".join("[{:.4f}, {:.4f}]".format(*(e / INCH for e in casing.holes[i].extent(axis))) for i in on)
        raise InputError("start", f"{start:.6g} to {stop:.6g} m ({start / INCH:.4f} to {stop / INCH:.4f} in)",
                         f"a range that covers a whole hole and the spot's radius ({r / INCH:.4f} in) beyond "
                         f"it; the holes on the line span {spans} in")
    return inside


def scan(casing, sensor, circuit, axis, start, stop, step, *, at=None, intensity=1.0, seed=None):
    """Sweep the casing past the probe along ``axis`` from ``start`` to ``stop`` in steps of ``step``.

    Parameters
    ----------
    casing : Casing
    sensor : Sensor
    circuit : Phototransistor
    axis : {"x", "z"}
    start, stop, step : float
        The spot's centre positions along ``axis`` [m].
    at : float, optional
        The other coordinate of the line [m]; default: hole 0's centre.
    intensity : float
        The lamp's relative intensity ``I`` (> 0).
    seed : int, optional
        Seed of the noise; None draws no noise.

    Returns
    -------
    Scan

    Examples
    --------
    Hole 0 spans z = ±0.053"; on its edges half the spot is over it: 23 V × 0.5 = 11.5 V.

    >>> s = scan(Casing.thesis(), Sensor(), Phototransistor(noise=0.0), "z", -0.08 * INCH, 0.08 * INCH,
    ...          0.001 * INCH)
    >>> [round(float(s.signal[k]), 2) for k in (0, 27, 80, 133, 160)]  # z = -0.08, -0.053, 0, 0.053, 0.08
    [0.0, 11.5, 15.0, 11.5, 0.0]
    >>> scan(Casing.thesis(), Sensor(), Phototransistor(), "x", 0.3 * INCH, 0.4 * INCH, 0.001 * INCH)
    Traceback (most recent call last):
    ...
    axislab.exceptions.InputError: start = ...: expected a range that covers a whole hole ...
    """
    check_casing(casing)
    check_sensor(sensor)
    check_circuit(circuit)
    i = _axis_index(axis)
    intensity = _intensity(intensity)
    seed = check_seed(seed)
    if at is None:
        at = casing.holes[0].centre[1 - i]
    at = v.finite("at", at)
    if abs(at) > MAX_LENGTH:
        raise InputError("at", at, f"a coordinate within ±{MAX_LENGTH:g} m")
    pos = samples(start, stop, step)
    _check_line(casing, sensor, axis, start, stop, at)
    x, z = (pos, np.full_like(pos, at)) if i == 0 else (np.full_like(pos, at), pos)
    light = intensity * sensor.fraction(casing, x, z)
    rng = np.random.default_rng(seed) if seed is not None else None
    return Scan(pos, circuit.output(light, rng), axis, at, intensity, circuit, sensor, casing)


def _regain(circuit, gain, intensity):
    """The circuit with ``gain``, or InputError on ``intensity`` when no gain of the circuit's range suits it."""
    try:
        return circuit.with_gain(gain)
    except InputError:
        raise InputError("intensity", intensity, "a lamp setting the gain can bring into range (it would need "
                                                 f"a gain of {gain:.3g} V)") from None


def autorange(casing, sensor, circuit, axis, start, stop, step, *, at=None, intensity=1.0, target=0.8,
              seed=None, max_tries=60):
    """The circuit with its gain switched so that the brightest sample of the scan sits at ``target``
    of the output's range: "keeping the detector in its operating range" (section 7.3).

    A locator would do it with pre-scans: halve the gain while the output sits at the rail, double it
    while no hole shows, then scale it (linear below the rail) and check once more.

    Examples
    --------
    >>> c = autorange(Casing.thesis(), Sensor(), Phototransistor(), "x", -0.04 * INCH, 0.04 * INCH,
    ...               0.001 * INCH, intensity=2.0, seed=0)
    >>> round(c.gain, 2)
    6.0
    """
    target = v.positive("target", target)
    if target >= 1:
        raise InputError("target", target, "a fraction of the output range below 1")
    max_tries = v.whole("max_tries", max_tries, 1, 1000)
    check_circuit(circuit)
    intensity = _intensity(intensity)
    seed = check_seed(seed)
    vs = circuit.saturation
    c = circuit
    rng = np.random.default_rng(seed)
    for _ in range(max_tries):
        s = scan(casing, sensor, c, axis, start, stop, step, at=at, intensity=intensity,
                 seed=int(rng.integers(2 ** 31)))
        b = s.brightness
        peak, low = float(b.max()), c.dark
        if peak >= 0.995 * vs:
            c = _regain(c, c.gain / 2, intensity)
        elif peak - low < 0.05 * vs:
            c = _regain(c, c.gain * 2, intensity)
        elif abs(peak - target * vs) <= 0.02 * vs:
            return c
        else:
            if c.response == "smooth":
                # Linear in the light below the rail only after undoing the tanh.
                gain = c.gain * (vs * math.atanh(target) - low) / (vs * math.atanh(min(peak / vs, 0.999)) - low)
            else:
                gain = c.gain * (target * vs - low) / (peak - low)
            c = _regain(c, gain, intensity)
    raise InputError("intensity", intensity, "a lamp setting the gain can bring into range")
