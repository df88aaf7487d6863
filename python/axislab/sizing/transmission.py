"""Discrete transmissions: ball-screw leads and belt pulleys, and the best of them for a motor.

Source: ``Pasch (1984)`` ch. 2. A ball screw of lead ``p`` [m per revolution] has
``r = p / 2π`` [m/rad]; a belt pulley or a pinion of pitch radius ``ρ`` has ``r = ρ``. Ball-screw leads
come in discrete steps, which "is not a serious disadvantage" because ``a*(r*) = 2/(r* + 1/r*)`` is flat
near ``r* = 1`` (Fig 2): :func:`best_available_ratio` reports that penalty. The inertia ``J_s`` of each
option (screw, pulleys), if known, is added to the rotor's (eqs 8-9), so ``r'`` and ``r*`` are per
option.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from axislab.exceptions import InputError
from axislab.sizing import _arrays as c
from axislab.sizing import velocity_limited as vl

__all__ = ["TransmissionOption", "ball_screw_options", "belt_options", "ratio_options", "RatioChoice",
           "best_available_ratio", "MAX_OPTIONS"]

#: The kinds of :class:`TransmissionOption`.
KINDS = ("ball_screw", "belt", "ratio")
#: The most transmission options one ranking takes (a catalogue of screws has dozens).
MAX_OPTIONS = 10_000


@dataclass(frozen=True)
class TransmissionOption:
    """One available transmission.

    Attributes
    ----------
    ratio : float
        ``r`` [m/rad].
    inertia : float
        ``J_s`` seen at the motor [kg·m²].
    label : str
        E.g. ``"lead 20 mm"``.
    kind : str
        ``"ball_screw"``, ``"belt"`` or ``"ratio"``.

    Examples
    --------
    >>> TransmissionOption(0.003, 1e-5, "r = 3 mm/rad").inertia
    1e-05
    """

    ratio: float
    inertia: float = 0.0
    label: str = ""
    kind: str = "ratio"

    def __post_init__(self):
        object.__setattr__(self, "ratio", c.positive_number("ratio", self.ratio))
        object.__setattr__(self, "inertia", c.non_negative_number("inertia", self.inertia))
        if not isinstance(self.label, str):
            raise TypeError(f"TransmissionOption.label must be a str, not {type(self.label).__name__}")
        if self.kind not in KINDS:
            raise InputError("kind", self.kind, "one of " + ", ".join(KINDS))


def _values(key, values, what):
    """``values`` as a list of 1 to MAX_OPTIONS items (a str or a lone number is a TypeError)."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise TypeError(f"{key} must be a list of {what}, not {type(values).__name__}")
    out = []
    for x in values:
        out.append(x)
        if len(out) > MAX_OPTIONS:
            raise InputError(key, f"more than {MAX_OPTIONS:,} values", f"at most {MAX_OPTIONS:,} {what}")
    if not out:
        raise InputError(key, out, f"at least one of the {what}")
    return out


def _inertias(key, inertias, n):
    if inertias is None:
        return [0.0] * n
    inertias = _values(key, inertias, "inertias")
    if len(inertias) != n:
        raise InputError(key, inertias, f"{n} inertias, one per option")
    return [c.non_negative_number(f"{key}[{i}]", x) for i, x in enumerate(inertias)]


def ball_screw_options(leads, inertias=None):
    """Ball screws of the given leads [m/rev]: ``r = lead / 2π``.

    Parameters
    ----------
    leads : sequence of float
        Leads [m per revolution].
    inertias : sequence of float, optional
        Each screw's inertia at the motor [kg·m²].

    Examples
    --------
    >>> o = ball_screw_options([0.005, 0.02])
    >>> [round(x.ratio * 1e3, 4) for x in o], o[1].label
    ([0.7958, 3.1831], 'lead 20 mm')
    """
    leads = _values("leads", leads, "leads")
    js = _inertias("inertias", inertias, len(leads))
    return [TransmissionOption(c.positive_number(f"leads[{i}]", p) / (2 * math.pi), j, f"lead {p * 1e3:g} mm",
                               "ball_screw") for i, (p, j) in enumerate(zip(leads, js))]


def belt_options(radii, inertias=None):
    """Belt (or rack-and-pinion) drives with the given pitch radii [m]: ``r = radius``.

    Examples
    --------
    >>> belt_options([0.0125])[0]
    TransmissionOption(ratio=0.0125, inertia=0.0, label='radius 12.5 mm', kind='belt')
    """
    radii = _values("radii", radii, "radii")
    js = _inertias("inertias", inertias, len(radii))
    return [TransmissionOption(c.positive_number(f"radii[{i}]", p), j, f"radius {p * 1e3:g} mm", "belt")
            for i, (p, j) in enumerate(zip(radii, js))]


def ratio_options(ratios, inertias=None):
    """Options given directly as ratios ``r`` [m/rad].

    Examples
    --------
    >>> ratio_options([0.003])[0].label
    'r = 3 mm/rad'
    """
    ratios = _values("ratios", ratios, "ratios")
    js = _inertias("inertias", inertias, len(ratios))
    return [TransmissionOption(c.positive_number(f"ratios[{i}]", r), j, f"r = {r * 1e3:g} mm/rad", "ratio")
            for i, (r, j) in enumerate(zip(ratios, js))]


def _as_options(ratios, inertias=None):
    ratios = _values("ratios", ratios, "ratios or options")
    if ratios and all(isinstance(x, TransmissionOption) for x in ratios):
        if inertias is not None:
            raise InputError("inertias", inertias, "None when the options carry their own inertia")
        return ratios
    return ratio_options(ratios, inertias)


@dataclass(frozen=True)
class RatioChoice:
    """The best of a list of transmissions for one motor and load.

    Attributes
    ----------
    index : int
        Position of the chosen option in the list.
    option : TransmissionOption
        The chosen option.
    r_star : float
        ``r / sqrt((J + J_s)/M)`` (eq 8).
    a_star : float
        ``2 / (r* + 1/r*)`` (eq 3-5): the acceleration kept against the option's own optimum ``r'``,
        i.e. one minus the penalty of the discrete choice.
    acceleration : float or None
        ``T / ((J + J_s)/r + M r)`` [m/s²] (eq 1) if ``T`` was given.
    move_time : float or None
        Bang-coast-bang time [s] (eq 21 or triangular) if ``T``, ``d`` and ``w_max`` were given.
    criterion : str
        ``"move_time"``, ``"acceleration"`` or ``"a_star"``.

    Examples
    --------
    >>> ch = best_available_ratio([0.002, 0.003], 1e-4, 10.0)
    >>> ch.index, ch.criterion, round(ch.penalty, 4)
    (1, 'a_star', 0.0014)
    """

    index: int
    option: TransmissionOption
    r_star: float
    a_star: float
    acceleration: float | None
    move_time: float | None
    criterion: str

    @property
    def ratio(self):
        """The chosen ``r`` [m/rad]."""
        return self.option.ratio

    @property
    def penalty(self):
        """``1 - a*``: the fraction of acceleration lost against ``r'``."""
        return 1.0 - self.a_star


def best_available_ratio(ratios, J, M, *, T=None, d=None, w_max=None, inertias=None):
    """Pick the transmission giving the shortest move, or the highest acceleration, for one motor.

    With ``T``, ``d`` and ``w_max`` the criterion is the speed-limited move time (eqs 21-25, triangular
    moves included); with ``T`` alone the acceleration of eq 1; with neither ``a*`` of eq 3-5, which
    for equal ``J_s`` picks the same option as the acceleration.

    Parameters
    ----------
    ratios : sequence of float or of TransmissionOption
        Available ratios [m/rad] (e.g. from :func:`ball_screw_options`).
    J : float
        Rotor inertia [kg·m²] (each option's ``J_s`` is added to it).
    M : float
        Moving mass [kg].
    T : float, optional
        Motor peak torque [N·m].
    d : float, optional
        Move distance [m].
    w_max : float, optional
        Motor speed limit [rad/s].
    inertias : sequence of float, optional
        ``J_s`` per ratio when ``ratios`` are plain numbers.

    Returns
    -------
    RatioChoice

    Examples
    --------
    >>> opts = ball_screw_options([0.005, 0.01, 0.016, 0.02, 0.025, 0.032])
    >>> ch = best_available_ratio(opts, 2.0e-4, 27.2)
    >>> ch.option.label, round(ch.r_star, 3), round(ch.penalty, 4)
    ('lead 16 mm', 0.939, 0.002)
    >>> best_available_ratio(opts, 2.0e-4, 27.2, T=14.7, d=0.5, w_max=628.3).option.label
    'lead 32 mm'
    """
    opts = _as_options(ratios, inertias)
    J, M = c.positive_number("J", J), c.positive_number("M", M)
    r = np.array([o.ratio for o in opts])
    Jt = J + np.array([o.inertia for o in opts])
    rs = r * np.sqrt(M / Jt)
    a_star = 2 / (rs + 1 / rs)
    acc = t = None
    if T is not None:
        T = c.positive_number("T", T)
        acc = T / (Jt / r + M * r)
    if T is not None and d is not None and w_max is not None:
        t = vl.move_time(T, Jt, M, r, c.positive_number("d", d), c.positive_number("w_max", w_max))
        i, crit = int(np.argmin(t)), "move_time"
    elif acc is not None:
        i, crit = int(np.argmax(acc)), "acceleration"
    else:
        i, crit = int(np.argmax(a_star)), "a_star"
    return RatioChoice(i, opts[i], float(rs[i]), float(a_star[i]), None if acc is None else float(acc[i]),
                       None if t is None else float(t[i]), crit)
